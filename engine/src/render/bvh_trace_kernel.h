// Host side of the ray-buffer trace kernel (shared/bvh_trace.h): one thread per ray through
// a GpuBvh, closest or any hit. The caller passes the kernel's SPIR-V (the BVH tests and
// penumbra-bench compile tests/shaders/bvh_trace.comp), so the engine embeds no test code.
#pragma once

#include <span>

#include "render/gpu_bvh.h"
#include "shared/bvh_trace.h"

namespace penumbra::render {

struct BvhTraceResult {
    std::vector<gpu::BvhHitGpu> hits; // one per ray
    uint32_t stackOverflows = 0;      // rays that reported kBvhFlagStackOverflow
    double ms = 0.0;                  // wall clock from submit to completion
};

class BvhTraceKernel {
public:
    static Result<BvhTraceKernel> create(vk::Context& ctx, vk::SpirvCode code);

    // rays: gpu::BvhRayGpu[rayCount]; hits: gpu::BvhHitGpu[rayCount]; counters:
    // gpu::BvhTraceCounters, incremented (the caller clears it). One dispatch of rayCount / 64
    // groups, so rayCount <= 64 * maxComputeWorkGroupCount[0] (4M on lavapipe).
    void record(vk::Recorder& rec, const GpuBvh& bvh, const vk::Buffer& rays, const vk::Buffer& hits,
                const vk::Buffer& counters, uint32_t rayCount, bool anyHit) const;

    // Traces host rays and waits: rays in upload memory, hits read back from readback memory.
    Result<BvhTraceResult> run(vk::Context& ctx, vk::MemoryAllocator& alloc, vk::Submitter& submitter,
                               const GpuBvh& bvh, std::span<const gpu::BvhRayGpu> rays, bool anyHit) const;

private:
    vk::Pipeline m_pipeline;
};

} // namespace penumbra::render
