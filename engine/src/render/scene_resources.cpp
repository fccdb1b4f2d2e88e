// A prepared scene's device data (scene_resources.h).
#include "render/scene_resources.h"

#include <cmath>

#include "accel/bvh.h"
#include "accel/bvh_flatten.h"
#include "precompute/env_distribution.h"
#include "precompute/env_sphere.h"
#include "precompute/irradiance.h"
#include "precompute/view.h"
#include "render/passes/env_cube.h"
#include "render/passes/prefilter.h"
#include "render/variants.h"
#include "vk/recorder.h"
#include "vk/upload.h"

namespace penumbra::render {

Result<SceneResources> SceneResources::prepare(RenderDevice& device, const TextureSetLayout& textures,
                                               const StandIns& standIns, const Scene& scene) {
    SceneResources r;
    r.m_world = flattenTriangles(scene);
    PENUMBRA_ASSIGN(r.m_gpu, GpuScene::upload(device.ctx, device.alloc, device.submitter, textures, scene, r.m_world));
    r.m_traits = features::sceneTraits(scene);
    r.m_cameras = scene.cameras;
    r.m_environment = r.m_sceneEnvironment = scene.environment;
    r.m_standIns = &standIns;
    return r;
}

Result<void> SceneResources::ensure(RenderDevice& device, PassCache& passes, const FeatureSet& f,
                                    const RenderSettings& s, const Camera& camera) {
    PENUMBRA_TRY(applyEnvironment(device, s));
    if (f.active(Effect::Skybox) || f.active(Effect::EnvironmentLighting)) {
        auto envCube = passes.get<EnvCubePass>();
        PENUMBRA_TRY(envCube);
        if (f.active(Effect::Skybox)) {
            const uint32_t face =
                s.environmentCubeSize ? s.environmentCubeSize : precompute::automaticCubeSize(camera, s.height);
            PENUMBRA_TRY(buildSkybox(device, **envCube, face));
        }
        if (f.active(Effect::EnvironmentLighting) && !m_prefiltered.image().handle()) {
            auto prefilter = passes.get<PrefilterPass>();
            PENUMBRA_TRY(prefilter);
            PENUMBRA_TRY(buildLighting(device, **envCube, **prefilter));
        }
    }
    const uint32_t envSampling = envSamplingOf(f);
    if (envSampling == gpu::kEnvSamplingTable && m_tableSize.x == 0) {
        precompute::EnvironmentDistribution d =
            precompute::buildLightingDistribution(lightingEnvironmentOf(m_environment));
        if (!d.table.empty()) { // without an environment nothing samples it
            PENUMBRA_TRY(buildTable(device, m_table, m_tableTexels, std::move(d.table)));
            m_tableSize = {d.width, d.height};
        }
    }
    if (envSampling == gpu::kEnvSamplingSphere && !m_sphere.handle()) {
        precompute::EnvironmentSphere sphere = precompute::buildLightingSphere(lightingEnvironmentOf(m_environment));
        if (sphere.table.empty()) sphere.table.push_back({}); // a view needs texels (nothing samples it)
        PENUMBRA_TRY(buildTable(device, m_sphere, m_sphereTexels, std::move(sphere.table)));
    }
    if (f.active(Effect::Bvh)) PENUMBRA_TRY(buildBvh(device, s.bvhQuality));
    return {};
}

Result<void> SceneResources::applyEnvironment(RenderDevice& device, const RenderSettings& s) {
    Environment env = m_sceneEnvironment;
    if (s.environmentIntensity) env.intensity = *s.environmentIntensity;
    if (s.environmentRotation) env.rotationDegrees = *s.environmentRotation;
    if (env.intensity == m_environment.intensity && env.rotationDegrees == m_environment.rotationDegrees) return {};
    PENUMBRA_TRY(device.submitter.waitIdle()); // frames in flight read what is replaced
    PENUMBRA_TRY(m_gpu.setEnvironment(device.ctx, device.alloc, device.submitter, env));
    m_environment = std::move(env);
    m_skybox = {}, m_skyboxFace = 0;
    m_prefiltered = {}, m_irradianceTexels = {}, m_irradiance = {};
    m_tableTexels = {}, m_sphereTexels = {}, m_table = {}, m_sphere = {}, m_tableSize = {0, 0};
    return {};
}

DeferredLighting SceneResources::deferredLighting(const DeferredVariant& v) const {
    const StandIns& none = *m_standIns;
    return {v.skybox ? &m_skybox : &none.cube, v.environmentLit ? &m_prefiltered : &none.cube,
            v.environmentLit ? &m_irradiance : &none.irradiance,
            v.environmentLit ? &m_irradianceTexels : &none.irradianceTexels};
}

LightingTable SceneResources::lightingTable(uint32_t envSampling) const {
    if (envSampling == gpu::kEnvSamplingSphere && m_sphere.handle()) return {&m_sphere, &m_sphereTexels};
    if (envSampling == gpu::kEnvSamplingTable && m_table.handle()) return {&m_table, &m_tableTexels};
    return {&m_standIns->table, &m_standIns->tableTexels};
}

// The skybox cube at this face size (kept for the next frame that asks for the same size).
Result<void> SceneResources::buildSkybox(RenderDevice& device, const EnvCubePass& envCube, uint32_t face) {
    if (m_skyboxFace == face) return {};
    auto sky = EnvironmentCube::create(device.ctx, device.alloc, face);
    PENUMBRA_TRY(sky);
    PENUMBRA_TRY(device.runAndWait([&](vk::Recorder& rec) {
        envCube.record(rec, m_gpu.environment, m_gpu.environmentMap, *sky,
                       EnvCubePass::samplesFor(m_environment, face));
    }));
    if (m_skyboxFace) PENUMBRA_TRY(device.submitter.waitIdle()); // frames in flight read the old cube
    m_skybox = std::move(*sky);
    m_skyboxFace = face;
    return {};
}

// The lighting environment (without a sun a directional light stands for) as a small cube,
// its GGX-prefiltered twin, and its irradiance coefficients from a 16-texel level read back.
Result<void> SceneResources::buildLighting(RenderDevice& device, const EnvCubePass& envCube,
                                           const PrefilterPass& prefilter) {
    constexpr uint32_t kLightingFace = gpu::kPrefilterFaceSize, kIrradianceFace = 16;
    auto lightingCube = EnvironmentCube::create(device.ctx, device.alloc, kLightingFace);
    PENUMBRA_TRY(lightingCube);
    auto prefiltered = EnvironmentCube::create(device.ctx, device.alloc, kLightingFace);
    PENUMBRA_TRY(prefiltered);
    const uint32_t irradianceLevel = uint32_t(std::log2(double(kLightingFace / kIrradianceFace)));
    const VkDeviceSize bytes = VkDeviceSize(kIrradianceFace) * kIrradianceFace * 6 * 16;
    auto readback = vk::Buffer::create(device.ctx.device(), device.alloc, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                       vk::MemoryUsage::Readback);
    PENUMBRA_TRY(readback);
    PENUMBRA_TRY(device.runAndWait([&](vk::Recorder& rec) {
        envCube.record(rec, m_gpu.environmentLighting, m_gpu.environmentMap, *lightingCube,
                       EnvCubePass::samplesFor(m_environment, kLightingFace));
        prefilter.record(rec, *lightingCube, *prefiltered);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, irradianceLevel, 0, 6};
        region.imageExtent = {kIrradianceFace, kIrradianceFace, 1};
        rec.copy(lightingCube->image(), *readback, std::span(&region, 1));
        rec.require(vk::Use::of(*readback, vk::use::kHostRead));
    }));
    const gpu::IrradianceGpu irradiance =
        precompute::irradianceFromCube(static_cast<const float*>(readback->mapped()), kIrradianceFace);
    const vk::BufferUpload parts[] = {
        {&irradiance, sizeof(irradiance), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &m_irradiance}};
    PENUMBRA_TRY(vk::uploadBuffers(device.ctx, device.alloc, device.submitter, parts));
    PENUMBRA_ASSIGN(m_irradianceTexels,
                    vk::BufferView::create(device.ctx.device(), m_irradiance, VK_FORMAT_R32G32B32A32_SFLOAT));
    m_prefiltered = std::move(*prefiltered);
    return {};
}

