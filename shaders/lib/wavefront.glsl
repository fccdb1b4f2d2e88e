// What the wavefront kernels (passes/wavefront_*.comp) share: the path state and the queues
// (shared/wavefront.h), a queue push aggregated over the subgroup (one atomic per subgroup, not
// per lane), the classification of a ray's hit into the escape queue or its material's shade
// queue, and the kernels' statistics. Include after lib/path.glsl, with PENUMBRA_PATH_PARAMS
// a struct that has capacity and maxDepth.
#ifndef PENUMBRA_LIB_WAVEFRONT_GLSL
#define PENUMBRA_LIB_WAVEFRONT_GLSL
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/wavefront.h"

// How many shade keys the scene's materials have (MaterialGpu::shadeKey < this).
layout(constant_id = kSpecWfShadeKeys) const uint kShadeKeys = 1u;

layout(local_size_x = kWfGroup) in;

layout(scalar, set = 0, binding = kBindWfRayOrigin) buffer RayOrigins { vec4 rayOrigin[]; };
layout(scalar, set = 0, binding = kBindWfRayDir) buffer RayDirs { vec4 rayDir[]; };
layout(scalar, set = 0, binding = kBindWfHit) buffer Hits { uvec4 hits[]; };
layout(scalar, set = 0, binding = kBindWfThroughput) buffer Throughputs { vec4 throughputs[]; };
layout(scalar, set = 0, binding = kBindWfRadiance) buffer Radiances { vec4 radiances[]; };
layout(scalar, set = 0, binding = kBindWfPathCounters) buffer PathCounts { uvec4 pathCounts[]; };
layout(scalar, set = 0, binding = kBindWfShadowRays) buffer ShadowRays { vec4 shadowRays[]; };
layout(scalar, set = 0, binding = kBindWfShadowLight) buffer ShadowLights { vec4 shadowLight[]; };
layout(scalar, set = 0, binding = kBindWfHeadsA) buffer HeadsA { QueueHeadGpu headsA[]; };
layout(scalar, set = 0, binding = kBindWfHeadsB) buffer HeadsB { QueueHeadGpu headsB[]; };
layout(scalar, set = 0, binding = kBindWfQueues) buffer Queues { uint queues[]; };
layout(scalar, set = 0, binding = kBindWfStats) buffer Stats { KernelStatsGpu stats[]; };

// The pixel of path p, and its sample.
ivec2 wfPixel(uint p) {
    uint i = params.pathBase + p % params.stripePixels;
    return ivec2(i % params.size.x, i / params.size.x);
}
uint wfSample(uint p) {
    return params.sampleIndex + p / params.stripePixels;
}

// One dispatch of kernel `kernel` that worked on `items` paths, `perLane` paths to a lane
// launched, counted by its first invocation; items and lanes are 64-bit counts as two words
// (the carry by hand).
void wfCount(uint kernel, uint items, uint perLane) {
    if (gl_GlobalInvocationID.x != 0u) return;
    atomicAdd(stats[kernel].dispatches, 1u);
    uint before = atomicAdd(stats[kernel].itemsLow, items);
    if (before + items < before) atomicAdd(stats[kernel].itemsHigh, 1u);
    uint lanes = gl_NumWorkGroups.x * kWfGroup * perLane;
    before = atomicAdd(stats[kernel].lanesLow, lanes);
    if (before + lanes < before) atomicAdd(stats[kernel].lanesHigh, 1u);
}

// Where the lanes that `want` it get their places in a queue whose head is `count` (and the
// dispatch arguments beside it): one atomic for the subgroup, the places in lane order. Call
// it from every lane of the subgroup that is still running.
#define PENUMBRA_WF_PUSH(HEAD, want, slot)                                                                             \
    {                                                                                                                  \
        uvec4 ballot_ = subgroupBallot(want);                                                                          \
        uint n_ = subgroupBallotBitCount(ballot_);                                                                     \
        uint base_ = 0u;                                                                                               \
        if (subgroupElect() && n_ > 0u) {                                                                              \
            base_ = atomicAdd(HEAD.count, n_);                                                                         \
            atomicMax(HEAD.groupsX, (base_ + n_ + kWfGroup - 1u) / kWfGroup);                                          \
            if (base_ == 0u) { /* the queue's first: the dispatch gets its other two sizes */                          \
                HEAD.groupsY = 1u;                                                                                     \
                HEAD.groupsZ = 1u;                                                                                     \
            }                                                                                                          \
        }                                                                                                              \
        slot = subgroupBroadcastFirst(base_) + subgroupBallotExclusiveBitCount(ballot_);                               \
    }

void pushExtend(bool want, uint p) {
    uint slot;
    PENUMBRA_WF_PUSH(headsA[kWfQueueExtend], want, slot);
    if (want) queues[kWfEntryExtend * params.capacity + slot] = p;
}

void pushShadow(bool want, uint p) {
    uint slot;
    PENUMBRA_WF_PUSH(headsA[kWfQueueShadow], want, slot);
    if (want) queues[kWfEntryShadow * params.capacity + slot] = p;
}

// The shade key of world triangle `tri`'s material (MaterialGpu::shadeKey, texel 5's z).
uint shadeKeyOf(uint tri) {
    uint material = vertexMaterialAt(indexAt(3u * tri));
    return texelFetch(materialTexels, int(material * kMaterialTexels + 5u)).z;
}

// After a ray of path p found `triangle` (kBvhNoHit: it left the scene): the escape queue, or
// its material's shade queue while interactions are left; else the path ends here.
void classify(uint p, uint triangle, uint depth) {
    bool escaped = triangle == kBvhNoHit;
    uint slot;
    PENUMBRA_WF_PUSH(headsB[kWfQueueEscape], escaped, slot);
    if (escaped) queues[kWfEntryEscape * params.capacity + slot] = p;
    bool shade = !escaped && depth < params.maxDepth;
    uint key = shade ? shadeKeyOf(triangle) : 0u;
    for (uint k = 0u; k < kShadeKeys; ++k) {
        bool mine = shade && key == k;
        PENUMBRA_WF_PUSH(headsB[kWfQueueShade + k], mine, slot);
        if (mine) queues[(kWfEntryShade + k) * params.capacity + slot] = p;
    }
}

#endif
