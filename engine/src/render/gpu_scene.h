// The scene in GPU buffers as it is uploaded once: vertices, indices, materials, lights,
// environment uniforms and map, textures, emitter tables. What frames build from it only for
// some effects (skybox, lighting cubes, sampling tables, BVH) is SceneResources'
// (render/scene_resources.h), which owns this too.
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
    // What these materials and those need together.
    MaterialFeatures& operator|=(const MaterialFeatures& o) {
        baseColorClasses |= o.baseColorClasses;
        emissiveClasses |= o.emissiveClasses;
        normalClasses |= o.normalClasses;
        metallicRoughnessClasses |= o.metallicRoughnessClasses;
        anyAlphaMask |= o.anyAlphaMask;
        anyPattern |= o.anyPattern;
        return *this;
    }
};

// A shade key of the wavefront path tracer (shared/wavefront.h): what of its materials
// decides a shade kernel's code (kShade* bits), and the material code those materials need.
struct ShadeKey {
    uint32_t bits = 0;
    MaterialFeatures features;
    auto operator<=>(const ShadeKey&) const = default;
};

struct GpuScene {
    vk::Buffer vertices;           // gpu::VertexGpu[]
    vk::BufferView vertexTexels;   // R32G32B32A32_UINT view of `vertices` (lib/vertices.glsl)
    vk::Buffer indices;            // uint32_t[]
    vk::BufferView indexTexels;    // R32_UINT view of `indices`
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
    vk::BufferView uniformTexels, environmentTexels, environmentLightingTexels; // R32G32B32A32_UINT views of
                                   // `uniforms`, `environment` and `environmentLighting` (the path tracers)
    vk::Buffer dfg;                 // vec2[2 kDfgSize^2]: the split sum's table (precompute/dfg_table.h)
    vk::BufferView dfgTexels;       // R32G32_SFLOAT view of `dfg`: read as a texel buffer, which lavapipe
                                    // fetches for far fewer instructions than a storage buffer at
                                    // per-lane addresses (docs/techniques.md 5.12)
    // The emissive triangles (precompute/emitters.h): an alias table by power whose entries carry their
    // world triangle id in pad0, and each world triangle's probability of being chosen (0 for
    // those that do not emit), both read as texel buffers; emitterCount 0 without emitters.
    vk::Buffer emitterTable, emitterProbability;
    vk::BufferView emitterTableTexels, emitterProbabilityTexels;
    uint32_t emitterCount = 0;
    uint32_t lightCount = 0;      // punctual lights
    uint32_t lightKinds = 0;      // bit gpu::kLight* of each kind among them
    uint32_t environmentKind = 0; // gpu::kEnvironment*
    uint32_t indexCount = 0;
    MaterialFeatures features;       // of all materials
    std::vector<ShadeKey> shadeKeys; // the ones its materials have (MaterialGpu::shadeKey indexes them)

    static Result<GpuScene> upload(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                   const TextureSetLayout& textureLayout, const Scene& scene,
                                   const WorldTriangles& world);
    // The environment's uniforms (environment, environmentLighting) for `env`, whose map is
    // the one uploaded: a change of intensity or rotation. The old buffers must be idle.
    Result<void> setEnvironment(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                const Environment& env);
};

// What lights a scene: its environment without the sun a directional light stands for
// (SkyDescription::sunIsLight). The lighting uniforms and every sampling table come from it.
Environment lightingEnvironmentOf(const Environment& env);

} // namespace penumbra::render
