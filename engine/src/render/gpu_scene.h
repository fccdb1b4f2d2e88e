// The scene in GPU buffers: vertices, indices, materials (storage buffers) and lighting
// uniforms, uploaded through one staging buffer.
#pragma once

#include "penumbra/scene.h"
#include "render/environment_map.h"
#include "render/texture_set.h"
#include "scene/world_triangles.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace penumbra::vk {
class Context;
}

namespace penumbra::render {

// What decides the G-buffer pipeline's code: the texture size classes the scene's materials
// sample, per slot kind (specialisation constants of gbuffer.frag; lib/textures.glsl).
struct MaterialFeatures {
    // Bit c: some material's texture of that kind is in size class c.
    uint32_t baseColorClasses = 0, emissiveClasses = 0, normalClasses = 0, metallicRoughnessClasses = 0;
    bool anyAlphaMask = false; // some material cuts out (alphaMode MASK)
    bool anyPattern = false;   // some material has a procedural pattern
    auto operator<=>(const MaterialFeatures&) const = default;
};

struct GpuScene {
    vk::Buffer vertices;           // gpu::VertexGpu[]
    vk::Buffer indices;            // uint32_t[]
    vk::Buffer materials;          // gpu::MaterialGpu[]
    vk::BufferView materialTexels; // R32G32B32A32_UINT view of `materials`, as the raster pass reads it
    vk::Buffer uniforms;           // gpu::SceneUniforms
    vk::Buffer lights;             // gpu::LightGpu[], the scene's punctual lights in world space
    vk::BufferView lightTexels;    // R32G32B32A32_UINT view of `lights`, as the deferred pass reads it
    TextureSet textures;           // every image, as size-class arrays (set gpu::kTextureSet)
    vk::Buffer environment;        // gpu::EnvironmentGpu
    EnvironmentMap environmentMap;
    vk::Buffer environmentLighting; // gpu::EnvironmentGpu: the environment as a light (without a sun
                                    // a directional light stands for, SkyDescription::sunIsLight)
    // Made by the renderer (EnvCubePass, PrefilterPass) from the above when a render first needs
    // them (features/feature_set.h): the skybox; the lighting environment GGX-prefiltered per
    // mip; its irradiance (SH9). The small lighting cube both come from lives only while they
    // are made.
    EnvironmentCube environmentCube;
    EnvironmentCube prefilteredCube;
    vk::Buffer irradiance; // gpu::IrradianceGpu
    vk::Buffer dfg;        // vec2[2 kDfgSize^2]: the split sum's table (dfg_table.h)
    // The lighting environment's sampling distribution (env_distribution.h), an alias table
    // read as one R32G32B32A32_UINT texel per entry, made by the renderer when a render first
    // samples it; size 0 x 0 until then (one placeholder entry).
    vk::Buffer lightingTable;
    vk::BufferView lightingTableTexels;
    glm::uvec2 lightingTableSize{0, 0};
    // The same environment as a tessellated sphere (env_sphere.h): AliasEntry per triangle,
    // made by the renderer when a render first samples it that way.
    vk::Buffer lightingSphere;
    vk::BufferView lightingSphereTexels;
    // The emissive triangles (emitters.h): an alias table by power whose entries carry their
    // world triangle id in pad0, and each world triangle's probability of being chosen (0 for
    // those that do not emit), both read as texel buffers; emitterCount 0 without emitters.
    vk::Buffer emitterTable, emitterProbability;
    vk::BufferView emitterTableTexels, emitterProbabilityTexels;
    uint32_t emitterCount = 0;
    uint32_t indexCount = 0;
    MaterialFeatures features;

    static Result<GpuScene> upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                   const TextureSetLayout& textureLayout, const Scene& scene,
                                   const WorldTriangles& world);
};

// What lights a scene: its environment without the sun a directional light stands for
// (SkyDescription::sunIsLight). The lighting uniforms and every sampling table come from it.
Environment lightingEnvironmentOf(const Environment& env);

} // namespace penumbra::render
