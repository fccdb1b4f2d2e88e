// Pipeline and dispatch of the ray-buffer trace kernel (see bvh_trace_kernel.h).
#include "render/bvh_trace_kernel.h"

#include <chrono>
#include <cstring>
#include <vector>

#include "vk/context.h"
#include "vk/sync.h"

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

Result<BvhTraceResult> BvhTraceKernel::run(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                                           const GpuBvh& bvh, std::span<const gpu::BvhRayGpu> rays, bool anyHit) const {
    BvhTraceResult out;
    if (rays.empty()) return out;
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    auto rayBuffer = vk::Buffer::create(ctx.device(), alloc, rays.size_bytes(), storage, vk::MemoryUsage::Upload);
    PENUMBRA_TRY(rayBuffer);
    auto hits = vk::Buffer::create(ctx.device(), alloc, rays.size() * sizeof(gpu::BvhHitGpu), storage,
                                   vk::MemoryUsage::Readback);
    PENUMBRA_TRY(hits);
    auto counters =
        vk::Buffer::create(ctx.device(), alloc, sizeof(gpu::BvhTraceCounters), storage, vk::MemoryUsage::Readback);
    PENUMBRA_TRY(counters);
    rayBuffer->upload(rays.data(), rays.size_bytes());
    const gpu::BvhTraceCounters zero{0};
    counters->upload(&zero, sizeof(zero));
    auto cmd = submitter.begin();
    PENUMBRA_TRY(cmd);
    record(ctx, *cmd, bvh, *rayBuffer, *hits, *counters, uint32_t(rays.size()), anyHit);
    vk::memoryBarrier(*cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    const auto t0 = std::chrono::steady_clock::now();
    PENUMBRA_TRY(submitter.submitAndWait(*cmd));
    out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.hits.resize(rays.size());
    std::memcpy(out.hits.data(), hits->mapped(), rays.size() * sizeof(gpu::BvhHitGpu));
    std::memcpy(&out.stackOverflows, counters->mapped(), sizeof(uint32_t));
    return out;
}

} // namespace penumbra::render
