// The deferred pass (deferred.h).
#include "render/passes/deferred.h"

#include "deferred.comp.spv.h"
#include "shared/spec_constants.h"

namespace penumbra::render {

std::vector<vk::SpecConstant> DeferredPass::constants(const Variant& variant) {
    return {{gpu::kSpecDeferredView, variant.view},
            {gpu::kSpecDeferredBrdfModel, variant.brdf},
            {gpu::kSpecDeferredEnvironmentLit, uint32_t(variant.environmentLit)},
            {gpu::kSpecDeferredEnergyCompensation, uint32_t(variant.energyCompensation)},
            {gpu::kSpecDeferredSkybox, uint32_t(variant.skybox)},
            {gpu::kSpecDeferredLightCount, variant.lightCount},
            {gpu::kSpecDeferredLightKinds, variant.lightKinds},
            {gpu::kSpecDeferredFirstSample, uint32_t(variant.firstSample)}};
}

Result<DeferredPass> DeferredPass::create(const PassContext& pc, const Variant& variant) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    std::vector<vk::BindingDesc> bindings;
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i)
        bindings.push_back({gpu::kBindDeferredGBuffer + i, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage});
    bindings.insert(bindings.end(), {{gpu::kBindDeferredMean, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                     {gpu::kBindDeferredM2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                     {gpu::kBindDeferredMaterials, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                                     {gpu::kBindDeferredScene, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                     {gpu::kBindDeferredLights, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                                     {gpu::kBindDeferredIrradiance, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                     {gpu::kBindDeferredPrefiltered, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                                     {gpu::kBindDeferredDfg, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                     {gpu::kBindDeferredSkybox, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage}});
    DeferredPass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_deferred_comp), bindings,
                                                        sizeof(gpu::DeferredParams), constants(variant)));
    return p;
}

void DeferredPass::record(vk::Recorder& rec, const GpuScene& scene, const DeferredLighting& lighting,
                          const GBuffer& gbuffer, const vk::Buffer& mean, const vk::Buffer& m2,
                          const gpu::DeferredParams& params) const {
    using namespace vk::use;
    vk::Bindings b;
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i)
        b.storageImage(gpu::kBindDeferredGBuffer + i, gbuffer.channels[i], kComputeRead);
    b.storageBuffer(gpu::kBindDeferredMean, mean, kComputeReadWrite)
        .storageBuffer(gpu::kBindDeferredM2, m2, kComputeReadWrite)
        .texelBuffer(gpu::kBindDeferredMaterials, scene.materials, scene.materialTexels, kComputeTexels)
        .storageBuffer(gpu::kBindDeferredScene, scene.uniforms, kComputeRead)
        .texelBuffer(gpu::kBindDeferredLights, scene.lights, scene.lightTexels, kComputeTexels)
        .storageBuffer(gpu::kBindDeferredIrradiance, *lighting.irradiance, kComputeRead)
        .sampledImage(gpu::kBindDeferredPrefiltered, lighting.prefiltered->image(), lighting.prefiltered->cubeView(),
                      lighting.prefiltered->sampler(), kComputeSampled)
        .storageBuffer(gpu::kBindDeferredDfg, scene.dfg, kComputeRead)
        .sampledImage(gpu::kBindDeferredSkybox, lighting.skybox->image(), lighting.skybox->cubeView(),
                      lighting.skybox->sampler(), kComputeSampled);
    rec.beginPass(kName);
    rec.dispatch(m_pipeline, params, b, groupsFor(params.size, gpu::kDeferredTile));
    rec.endPass();
}

} // namespace penumbra::render