// An alias table as R32G32B32A32_UINT texels (one per entry).
Result<void> SceneResources::buildTable(RenderDevice& device, vk::Buffer& buffer, vk::BufferView& texels,
                                        std::vector<gpu::AliasEntry> entries) {
    const vk::BufferUpload parts[] = {
        {entries.data(), entries.size() * sizeof(gpu::AliasEntry), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &buffer}};
    PENUMBRA_TRY(vk::uploadBuffers(device.ctx, device.alloc, device.submitter, parts));
    PENUMBRA_ASSIGN(texels, vk::BufferView::create(device.ctx.device(), buffer, VK_FORMAT_R32G32B32A32_UINT));
    return {};
}

// The BVH over the world triangles at this quality (kept until a frame asks for another).
Result<void> SceneResources::buildBvh(RenderDevice& device, BvhQuality quality) {
    if (m_bvh && m_bvhQuality == quality) return {};
    if (m_bvh) PENUMBRA_TRY(device.submitter.waitIdle()); // frames in flight trace the old one
    m_bvh.reset();
    accel::BvhBuildOptions options;
    if (quality == BvhQuality::Fast) {
        options.binCount = 4;
        options.maxLeafSize = gpu::kBvhMaxLeafSize;
    }
    auto bvh = accel::buildBvh(m_world.positions, m_world.indices, options);
    PENUMBRA_TRY(bvh);
    auto flat = accel::flattenBvh(*bvh, m_world.positions, m_world.indices);
    PENUMBRA_TRY(flat);
    PENUMBRA_ASSIGN(m_bvh, GpuBvh::upload(device.ctx, device.alloc, device.submitter, *flat));
    m_bvhQuality = quality;
    return {};
}

Result<StandIns> StandIns::create(RenderDevice& device) {
    StandIns s;
    PENUMBRA_ASSIGN(s.cube, EnvironmentCube::create(device.ctx, device.alloc, 1));
    // Never written: in the layout the passes bind it in, in a submission of its own.
    PENUMBRA_TRY(
        device.runAndWait([&](vk::Recorder& rec) { rec.require(vk::Use::of(s.cube.image(), vk::use::kSampled)); }));
    const gpu::IrradianceGpu zero{};
    const gpu::AliasEntry noEntry{};
    const vk::BufferUpload parts[] = {{&zero, sizeof(zero), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &s.irradiance},
                                      {&noEntry, sizeof(noEntry), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, &s.table}};
    PENUMBRA_TRY(vk::uploadBuffers(device.ctx, device.alloc, device.submitter, parts));
    PENUMBRA_ASSIGN(s.tableTexels, vk::BufferView::create(device.ctx.device(), s.table, VK_FORMAT_R32G32B32A32_UINT));
    PENUMBRA_ASSIGN(s.irradianceTexels,
                    vk::BufferView::create(device.ctx.device(), s.irradiance, VK_FORMAT_R32G32B32A32_SFLOAT));
    return s;
}

} // namespace penumbra::render
