// The scene in GPU buffers: vertices, indices, materials (storage buffers) and lighting
// uniforms, uploaded through one staging buffer.
#pragma once

#include "penumbra/scene.h"
#include "render/environment_map.h"
#include "render/texture_set.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace penumbra::vk {
class Context;
}

namespace penumbra::render {

struct GpuScene {
    vk::Buffer vertices;    // gpu::VertexGpu[]
    vk::Buffer indices;     // uint32_t[]
    vk::Buffer materials;   // gpu::MaterialGpu[]
    vk::Buffer uniforms;    // gpu::SceneUniforms
    vk::Buffer lights;      // gpu::LightGpu[], the scene's punctual lights in world space
    TextureSet textures;    // every image, as size-class arrays (set gpu::kTextureSet)
    vk::Buffer environment; // gpu::EnvironmentGpu
    EnvironmentMap environmentMap;
    EnvironmentCube environmentCube; // made from the two above by EnvCubePass (the renderer does)
    uint32_t indexCount = 0;

    static Result<GpuScene> upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                   const TextureSetLayout& textureLayout, const Scene& scene);
};

} // namespace penumbra::render
