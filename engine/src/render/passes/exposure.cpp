// Automatic exposure (exposure.h).
#include "render/passes/exposure.h"

#include "exposure.comp.spv.h"

namespace penumbra::render {

namespace {

uint32_t partialsFor(uint32_t pixels) {
    return (pixels + gpu::kExposurePixelsPerGroup - 1) / gpu::kExposurePixelsPerGroup;
}

} // namespace

static_assert(gpu::kExposurePixelsPerGroup == gpu::kExposureGroupSize * gpu::kExposurePixelsPerThread);

Result<ExposureTargets> ExposureTargets::create(VkDevice device, vk::MemoryAllocator& alloc, uint32_t pixels) {
    ExposureTargets t;
    t.pixels = pixels;
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    PENUMBRA_ASSIGN(t.partials, vk::Buffer::create(device, alloc, partialsFor(pixels) * sizeof(gpu::ExposurePartialGpu),
                                                   usage, vk::MemoryUsage::GpuOnly));
    PENUMBRA_ASSIGN(t.result,
                    vk::Buffer::create(device, alloc, sizeof(gpu::ExposureGpu), usage, vk::MemoryUsage::GpuOnly));
    PENUMBRA_ASSIGN(t.readback, vk::Buffer::create(device, alloc, sizeof(gpu::ExposureGpu),
                                                   VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback));
    return t;
}

Result<ExposurePass> ExposurePass::create(const PassContext& pc, const Variant&) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    const vk::BindingDesc bindings[] = {{gpu::kBindExposureRadiance, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindExposurePartials, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                        {gpu::kBindExposureResult, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage}};
    ExposurePass p;
    PENUMBRA_ASSIGN(p.m_pipeline, vk::Pipeline::compute(pc.ctx, PENUMBRA_SPIRV(kSpirv_exposure_comp), bindings,
                                                        sizeof(gpu::ExposureParams)));
    return p;
}

void ExposurePass::record(vk::Recorder& rec, const vk::Buffer& radiance, const ExposureTargets& targets) const {
    using namespace vk::use;
    gpu::ExposureParams params{targets.pixels, partialsFor(targets.pixels), 0, 0};
    rec.beginPass(kName);
    // Phase 0 writes the partials; phase 1 reads them and writes the result.
    vk::Bindings b;
    b.storageBuffer(gpu::kBindExposureRadiance, radiance, kComputeRead)
        .storageBuffer(gpu::kBindExposurePartials, targets.partials, kComputeReadWrite)
        .storageBuffer(gpu::kBindExposureResult, targets.result, kComputeWrite);
    rec.dispatch(m_pipeline, params, b, {params.partials, 1, 1});
    params.phase = 1;
    rec.dispatch(m_pipeline, params, b, {1, 1, 1});
    rec.endPass();
}

} // namespace penumbra::render
