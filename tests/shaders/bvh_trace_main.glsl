// Body of the ray-buffer trace kernel (shared/bvh_trace.h), included by bvh_trace.comp and
// by its small-stack twin; each entry file sets #version first, as GLSL requires.
#include "shared/bvh_trace.h"
#define PENUMBRA_BVH_BINDING kBindBvhTraceBvh
#include "lib/bvh.glsl"

layout(local_size_x = kBvhTraceGroupSize) in;
layout(scalar, set = 0, binding = kBindBvhTraceRays) readonly buffer Rays { BvhRayGpu rays[]; };
layout(scalar, set = 0, binding = kBindBvhTraceHits) writeonly buffer Hits { BvhHitGpu hits[]; };
layout(scalar, set = 0, binding = kBindBvhTraceCounters) buffer Counters { BvhTraceCounters counters; };
layout(scalar, push_constant) uniform Push { BvhTraceParams params; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.rayCount) return;
    BvhHitGpu hit = params.anyHit != 0u ? bvhAnyHit(rays[i]) : bvhClosestHit(rays[i]);
    if ((hit.flags & kBvhFlagStackOverflow) != 0u) atomicAdd(counters.stackOverflows, 1u);
    hits[i] = hit;
}
