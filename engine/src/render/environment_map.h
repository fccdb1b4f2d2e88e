// The environment on the GPU: its uniforms (EnvironmentGpu, built here from the scene's
// description) and the lat-long map as an rgba32f texture with a sampler that repeats
// across the seam (s) and clamps at the poles (t), like the CPU reference. Scenes without
// a map get a 1x1 placeholder so the binding is always valid; it is sampled at level 0, by
// the pass that turns the environment into the cube below (EnvCubePass, render/passes/env_cube.h).
#pragma once

#include <vector>

#include "penumbra/environment.h"
#include "shared/environment_gpu.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace penumbra::vk {
class Context;
}

namespace penumbra::render {

gpu::EnvironmentGpu environmentUniforms(const Environment& env);

class EnvironmentMap {
public:
    static Result<EnvironmentMap> upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                         const Environment& env);
    EnvironmentMap() = default;
    ~EnvironmentMap();
    EnvironmentMap(EnvironmentMap&& o) noexcept { *this = std::move(o); }
    EnvironmentMap& operator=(EnvironmentMap&& o) noexcept;
    const vk::Image& image() const { return m_image; }
    VkImageView view() const { return m_image.view(); }
    VkSampler sampler() const { return m_sampler; }

private:
    VkDevice m_device = VK_NULL_HANDLE;
    vk::Image m_image;
    VkSampler m_sampler = VK_NULL_HANDLE;
};

// The environment as a cube map with a full mip chain: rgba32f (a sun or an HDR map's
// brightest texels exceed half floats), 6 layers in Vulkan's face order (shared/cubemap.h).
// Made by EnvCubePass; the skybox samples it, and shading will sample its mips.
class EnvironmentCube {
public:
    static constexpr VkFormat kFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
    static Result<EnvironmentCube> create(vk::Context& ctx, vk::MemoryAllocator& alloc, uint32_t faceSize);
    EnvironmentCube() = default;
    ~EnvironmentCube();
    EnvironmentCube(EnvironmentCube&& o) noexcept { *this = std::move(o); }
    EnvironmentCube& operator=(EnvironmentCube&& o) noexcept;

    const vk::Image& image() const { return m_image; }
    VkImageView cubeView() const { return m_image.view(); }                 // every level, for sampling
    VkImageView levelView(uint32_t level) const { return m_levels[level]; } // 2D array, for storage
    uint32_t levels() const { return uint32_t(m_levels.size()); }
    uint32_t faceSize() const { return m_image.desc().width; }
    VkSampler sampler() const { return m_sampler; } // trilinear, clamped at face edges

private:
    VkDevice m_device = VK_NULL_HANDLE;
    vk::Image m_image;
    std::vector<VkImageView> m_levels;
    VkSampler m_sampler = VK_NULL_HANDLE;
};

} // namespace penumbra::render
