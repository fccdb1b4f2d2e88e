// The depth-of-field gather (dof_gather.h).
#include "render/passes/dof_gather.h"

#include "dof_gather.comp.spv.h"

namespace penumbra::render {

Result<DofTargets> DofTargets::create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t width, uint32_t height) {
    const VkDeviceSize pixels = VkDeviceSize(width) * height;
    const VkDeviceSize tiles =
        VkDeviceSize((width + gpu::kDofTile - 1) / gpu::kDofTile) * ((height + gpu::kDofTile - 1) / gpu::kDofTile);
    const VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    DofTargets t;
    const std::pair<vk::Buffer*, VkDeviceSize> buffers[] = {
        {&t.cocs, 8 * pixels}, {&t.tiles, 4 * tiles}, {&t.image, 16 * pixels}};
    for (const auto& [buffer, bytes] : buffers)
        PENUMBRA_ASSIGN(*buffer, vk::Buffer::create(device, alloc, bytes, usage | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                                                    vk::MemoryUsage::GpuOnly));
    PENUMBRA_ASSIGN(t.imageTexels, vk::BufferView::create(device, t.image, VK_FORMAT_R32G32B32A32_SFLOAT));
    return t;
}

Result<DofGatherPass> DofGatherPass::create(const PassContext& pc, const Variant&) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    const vk::BindingDesc bindings[] = {{gpu::kBindDofRadiance, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindDofSurface, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kStage},
                                        {gpu::kBindDofCoc, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindDofOut, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindDofTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage}};
    DofGatherPass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_dof_gather_comp), bindings,
                                                        sizeof(gpu::DofParams)));
    return p;
}

void DofGatherPass::record(vk::Recorder& rec, const vk::Buffer& radiance, const GBuffer& gbuffer,
                           const DofTargets& targets, gpu::DofParams params) const {
    using namespace vk::use;
    // Phase 0 writes each pixel's radius and its tile's largest; phase 1 gathers with them.
    vk::Bindings b;
    b.storageBuffer(gpu::kBindDofRadiance, radiance, kComputeRead)
        .storageImage(gpu::kBindDofSurface, gbuffer.channels[gpu::kGBufferSurface], kComputeRead)
        .storageBuffer(gpu::kBindDofCoc, targets.cocs, kComputeReadWrite)
        .storageBuffer(gpu::kBindDofOut, targets.image, kComputeWrite)
        .storageBuffer(gpu::kBindDofTiles, targets.tiles, kComputeReadWrite);
    rec.beginPass(kName);
    rec.fill(targets.tiles, 0); // each tile's largest radius starts at 0
    for (uint32_t phase = 0; phase < 2; ++phase) {
        params.phase = phase;
        rec.dispatch(m_pipeline, params, b, groupsFor(params.size, gpu::kDofTile));
    }
    rec.endPass();
}

} // namespace penumbra::render
