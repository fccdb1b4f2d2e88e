// Pipeline and dispatch of the ray-buffer trace kernel (see bvh_trace_kernel.h).
#include "render/bvh_trace_kernel.h"

#include <vector>

namespace penumbra::render {

Result<BvhTraceKernel> BvhTraceKernel::create(vk::Context& ctx, vk::SpirvCode code) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    std::vector<vk::BindingDesc> bindings = {{gpu::kBindBvhTraceRays, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                             {gpu::kBindBvhTraceHits, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                             {gpu::kBindBvhTraceCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage}};
    GpuBvh::addBindings(bindings, gpu::kBindBvhTraceBvh, kStage);
    auto pipeline = vk::Pipeline::compute(ctx, code, bindings, sizeof(gpu::BvhTraceParams));
    PENUMBRA_TRY(pipeline);
    BvhTraceKernel k;
    k.m_pipeline = std::move(*pipeline);
    return k;
}

void BvhTraceKernel::record(const vk::Context& ctx, VkCommandBuffer cmd, const GpuBvh& bvh, const vk::Buffer& rays,
                            const vk::Buffer& hits, const vk::Buffer& counters, uint32_t rayCount, bool anyHit) const {
    vk::bindWithParams(cmd, m_pipeline, gpu::BvhTraceParams{rayCount, anyHit ? 1u : 0u});
    vk::PushDescriptors d;
    d.storageBuffer(gpu::kBindBvhTraceRays, rays.handle())
        .storageBuffer(gpu::kBindBvhTraceHits, hits.handle())
        .storageBuffer(gpu::kBindBvhTraceCounters, counters.handle());
    bvh.push(d, gpu::kBindBvhTraceBvh);
    d.push(ctx, cmd, m_pipeline);
    vkCmdDispatch(cmd, (rayCount + gpu::kBvhTraceGroupSize - 1) / gpu::kBvhTraceGroupSize, 1, 1);
}

} // namespace penumbra::render
