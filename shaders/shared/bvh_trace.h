// Interface of the ray-buffer trace kernel (tests/shaders/bvh_trace.comp): one thread per
// ray, closest or any hit, for the BVH tests and penumbra-bench. Not a render pass.
#ifndef PENUMBRA_SHARED_BVH_TRACE_H
#define PENUMBRA_SHARED_BVH_TRACE_H
#include "shared/bvh.h"

PENUMBRA_GPU_BEGIN

const uint kBindBvhTraceRays = 0;     // BvhRayGpu[], read
const uint kBindBvhTraceHits = 1;     // BvhHitGpu[], written
const uint kBindBvhTraceCounters = 2; // BvhTraceCounters, atomically incremented
const uint kBindBvhTraceBvh = 3;      // first of kBvhBindingCount BVH buffers
const uint kBvhTraceGroupSize = 64;   // threads per workgroup

// Push constants. 8 bytes.
struct BvhTraceParams {
    uint rayCount;
    uint anyHit; // 0: closest hit, 1: any hit
};
PENUMBRA_GPU_SIZE(BvhTraceParams, 8);

// 4 bytes.
struct BvhTraceCounters {
    uint stackOverflows; // rays whose trace reported kBvhFlagStackOverflow
};
PENUMBRA_GPU_SIZE(BvhTraceCounters, 4);

PENUMBRA_GPU_END
#endif
