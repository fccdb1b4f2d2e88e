// The deferred pass (deferred.h).
#include "render/passes/deferred.h"

#include "deferred.comp.spv.h"
#include "deferred_classify.comp.spv.h"
#include "shared/spec_constants.h"

namespace penumbra::render {

Result<DeferredTiles> DeferredTiles::create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width,
                                            uint32_t height) {
    DeferredTiles t;
    t.capacity = gpu::deferredTileCount({width, height});
    PENUMBRA_ASSIGN(t.heads,
                    vk::Buffer::create(device, alloc, sizeof(gpu::DeferredTileListGpu) * gpu::kDeferredTileLists,
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                           VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                       vk::MemoryUsage::GpuOnly));
    PENUMBRA_ASSIGN(t.tiles, vk::Buffer::create(device, alloc, VkDeviceSize(4) * gpu::kDeferredTileLists * t.capacity,
                                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::GpuOnly));
    return t;
}

std::vector<vk::SpecConstant> DeferredPass::constants(const Variant& variant, uint32_t tiles) {
    return {{gpu::kSpecDeferredView, variant.view},
            {gpu::kSpecDeferredBrdfModel, variant.brdf},
            {gpu::kSpecDeferredEnvironmentLit, uint32_t(variant.environmentLit)},
            {gpu::kSpecDeferredEnergyCompensation, uint32_t(variant.energyCompensation)},
            {gpu::kSpecDeferredSkybox, uint32_t(variant.skybox)},
            {gpu::kSpecDeferredLightCount, variant.lightCount},
            {gpu::kSpecDeferredLightKinds, variant.lightKinds},
            {gpu::kSpecDeferredFirstSample, uint32_t(variant.firstSample)},
            {gpu::kSpecDeferredTiles, tiles}};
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
                                     {gpu::kBindDeferredIrradiance, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                                     {gpu::kBindDeferredPrefiltered, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                                     {gpu::kBindDeferredDfg, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                                     {gpu::kBindDeferredSkybox, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                                     {gpu::kBindDeferredTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                     {gpu::kBindDeferredMeanTexels, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                                     {gpu::kBindDeferredM2Texels, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage}});
    DeferredPass p;
    const auto pipeline = [&](uint32_t tiles) {
        return vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_deferred_comp), bindings,
                                     sizeof(gpu::DeferredParams), constants(variant, tiles));
    };
    if (variant.view != gpu::kViewShaded) {
        PENUMBRA_ASSIGN(p.m_whole, pipeline(gpu::kDeferredTilesAll));
        return p;
    }
    const vk::BindingDesc classify[] = {{gpu::kBindClassifySurface, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                                        {gpu::kBindClassifyHeads, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindClassifyTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage}};
    PENUMBRA_ASSIGN(p.m_classify, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_deferred_classify_comp), classify,
                                                        sizeof(gpu::DeferredClassifyParams)));
    for (uint32_t l = 0; l < gpu::kDeferredTileLists; ++l)
        PENUMBRA_ASSIGN(p.m_list[l], pipeline(gpu::kDeferredTilesSky + l));
    return p;
}

void DeferredPass::record(vk::Recorder& rec, const GpuScene& scene, const DeferredLighting& lighting,
                          const GBuffer& gbuffer, const DeferredTiles& tiles, const Accumulation& accum,
                          const gpu::DeferredParams& params) const {
    using namespace vk::use;
    vk::Bindings b;
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i)
        b.storageImage(gpu::kBindDeferredGBuffer + i, gbuffer.channels[i], kComputeRead);
    b.storageBuffer(gpu::kBindDeferredMean, accum.mean, kComputeReadWrite)
        .storageBuffer(gpu::kBindDeferredM2, accum.m2, kComputeReadWrite)
        .texelBuffer(gpu::kBindDeferredMeanTexels, accum.mean, accum.meanTexels, kComputeTexels)
        .texelBuffer(gpu::kBindDeferredM2Texels, accum.m2, accum.m2Texels, kComputeTexels)
        .texelBuffer(gpu::kBindDeferredMaterials, scene.materials, scene.materialTexels, kComputeTexels)
        .storageBuffer(gpu::kBindDeferredScene, scene.uniforms, kComputeRead)
        .texelBuffer(gpu::kBindDeferredLights, scene.lights, scene.lightTexels, kComputeTexels)
        .texelBuffer(gpu::kBindDeferredIrradiance, *lighting.irradiance, *lighting.irradianceTexels, kComputeTexels)
        .sampledImage(gpu::kBindDeferredPrefiltered, lighting.prefiltered->image(), lighting.prefiltered->cubeView(),
                      lighting.prefiltered->sampler(), kComputeSampled)
        .texelBuffer(gpu::kBindDeferredDfg, scene.dfg, scene.dfgTexels, kComputeTexels)
        .sampledImage(gpu::kBindDeferredSkybox, lighting.skybox->image(), lighting.skybox->cubeView(),
                      lighting.skybox->sampler(), kComputeSampled)
        .storageBuffer(gpu::kBindDeferredTiles, tiles.tiles, kComputeRead);
    rec.beginPass(kName);
    if (m_whole.handle() != VK_NULL_HANDLE) {
        rec.dispatch(m_whole, params, b, groupsFor(params.size, gpu::kDeferredTile));
    } else {
        rec.fill(tiles.heads, 0);
        vk::Bindings c;
        c.storageImage(gpu::kBindClassifySurface, gbuffer.channels[gpu::kGBufferSurface], kComputeRead)
            .storageBuffer(gpu::kBindClassifyHeads, tiles.heads, kComputeReadWrite)
            .storageBuffer(gpu::kBindClassifyTiles, tiles.tiles, kComputeWrite);
        const glm::uvec2 tileGrid = gpu::deferredTileGrid(params.size);
        rec.dispatch(m_classify, gpu::DeferredClassifyParams{params.size, tiles.capacity, 0u}, c,
                     {(tileGrid.x + gpu::kClassifyTilesPerGroup - 1u) / gpu::kClassifyTilesPerGroup, tileGrid.y, 1u});
        for (uint32_t l = 0; l < gpu::kDeferredTileLists; ++l)
            rec.dispatchIndirect(m_list[l], params, b, tiles.heads, l * sizeof(gpu::DeferredTileListGpu));
    }
    rec.endPass();
}

} // namespace penumbra::render
