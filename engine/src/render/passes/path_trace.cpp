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

Result<PathTracePass> PathTracePass::create(const PassContext& pc, const Variant& variant) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    std::vector<vk::BindingDesc> bindings;
    GpuBvh::addBindings(bindings, gpu::kBindPathBvh, kStage);
    bindings.insert(bindings.end(),
                    {{gpu::kBindPathVertices, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathIndices, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathMaterials, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathLights, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathScene, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathEnvironment, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathLighting, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathEnvironmentMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                     {gpu::kBindPathMean, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathM2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathLightingTable, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathEmitters, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathEmitterProbability, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathGBufferHit, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                     {gpu::kBindPathCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathDfg, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage}});
    const VkDescriptorSetLayout sets[] = {pc.textures};
    PathTracePass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_path_trace_comp), bindings,
                                                        sizeof(gpu::PathTraceParams), constants(variant), sets));
    return p;
}

void PathTracePass::record(vk::Recorder& rec, const GpuScene& scene, const GpuBvh& bvh, const LightingTable& table,
                           const GBuffer& gbuffer, const vk::Buffer& mean, const vk::Buffer& m2,
                           const vk::Buffer& counters, const gpu::PathTraceParams& params) const {
    using namespace vk::use;
    vk::Bindings b;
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
        .storageBuffer(gpu::kBindPathMean, mean, kComputeReadWrite)
        .storageBuffer(gpu::kBindPathM2, m2, kComputeReadWrite)
        .texelBuffer(gpu::kBindPathLightingTable, *table.buffer, *table.texels, kComputeTexels)
        .texelBuffer(gpu::kBindPathEmitters, scene.emitterTable, scene.emitterTableTexels, kComputeTexels)
        .texelBuffer(gpu::kBindPathEmitterProbability, scene.emitterProbability, scene.emitterProbabilityTexels,
                     kComputeTexels)
        .storageImage(gpu::kBindPathGBufferHit, gbuffer.channels[gpu::kGBufferHit], kComputeRead)
        .storageBuffer(gpu::kBindPathCounters, counters, kComputeReadWrite)
        .texelBuffer(gpu::kBindPathDfg, scene.dfg, scene.dfgTexels, kComputeTexels);
    scene.textures.declare(b, kComputeSampled);
    const VkDescriptorSet sets[] = {scene.textures.set()};
    rec.beginPass(kName);
    rec.dispatch(m_pipeline, params, b, groupsFor(params.size, gpu::kPathTile), sets);
    rec.endPass();
}

} // namespace penumbra::render
