// The environment on the GPU: its uniforms (EnvironmentGpu, built here from the scene's
// description) and the lat-long map as an rgba32f texture with a sampler that repeats
// across the seam (s) and clamps at the poles (t), like the CPU reference. Scenes without
// a map get a 1x1 placeholder so the binding is always valid. Mips and the cubemap come
// with the skybox; this texture is sampled at level 0.
#pragma once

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
    VkImageView view() const { return m_image.view(); }
    VkSampler sampler() const { return m_sampler; }

private:
    VkDevice m_device = VK_NULL_HANDLE;
    vk::Image m_image;
    VkSampler m_sampler = VK_NULL_HANDLE;
};

} // namespace penumbra::render
