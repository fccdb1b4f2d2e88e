// Pipeline and dispatch of the ray-buffer trace kernel (see bvh_trace_kernel.h).
#include "render/bvh_trace_kernel.h"

#include <chrono>
#include <cstring>
#include <vector>

#include "vk/context.h"
#include "vk/recorder.h"

namespace penumbra::render {

Result<BvhTraceKernel> BvhTraceKernel::create(vk::Context& ctx, vk::SpirvCode code) {
    constexpr VkShaderStageFlags kStage = VK_SHADER_STAGE_COMPUTE_BIT;
    std::vector<vk::BindingDesc> bindings = {{gpu::kBindBvhTraceRays, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                             {gpu::kBindBvhTraceHits, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage},
                                             {gpu::kBindBvhTraceCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStage}};
    GpuBvh::addBindings(bindings, gpu::kBindBvhTraceBvh, kStage);
    BvhTraceKernel k;
    PENUMBRA_ASSIGN(k.m_pipeline, vk::Pipeline::compute(ctx, code, bindings, sizeof(gpu::BvhTraceParams)));
    return k;
}

void BvhTraceKernel::record(vk::Recorder& rec, const GpuBvh& bvh, const vk::Buffer& rays, const vk::Buffer& hits,
                            const vk::Buffer& counters, uint32_t rayCount, bool anyHit) const {
    using namespace vk::use;
    vk::Bindings b;
    b.storageBuffer(gpu::kBindBvhTraceRays, rays, kComputeRead)
        .storageBuffer(gpu::kBindBvhTraceHits, hits, kComputeWrite)
        .storageBuffer(gpu::kBindBvhTraceCounters, counters, kComputeReadWrite);
    bvh.bind(b, gpu::kBindBvhTraceBvh, kComputeTexels);
    rec.dispatch(m_pipeline, gpu::BvhTraceParams{rayCount, anyHit ? 1u : 0u}, b,
                 {(rayCount + gpu::kBvhTraceGroupSize - 1) / gpu::kBvhTraceGroupSize, 1, 1});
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
    {
        vk::Recorder rec(ctx, *cmd);
        record(rec, bvh, *rayBuffer, *hits, *counters, uint32_t(rays.size()), anyHit);
        const vk::Use read[] = {vk::Use::of(*hits, vk::use::kHostRead), vk::Use::of(*counters, vk::use::kHostRead)};
        rec.require(read);
    }
    const auto t0 = std::chrono::steady_clock::now();
    PENUMBRA_TRY(submitter.submitAndWait(*cmd));
    out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.hits.resize(rays.size());
    std::memcpy(out.hits.data(), hits->mapped(), rays.size() * sizeof(gpu::BvhHitGpu));
    std::memcpy(&out.stackOverflows, counters->mapped(), sizeof(uint32_t));
    return out;
}

} // namespace penumbra::render
