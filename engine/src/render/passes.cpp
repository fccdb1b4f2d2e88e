// Pipelines and command recording for the G-buffer, deferred, encode and environment-cube passes.
#include "render/passes.h"

#include <algorithm>

#include "render/env_sphere.h"

#include "cube_downsample.comp.spv.h"
#include "deferred.comp.spv.h"
#include "dof_gather.comp.spv.h"
#include "encode.frag.spv.h"
#include "env_cube.comp.spv.h"
#include "env_prefilter.comp.spv.h"
#include "fullscreen.vert.spv.h"
#include "gbuffer.frag.spv.h"
#include "gbuffer.vert.spv.h"
#include "path_trace.comp.spv.h"
#include "vk/context.h"
#include "vk/sync.h"

namespace penumbra::render {

namespace {

void setViewport(VkCommandBuffer cmd, VkExtent2D e) {
    VkViewport vp{0.0f, 0.0f, float(e.width), float(e.height), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, e};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

VkRenderingAttachmentInfo attachment(const vk::Image& image, VkAttachmentLoadOp load, VkClearValue clear) {
    VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    a.imageView = image.view();
    a.imageLayout = VK_IMAGE_LAYOUT_GENERAL;
    a.loadOp = load;
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.clearValue = clear;
    return a;
}

// Specialisation constants 0..5 of every shader that reads materials (lib/textures.glsl,
// lib/materials.glsl), for this scene's materials.
std::vector<uint32_t> materialConstants(const MaterialFeatures& f) {
    return {f.baseColorClasses,         f.emissiveClasses, f.normalClasses,
            f.metallicRoughnessClasses, f.anyAlphaMask,    f.anyPattern};
}

} // namespace

Result<GBuffer> GBuffer::create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width, uint32_t height) {
    GBuffer g;
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i) {
        auto img = vk::Image::create(
            device, alloc,
            {width, height, kGBufferFormat,
             VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
        PENUMBRA_TRY(img);
        g.channels[i] = std::move(*img);
    }
    auto depth = vk::Image::create(
        device, alloc,
        {width, height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT});
    PENUMBRA_TRY(depth);
    g.depth = std::move(*depth);
    return g;
}

Result<GBufferPass> GBufferPass::create(vk::Context& ctx, VkDescriptorSetLayout textures, MaterialFeatures features) {
    vk::GraphicsDesc d;
    d.vertex = PENUMBRA_SPIRV(kSpirv_gbuffer_vert);
    d.fragment = PENUMBRA_SPIRV(kSpirv_gbuffer_frag);
    d.colorFormats.assign(gpu::kGBufferAttachments, kGBufferFormat);
    d.depthFormat = kDepthFormat;
    d.cullMode = VK_CULL_MODE_NONE; // thin and open geometry is shaded from both sides
    d.bindings = {{gpu::kBindRasterVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
                  {gpu::kBindRasterIndices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
                  {gpu::kBindRasterMaterials, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
    d.extraSets = {textures};
    d.pushConstantBytes = sizeof(gpu::RasterParams);
    d.pushConstantStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    d.fragmentConstants = materialConstants(features);
    GBufferPass p;
    auto pipeline = vk::Pipeline::graphics(ctx, d);
    PENUMBRA_TRY(pipeline);
    p.m_pipeline = std::move(*pipeline);
    return p;
}

void GBufferPass::record(const vk::Context& ctx, VkCommandBuffer cmd, const GpuScene& scene, const GBuffer& gbuffer,
                         const gpu::RasterParams& params) const {
    std::array<VkRenderingAttachmentInfo, gpu::kGBufferAttachments> colors;
    VkClearValue noHit{};
    noHit.color.uint32[0] = noHit.color.uint32[3] = gpu::kGBufferNoHit; // hit.x and surface.w
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i)
        colors[i] = attachment(gbuffer.channels[i], VK_ATTACHMENT_LOAD_OP_CLEAR, noHit);
    colors[gpu::kGBufferAlbedo].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE; // read only where hit
    colors[gpu::kGBufferEmission].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    VkClearValue clearDepth{};
    clearDepth.depthStencil = {1.0f, 0};
    VkRenderingAttachmentInfo depthAtt = attachment(gbuffer.depth, VK_ATTACHMENT_LOAD_OP_CLEAR, clearDepth);
    depthAtt.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    const VkExtent2D extent = gbuffer.depth.extent();
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = {{0, 0}, extent};
    info.layerCount = 1;
    info.colorAttachmentCount = uint32_t(colors.size());
    info.pColorAttachments = colors.data();
    info.pDepthAttachment = &depthAtt;
    vkCmdBeginRendering(cmd, &info);
    setViewport(cmd, extent);
    vk::bindWithParams(cmd, m_pipeline, params);
    vk::PushDescriptors()
        .storageBuffer(gpu::kBindRasterVertices, scene.vertices.handle())
        .storageBuffer(gpu::kBindRasterIndices, scene.indices.handle())
        .uniformTexelBuffer(gpu::kBindRasterMaterials, scene.materialTexels.handle())
        .push(ctx, cmd, m_pipeline);
    const VkDescriptorSet textures = scene.textures.set();
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m_pipeline.layout(), gpu::kTextureSet, 1, &textures,
                            0, nullptr);
    vkCmdDraw(cmd, scene.indexCount, 1, 0, 0); // one vertex per triangle corner (gbuffer.vert)
    vkCmdEndRendering(cmd);
}

Result<DeferredPass> DeferredPass::create(vk::Context& ctx, DeferredVariant variant) {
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
    const uint32_t constants[] = {variant.view, variant.brdf, variant.environmentLit ? 1u : 0u,
                                  uint32_t(variant.energyCompensation), uint32_t(variant.skybox)};
    DeferredPass p;
    auto pipeline = vk::Pipeline::compute(ctx, PENUMBRA_SPIRV(kSpirv_deferred_comp), bindings,
                                          sizeof(gpu::DeferredParams), constants);
    PENUMBRA_TRY(pipeline);
    p.m_pipeline = std::move(*pipeline);
    return p;
}

void DeferredPass::record(const vk::Context& ctx, VkCommandBuffer cmd, const GpuScene& scene,
                          const DeferredLighting& lighting, const GBuffer& gbuffer, const vk::Buffer& mean,
                          const vk::Buffer& m2, const gpu::DeferredParams& params) const {
    vk::bindWithParams(cmd, m_pipeline, params);
    vk::PushDescriptors d;
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i)
        d.storageImage(gpu::kBindDeferredGBuffer + i, gbuffer.channels[i].view());
    d.storageBuffer(gpu::kBindDeferredMean, mean.handle())
        .storageBuffer(gpu::kBindDeferredM2, m2.handle())
        .uniformTexelBuffer(gpu::kBindDeferredMaterials, scene.materialTexels.handle())
        .storageBuffer(gpu::kBindDeferredScene, scene.uniforms.handle())
        .uniformTexelBuffer(gpu::kBindDeferredLights, scene.lightTexels.handle())
        .storageBuffer(gpu::kBindDeferredIrradiance, lighting.irradiance->handle())
        .sampledImage(gpu::kBindDeferredPrefiltered, lighting.prefiltered->cubeView(), lighting.prefiltered->sampler())
        .storageBuffer(gpu::kBindDeferredDfg, scene.dfg.handle())
        .sampledImage(gpu::kBindDeferredSkybox, lighting.skybox->cubeView(), lighting.skybox->sampler())
        .push(ctx, cmd, m_pipeline);
    const uint32_t t = gpu::kDeferredTile;
    vkCmdDispatch(cmd, (params.size.x + t - 1) / t, (params.size.y + t - 1) / t, 1);
}

Result<DofGatherPass> DofGatherPass::create(vk::Context& ctx) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    const vk::BindingDesc bindings[] = {{gpu::kBindDofRadiance, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindDofSurface, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                                        {gpu::kBindDofCoc, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindDofOut, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindDofTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage}};
    DofGatherPass p;
    auto pipeline =
        vk::Pipeline::compute(ctx, PENUMBRA_SPIRV(kSpirv_dof_gather_comp), bindings, sizeof(gpu::DofParams), {});
    PENUMBRA_TRY(pipeline);
    p.m_pipeline = std::move(*pipeline);
    return p;
}

void DofGatherPass::record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance,
                           const GBuffer& gbuffer, const vk::Buffer& cocs, const vk::Buffer& tiles,
                           const vk::Buffer& out, gpu::DofParams params) const {
    vkCmdFillBuffer(cmd, tiles.handle(), 0, VK_WHOLE_SIZE, 0); // each tile's largest radius starts at 0
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vk::PushDescriptors d;
    d.storageBuffer(gpu::kBindDofRadiance, radiance.handle())
        .storageImage(gpu::kBindDofSurface, gbuffer.channels[gpu::kGBufferSurface].view())
        .storageBuffer(gpu::kBindDofCoc, cocs.handle())
        .storageBuffer(gpu::kBindDofOut, out.handle())
        .storageBuffer(gpu::kBindDofTiles, tiles.handle());
    const uint32_t t = gpu::kDofTile;
    for (uint32_t phase = 0; phase < 2; ++phase) {
        params.phase = phase;
        vk::bindWithParams(cmd, m_pipeline, params);
        d.push(ctx, cmd, m_pipeline);
        vkCmdDispatch(cmd, (params.size.x + t - 1) / t, (params.size.y + t - 1) / t, 1);
        if (phase == 0) // the radii and their maximum, read by every gather
            vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                              VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    }
}

Result<PathTracePass> PathTracePass::create(vk::Context& ctx, VkDescriptorSetLayout textures, PathVariant variant) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    std::vector<vk::BindingDesc> bindings;
    GpuBvh::addBindings(bindings, gpu::kBindPathBvh, kStage);
    bindings.insert(bindings.end(),
                    {{gpu::kBindPathVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathIndices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathMaterials, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathLights, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathScene, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathEnvironment, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathLighting, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathEnvironmentMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                     {gpu::kBindPathMean, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathM2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathLightingTable, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathEmitters, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathEmitterProbability, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kStage},
                     {gpu::kBindPathGBufferHit, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                     {gpu::kBindPathCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                     {gpu::kBindPathDfg, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage}});
    std::vector<uint32_t> constants = materialConstants(variant.features); // then path_trace.comp's 6..8
    constants.insert(constants.end(),
                     {variant.brdf, variant.normalStrategy, uint32_t(variant.fromGBuffer), variant.envSampling,
                      kEnvSphereSubdivisions, variant.sampling, uint32_t(variant.energyCompensation),
                      uint32_t(variant.punctualLights), uint32_t(variant.emitterSampling), uint32_t(variant.thinLens),
                      uint32_t(variant.sobol)});
    const VkDescriptorSetLayout sets[] = {textures};
    PathTracePass p;
    auto pipeline = vk::Pipeline::compute(ctx, PENUMBRA_SPIRV(kSpirv_path_trace_comp), bindings,
                                          sizeof(gpu::PathTraceParams), constants, sets);
    PENUMBRA_TRY(pipeline);
    p.m_sphere = variant.envSampling == gpu::kEnvSamplingSphere;
    p.m_pipeline = std::move(*pipeline);
    return p;
}

void PathTracePass::record(const vk::Context& ctx, VkCommandBuffer cmd, const GpuScene& scene, const GpuBvh& bvh,
                           const GBuffer& gbuffer, const vk::Buffer& mean, const vk::Buffer& m2,
                           const vk::Buffer& counters, const gpu::PathTraceParams& params) const {
    vk::bindWithParams(cmd, m_pipeline, params);
    vk::PushDescriptors d;
    bvh.push(d, gpu::kBindPathBvh);
    d.storageBuffer(gpu::kBindPathVertices, scene.vertices.handle())
        .storageBuffer(gpu::kBindPathIndices, scene.indices.handle())
        .uniformTexelBuffer(gpu::kBindPathMaterials, scene.materialTexels.handle())
        .uniformTexelBuffer(gpu::kBindPathLights, scene.lightTexels.handle())
        .storageBuffer(gpu::kBindPathScene, scene.uniforms.handle())
        .storageBuffer(gpu::kBindPathEnvironment, scene.environment.handle())
        .storageBuffer(gpu::kBindPathLighting, scene.environmentLighting.handle())
        .sampledImage(gpu::kBindPathEnvironmentMap, scene.environmentMap.view(), scene.environmentMap.sampler())
        .storageBuffer(gpu::kBindPathMean, mean.handle())
        .storageBuffer(gpu::kBindPathM2, m2.handle())
        .uniformTexelBuffer(gpu::kBindPathLightingTable,
                            m_sphere ? scene.lightingSphereTexels.handle() : scene.lightingTableTexels.handle())
        .uniformTexelBuffer(gpu::kBindPathEmitters, scene.emitterTableTexels.handle())
        .uniformTexelBuffer(gpu::kBindPathEmitterProbability, scene.emitterProbabilityTexels.handle())
        .storageImage(gpu::kBindPathGBufferHit, gbuffer.channels[gpu::kGBufferHit].view())
        .storageBuffer(gpu::kBindPathCounters, counters.handle())
        .storageBuffer(gpu::kBindPathDfg, scene.dfg.handle())
        .push(ctx, cmd, m_pipeline);
    const VkDescriptorSet textures = scene.textures.set();
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m_pipeline.layout(), gpu::kTextureSet, 1, &textures, 0,
                            nullptr);
    const uint32_t t = gpu::kPathTile;
    vkCmdDispatch(cmd, (params.size.x + t - 1) / t, (params.size.y + t - 1) / t, 1);
}

Result<EncodePass> EncodePass::create(vk::Context& ctx, VkFormat targetFormat) {
    vk::GraphicsDesc d;
    d.vertex = PENUMBRA_SPIRV(kSpirv_fullscreen_vert);
    d.fragment = PENUMBRA_SPIRV(kSpirv_encode_frag);
    d.colorFormats = {targetFormat};
    d.bindings = {{gpu::kBindEncodeRadiance, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
                  {gpu::kBindEncodeCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
    d.pushConstantBytes = sizeof(gpu::EncodeParams);
    d.pushConstantStages = VK_SHADER_STAGE_FRAGMENT_BIT;
    EncodePass p;
    auto pipeline = vk::Pipeline::graphics(ctx, d);
    PENUMBRA_TRY(pipeline);
    p.m_pipeline = std::move(*pipeline);
    return p;
}

void EncodePass::record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance,
                        const vk::Buffer& counters, const vk::Image& target, const gpu::EncodeParams& params) const {
    draw(ctx, cmd, radiance, counters, attachment(target, VK_ATTACHMENT_LOAD_OP_DONT_CARE, {}), target.extent(),
         params);
}

void EncodePass::record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance,
                        const vk::Buffer& counters, VkImageView target, VkExtent2D extent,
                        const gpu::EncodeParams& params) const {
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = target;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    draw(ctx, cmd, radiance, counters, color, extent, params);
}

void EncodePass::draw(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& radiance,
                      const vk::Buffer& counters, const VkRenderingAttachmentInfo& color, VkExtent2D extent,
                      const gpu::EncodeParams& params) const {
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = {{0, 0}, extent};
    info.layerCount = 1;
    info.colorAttachmentCount = 1;
    info.pColorAttachments = &color;
    vkCmdBeginRendering(cmd, &info);
    setViewport(cmd, extent);
    vk::bindWithParams(cmd, m_pipeline, params);
    vk::PushDescriptors()
        .storageBuffer(gpu::kBindEncodeRadiance, radiance.handle())
        .storageBuffer(gpu::kBindEncodeCounters, counters.handle())
        .push(ctx, cmd, m_pipeline);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
}

Result<EnvCubePass> EnvCubePass::create(vk::Context& ctx) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    const vk::BindingDesc convert[] = {{gpu::kBindEnvironment, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                       {gpu::kBindEnvironmentMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                                       {gpu::kBindEnvCubeTarget, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage}};
    const vk::BindingDesc downsample[] = {{gpu::kBindEnvCubeSource, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                                          {gpu::kBindEnvCubeTarget, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage}};
    EnvCubePass p;
    auto c = vk::Pipeline::compute(ctx, PENUMBRA_SPIRV(kSpirv_env_cube_comp), convert, sizeof(gpu::EnvCubeParams));
    PENUMBRA_TRY(c);
    auto d =
        vk::Pipeline::compute(ctx, PENUMBRA_SPIRV(kSpirv_cube_downsample_comp), downsample, sizeof(gpu::EnvCubeParams));
    PENUMBRA_TRY(d);
    p.m_convert = std::move(*c);
    p.m_downsample = std::move(*d);
    return p;
}

uint32_t EnvCubePass::samplesFor(const Environment& env, uint32_t faceSize) {
    if (env.kind == EnvironmentKind::LatLong && env.map)
        return std::clamp((env.map->width + 4 * faceSize - 1) / (4 * faceSize), 1u, 8u);
    return env.kind == EnvironmentKind::Sky ? 2u : 1u; // the sun disc's edge
}

void EnvCubePass::record(const vk::Context& ctx, VkCommandBuffer cmd, const vk::Buffer& environment,
                         const EnvironmentMap& map, const EnvironmentCube& cube, uint32_t samples) const {
    vk::transition(cmd, cube.image().handle(), VK_IMAGE_ASPECT_COLOR_BIT, vk::kFreshImage, vk::kComputeStorage,
                   cube.levels(), 6);
    const uint32_t g = gpu::kEnvCubeGroupSize;
    uint32_t size = cube.faceSize();
    vk::bindWithParams(cmd, m_convert, gpu::EnvCubeParams{size, samples, 0, 0});
    vk::PushDescriptors()
        .storageBuffer(gpu::kBindEnvironment, environment.handle())
        .sampledImage(gpu::kBindEnvironmentMap, map.view(), map.sampler())
        .storageImage(gpu::kBindEnvCubeTarget, cube.levelView(0))
        .push(ctx, cmd, m_convert);
    vkCmdDispatch(cmd, (size + g - 1) / g, (size + g - 1) / g, 6);
    for (uint32_t level = 1; level < cube.levels(); ++level) {
        // The level above is written; read it.
        vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
        size = std::max(size / 2, 1u);
        vk::bindWithParams(cmd, m_downsample, gpu::EnvCubeParams{size, 1, 0, 0});
        vk::PushDescriptors()
            .storageImage(gpu::kBindEnvCubeSource, cube.levelView(level - 1))
            .storageImage(gpu::kBindEnvCubeTarget, cube.levelView(level))
            .push(ctx, cmd, m_downsample);
        vkCmdDispatch(cmd, (size + g - 1) / g, (size + g - 1) / g, 6);
    }
    vk::transition(cmd, cube.image().handle(), VK_IMAGE_ASPECT_COLOR_BIT, vk::kComputeStorage, vk::kSampledByShaders,
                   cube.levels(), 6);
}

Result<PrefilterPass> PrefilterPass::create(vk::Context& ctx) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    const vk::BindingDesc bindings[] = {{gpu::kBindPrefilterSource, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kStage},
                                        {gpu::kBindPrefilterTarget, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage}};
    PrefilterPass p;
    auto pipeline =
        vk::Pipeline::compute(ctx, PENUMBRA_SPIRV(kSpirv_env_prefilter_comp), bindings, sizeof(gpu::PrefilterParams));
    PENUMBRA_TRY(pipeline);
    p.m_pipeline = std::move(*pipeline);
    return p;
}

void PrefilterPass::record(const vk::Context& ctx, VkCommandBuffer cmd, const EnvironmentCube& source,
                           const EnvironmentCube& target) const {
    vk::transition(cmd, target.image().handle(), VK_IMAGE_ASPECT_COLOR_BIT, vk::kFreshImage, vk::kComputeStorage,
                   target.levels(), 6);
    const uint32_t g = gpu::kEnvCubeGroupSize;
    for (uint32_t level = 0; level < target.levels(); ++level) {
        const uint32_t size = std::max(target.faceSize() >> level, 1u);
        const float roughness = target.levels() > 1 ? float(level) / float(target.levels() - 1) : 0.0f;
        vk::bindWithParams(cmd, m_pipeline,
                           gpu::PrefilterParams{size, roughness, float(source.faceSize()), source.levels()});
        vk::PushDescriptors()
            .sampledImage(gpu::kBindPrefilterSource, source.cubeView(), source.sampler())
            .storageImage(gpu::kBindPrefilterTarget, target.levelView(level))
            .push(ctx, cmd, m_pipeline);
        vkCmdDispatch(cmd, (size + g - 1) / g, (size + g - 1) / g, 6);
    }
    vk::transition(cmd, target.image().handle(), VK_IMAGE_ASPECT_COLOR_BIT, vk::kComputeStorage, vk::kSampledByShaders,
                   target.levels(), 6);
}

gpu::IrradianceGpu irradianceFromCube(const float* texels, uint32_t size) {
    glm::dvec3 coeff[9] = {};
    for (uint32_t f = 0; f < 6; ++f)
        for (uint32_t y = 0; y < size; ++y)
            for (uint32_t x = 0; x < size; ++x) {
                const glm::vec2 st((float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size));
                const glm::vec3 d = gpu::cubeDirection(f, st);
                // Solid angle of the texel: its area on the unit cube face over |d|^3.
                const double len2 = double(glm::dot(d, d));
                const double solidAngle = 4.0 / (double(size) * size) / (len2 * std::sqrt(len2));
                const glm::vec3 n = glm::normalize(d);
                const float* p = texels + ((size_t(f) * size + y) * size + x) * 4;
                const glm::dvec3 radiance(p[0], p[1], p[2]);
                for (uint32_t i = 0; i < 9; ++i)
                    coeff[i] += radiance * double(gpu::shBasis(i, n)) * solidAngle;
            }
    gpu::IrradianceGpu out{};
    for (uint32_t i = 0; i < 9; ++i)
        out.c[i] = glm::vec4(glm::vec3(coeff[i] * double(gpu::shCosineBand(i))), 0.0f);
    return out;
}

} // namespace penumbra::render
