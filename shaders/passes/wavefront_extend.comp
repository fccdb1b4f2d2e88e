// Wavefront path tracer, extend kernel: the closest hit of each queued path's ray through the
// BVH (lib/bvh.glsl), then its classification (lib/wavefront.glsl): the escape queue, its
// material's shade queue, or the end of the path past the interaction limit. The ray leaving
// the last interaction is traced too, for the environment it may escape to.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/wavefront.h"
#define PENUMBRA_PATH_PARAMS WavefrontParams
#define PENUMBRA_PATH_NO_LIGHT_SAMPLES
#include "lib/path.glsl"
#include "lib/wavefront.glsl"

void main() {
    loadPathUniforms();
    uint count = headsA[kWfQueueExtend].count;
    wfCount(kWfKernelExtend, count, 1u);
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    uint p = wfQueued(kWfEntryExtend, i);
    BvhHitGpu hit = bvhClosestHit(BvhRayGpu(wfRayOrigin(p), 0.0, wfRayDir(p), kBvhInfinity));
    wfSetHit(p, uvec4(hit.triangle, floatBitsToUint(hit.t), floatBitsToUint(hit.barycentrics)));
    wfSetPathCounts(p, wfPathCounts(p) + uvec4(1u, bvhNodeVisits, 0u, 0u));
    classify(p, hit.triangle, params.depth);
}
