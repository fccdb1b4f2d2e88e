// The path-tracing pass (path_trace.h).
#include "render/passes/path_trace.h"

#include "path_trace.comp.spv.h"
#include "precompute/env_sphere.h"
#include "shared/spec_constants.h"

namespace penumbra::render {

std::vector<vk::SpecConstant> PathTracePass::constants(const Variant& variant) {
    std::vector<vk::SpecConstant> c = materialConstants(variant.features);
    c.insert(c.end(), {{gpu::kSpecPathBrdfModel, variant.brdf},
                       {gpu::kSpecPathNormalStrategy, variant.normalStrategy},
                       {gpu::kSpecPathFromGBuffer, uint32_t(variant.fromGBuffer)},
                       {gpu::kSpecPathEnvSampling, variant.envSampling},
                       {gpu::kSpecPathEnvSphereN, precompute::kEnvSphereSubdivisions},
                       {gpu::kSpecPathSampling, variant.sampling},
                       {gpu::kSpecPathEnergyCompensation, uint32_t(variant.energyCompensation)},
                       {gpu::kSpecPathPunctualLights, uint32_t(variant.punctualLights)},
                       {gpu::kSpecPathEmitterSampling, uint32_t(variant.emitterSampling)},
                       {gpu::kSpecPathThinLens, uint32_t(variant.thinLens)},
                       {gpu::kSpecPathSobol, uint32_t(variant.sobol)},
                       {gpu::kSpecPathEnvironmentKind, variant.environmentKind}});
    return c;
}

std::vector<vk::BindingDesc> PathTracePass::bindings() {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    constexpr VkDescriptorType kTexels = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    constexpr VkDescriptorType kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    std::vector<vk::BindingDesc> b;
    GpuBvh::addBindings(b, gpu::kBindPathBvh, kStage);
    b.insert(b.end(), {{gpu::kBindPathVertices, kTexels, kStage},
                       {gpu::kBindPathIndices, kTexels, kStage},
                       {gpu::kBindPathMaterials, kTexels, kStage},
                       {gpu::kBindPathLights, kTexels, kStage},
                       {gpu::kBindPathScene, kTexels, kStage},
                       {gpu::kBindPathEnvironment, kTexels, kStage},
                       {gpu::kBindPathLighting, kTexels, kStage},
                       {gpu::kBindPathEnvironmentMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                       {gpu::kBindPathMean, kStorage, kStage},
                       {gpu::kBindPathM2, kStorage, kStage},
                       {gpu::kBindPathLightingTable, kTexels, kStage},
                       {gpu::kBindPathEmitters, kTexels, kStage},
                       {gpu::kBindPathEmitterProbability, kTexels, kStage},
                       {gpu::kBindPathGBufferHit, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                       {gpu::kBindPathCounters, kStorage, kStage},
                       {gpu::kBindPathDfg, kTexels, kStage},
                       {gpu::kBindPathMeanTexels, kTexels, kStage},
                       {gpu::kBindPathM2Texels, kTexels, kStage},
                       {gpu::kBindPathCounterTexels, kTexels, kStage}});
    return b;
}

void PathTracePass::bind(vk::Bindings& b, const GpuScene& scene, const GpuBvh& bvh, const LightingTable& table,
                         const GBuffer& gbuffer, const PathAccumulation& accum) {
    using namespace vk::use;
    bvh.bind(b, gpu::kBindPathBvh, kComputeTexels);
    b.texelBuffer(gpu::kBindPathVertices, scene.vertices, scene.vertexTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathIndices, scene.indices, scene.indexTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathMaterials, scene.materials, scene.materialTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathLights, scene.lights, scene.lightTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathScene, scene.uniforms, scene.uniformTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathEnvironment, scene.environment, scene.environmentTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathLighting, scene.environmentLighting, scene.environmentLightingTexels, kComputeTexels)
        .sampledImage(gpu::kBindPathEnvironmentMap, scene.environmentMap.image(), scene.environmentMap.view(),
                      scene.environmentMap.sampler(), kComputeSampled)
        .storageBuffer(gpu::kBindPathMean, accum.radiance.mean, kComputeReadWrite)
        .storageBuffer(gpu::kBindPathM2, accum.radiance.m2, kComputeReadWrite)
        .texelBuffer(gpu::kBindPathLightingTable, *table.buffer, *table.texels, kComputeTexels)
        .texelBuffer(gpu::kBindPathEmitters, scene.emitterTable, scene.emitterTableTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathEmitterProbability, scene.emitterProbability, scene.emitterProbabilityTexels,
                     kComputeTexels)
        .storageImage(gpu::kBindPathGBufferHit, gbuffer.channels[gpu::kGBufferHit], kComputeRead)
        .storageBuffer(gpu::kBindPathCounters, accum.counters, kComputeReadWrite)
        .texelBuffer(gpu::kBindPathDfg, scene.dfg, scene.dfgTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathMeanTexels, accum.radiance.mean, accum.radiance.meanTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathM2Texels, accum.radiance.m2, accum.radiance.m2Texels, kComputeTexels)
        .texelBuffer(gpu::kBindPathCounterTexels, accum.counters, accum.counterTexels, kComputeTexels);
    scene.textures.declare(b, kComputeSampled);
}

Result<PathTracePass> PathTracePass::create(const PassContext& pc, const Variant& variant) {
    const VkDescriptorSetLayout sets[] = {pc.textures};
    PathTracePass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_path_trace_comp), bindings(),
                                                        sizeof(gpu::PathTraceParams), constants(variant), sets));
    return p;
}

void PathTracePass::record(vk::Recorder& rec, const GpuScene& scene, const GpuBvh& bvh, const LightingTable& table,
                           const GBuffer& gbuffer, const PathAccumulation& accum,
                           const gpu::PathTraceParams& params) const {
    vk::Bindings b;
    bind(b, scene, bvh, table, gbuffer, accum);
    const VkDescriptorSet sets[] = {scene.textures.set()};
    rec.beginPass(kName);
    rec.dispatch(m_pipeline, params, b, groupsFor(params.size, gpu::kPathTile), sets);
    rec.endPass();
}

} // namespace penumbra::render
