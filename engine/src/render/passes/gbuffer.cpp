// The G-buffer pass (gbuffer.h).
#include "render/passes/gbuffer.h"

#include "gbuffer.frag.spv.h"
#include "gbuffer.vert.spv.h"

namespace penumbra::render {

Result<GBuffer> GBuffer::create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width, uint32_t height) {
    GBuffer g;
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i) {
        PENUMBRA_ASSIGN(g.channels[i],
                        vk::Image::create(device, alloc,
                                          {width, height, kGBufferFormat,
                                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT |
                                               VK_IMAGE_USAGE_TRANSFER_SRC_BIT}));
    }
    PENUMBRA_ASSIGN(g.depth,
                    vk::Image::create(device, alloc,
                                      {width, height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                       VK_IMAGE_ASPECT_DEPTH_BIT}));
    return g;
}

Result<GBufferPass> GBufferPass::create(const PassContext& pc, const Variant& features) {
    vk::GraphicsDesc d;
    d.vertex = PENUMBRA_SPIRV(kSpirv_gbuffer_vert);
    d.fragment = PENUMBRA_SPIRV(kSpirv_gbuffer_frag);
    d.colorFormats.assign(gpu::kGBufferAttachments, kGBufferFormat);
    d.depthFormat = kDepthFormat;
    d.cullMode = VK_CULL_MODE_NONE; // thin and open geometry is shaded from both sides
    d.bindings = {{gpu::kBindRasterVertices, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
                  {gpu::kBindRasterIndices, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
                  {gpu::kBindRasterMaterials, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
    d.extraSets = {pc.textures};
    d.pushConstantBytes = sizeof(gpu::RasterParams);
    d.pushConstantStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    d.fragmentConstants = materialConstants(features);
    GBufferPass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::graphics(pc.ctx, d));
    return p;
}

void GBufferPass::record(vk::Recorder& rec, const GpuScene& scene, const GBuffer& gbuffer,
                         const gpu::RasterParams& params) const {
    vk::Bindings b;
    b.texelBuffer(gpu::kBindRasterVertices, scene.vertices, scene.vertexTexels, vk::use::kVertexTexels)
        .texelBuffer(gpu::kBindRasterIndices, scene.indices, scene.indexTexels, vk::use::kVertexTexels)
        .texelBuffer(gpu::kBindRasterMaterials, scene.materials, scene.materialTexels, vk::use::kFragmentTexels);
    scene.textures.declare(b, vk::use::kFragmentSampled);
    vk::RenderTargets targets;
    VkClearValue noHit{};
    noHit.color.uint32[0] = noHit.color.uint32[3] = gpu::kGBufferNoHit; // hit.x and surface.w
    for (uint32_t i = 0; i < gpu::kGBufferAttachments; ++i) {
        // Albedo and emission are read only where hit: they need no clear.
        const bool cleared = i != gpu::kGBufferAlbedo && i != gpu::kGBufferEmission;
        targets.colors.push_back({vk::Use::of(gbuffer.channels[i], vk::use::kColorAttachment, true),
                                  gbuffer.channels[i].view(),
                                  cleared ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                  VK_ATTACHMENT_STORE_OP_STORE, noHit});
    }
    VkClearValue clearDepth{};
    clearDepth.depthStencil = {1.0f, 0};
    targets.depth = vk::Attachment{vk::Use::of(gbuffer.depth, vk::use::kDepthAttachment, true), gbuffer.depth.view(),
                                   VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_DONT_CARE, clearDepth};
    targets.extent = gbuffer.depth.extent();
    const VkDescriptorSet sets[] = {scene.textures.set()};
    rec.beginPass(kName);
    rec.draw(m_pipeline, params, b, targets, scene.indexCount, sets); // one vertex per triangle corner (gbuffer.vert)
    rec.endPass();
}

} // namespace penumbra::render
