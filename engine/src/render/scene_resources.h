// SceneResources: the one owner of a prepared scene's data on the device. prepare() uploads
// what every frame binds (GpuScene) and keeps what later frames need of the Scene; ensure()
// builds what a frame's effects call for and nothing else, each once, kept for later frames:
//   Skybox               the environment as a cube at the frame's face size (EnvCubePass)
//   EnvironmentLighting  the lighting environment's GGX-prefiltered cube (PrefilterPass) and its
//                        irradiance coefficients, from a small cube read back
//   EnvironmentSampling  the lighting environment's alias table by texel or by sphere triangle
//   Bvh                  the BVH over the world triangles, at the frame's build quality
// Where a frame's pipelines bind something they never read, they bind the renderer's StandIns.
// Everything here is ready for its readers when its own submission has finished, so a frame
// that fails leaves a scene's resources as they were. What frames still in flight on the
// device read is replaced only once the device has finished them.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "features/feature_set.h"
#include "penumbra/scene.h"
#include "render/device.h"
#include "render/environment_map.h"
#include "render/gpu_bvh.h"
#include "render/gpu_scene.h"
#include "render/pass_cache.h"
#include "render/passes/deferred.h"
#include "render/passes/env_cube.h"
#include "render/passes/path_trace.h"
#include "render/passes/prefilter.h"
#include "render/texture_set.h"
#include "scene/world_triangles.h"
#include "shared/alias_table.h"

namespace penumbra::render {

// What a pipeline binds where its variant reads none of it: a 1-texel cube, zero irradiance
// and a one-entry alias table. One set per renderer, shared by its scenes.
struct StandIns {
    EnvironmentCube cube;
    vk::Buffer irradiance, table;
    vk::BufferView irradianceTexels, tableTexels;
    static Result<StandIns> create(RenderDevice& device);
};

class SceneResources {
public:
    // `standIns` must outlive the scene (the renderer's do).
    static Result<SceneResources> prepare(RenderDevice& device, const TextureSetLayout& textures,
                                          const StandIns& standIns, const Scene& scene);

    // Builds what a frame with these effects and settings needs and is not built yet.
    Result<void> ensure(RenderDevice& device, PassCache& passes, const FeatureSet& f, const RenderSettings& s,
                        const Camera& camera);

    const GpuScene& gpu() const { return m_gpu; }
    const WorldTriangles& world() const { return m_world; }
    const features::SceneTraits& traits() const { return m_traits; }
    const std::vector<Camera>& cameras() const { return m_cameras; }
    // After ensure() for a frame that traces rays.
    const GpuBvh& bvh() const { return *m_bvh; }
    // What the deferred pass of this variant binds: the scene's cubes and irradiance, or stand-ins.
    DeferredLighting deferredLighting(const DeferredVariant& v) const;
    // The table a path pass of this environment strategy (gpu::kEnvSampling*) samples.
    LightingTable lightingTable(uint32_t envSampling) const;
    // The texel table's map size; 0 x 0 until it is built (nothing to sample).
    glm::uvec2 lightingTableSize() const { return m_tableSize; }

private:
    // The environment with the frame's overrides (RenderSettings::environmentIntensity,
    // environmentRotation); when it differs from what the uniforms hold, new uniforms, and
    // what was made from the environment goes.
    Result<void> applyEnvironment(RenderDevice& device, const RenderSettings& s);
    Result<void> buildSkybox(RenderDevice& device, const EnvCubePass& envCube, uint32_t face);
    Result<void> buildLighting(RenderDevice& device, const EnvCubePass& envCube, const PrefilterPass& prefilter);
    Result<void> buildTable(RenderDevice& device, vk::Buffer& buffer, vk::BufferView& texels,
                            std::vector<gpu::AliasEntry> entries);
    Result<void> buildBvh(RenderDevice& device, BvhQuality quality);

    GpuScene m_gpu;
    WorldTriangles m_world; // the BVH's source, and what focus-at picks from
    features::SceneTraits m_traits;
    std::vector<Camera> m_cameras;
    Environment m_sceneEnvironment; // as prepared
    Environment m_environment;      // as the uniforms and everything made from it have it

    EnvironmentCube m_skybox; // made at m_skyboxFace (0: not yet)
    uint32_t m_skyboxFace = 0;
    EnvironmentCube m_prefiltered; // made with m_irradiance
    vk::Buffer m_irradiance;       // gpu::IrradianceGpu
    vk::BufferView m_irradianceTexels; // its R32G32B32A32_SFLOAT view, nine texels
    vk::Buffer m_table, m_sphere;  // gpu::AliasEntry[]: by texel (m_tableSize), by sphere triangle
    vk::BufferView m_tableTexels, m_sphereTexels;
    glm::uvec2 m_tableSize{0, 0};
    std::optional<GpuBvh> m_bvh;
    BvhQuality m_bvhQuality = BvhQuality::Sah; // what m_bvh was built with
    const StandIns* m_standIns = nullptr;
};

} // namespace penumbra::render
