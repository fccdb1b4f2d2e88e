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

layout(scalar, set = 0, binding = kBindWfPathA) writeonly buffer PathA { uvec4 pathA[]; };
layout(scalar, set = 0, binding = kBindWfPathB) writeonly buffer PathB { uvec4 pathB[]; };
layout(scalar, set = 0, binding = kBindWfShadow) writeonly buffer Shadow { uvec4 shadowState[]; };
layout(scalar, set = 0, binding = kBindWfHeadsA) buffer HeadsA { QueueHeadGpu headsA[]; };
layout(scalar, set = 0, binding = kBindWfHeadsB) buffer HeadsB { QueueHeadGpu headsB[]; };
layout(scalar, set = 0, binding = kBindWfQueues) writeonly buffer Queues { uint queues[]; };
layout(scalar, set = 0, binding = kBindWfStats) buffer Stats { KernelStatsGpu stats[]; };
layout(set = 0, binding = kBindWfPathATexels) uniform usamplerBuffer pathATexels;
layout(set = 0, binding = kBindWfPathBTexels) uniform usamplerBuffer pathBTexels;
layout(set = 0, binding = kBindWfShadowTexels) uniform usamplerBuffer shadowTexels;
layout(set = 0, binding = kBindWfQueueTexels) uniform usamplerBuffer queueTexels;

// Path p's state as the dispatches before this one left it, and its new values (written
// whole: the w components nothing reads are 0).
int wfWord(uint k, uint p) {
    return int(k * params.capacity + p);
}
vec3 wfRayOrigin(uint p) {
    return uintBitsToFloat(texelFetch(pathATexels, wfWord(kWfRayOrigin, p)).xyz);
}
vec3 wfRayDir(uint p) {
    return uintBitsToFloat(texelFetch(pathATexels, wfWord(kWfRayDir, p)).xyz);
}
uvec4 wfHit(uint p) {
    return texelFetch(pathATexels, wfWord(kWfHit, p));
}
vec4 wfThroughput(uint p) {
    return uintBitsToFloat(texelFetch(pathBTexels, wfWord(kWfThroughput, p)));
}
vec3 wfRadiance(uint p) {
    return uintBitsToFloat(texelFetch(pathBTexels, wfWord(kWfRadiance, p)).xyz);
}
uvec4 wfPathCounts(uint p) {
    return texelFetch(pathBTexels, wfWord(kWfPathCounts, p));
}
void wfSetRayOrigin(uint p, vec3 origin) {
    pathA[wfWord(kWfRayOrigin, p)] = uvec4(floatBitsToUint(origin), 0u);
}
void wfSetRayDir(uint p, vec3 dir) {
    pathA[wfWord(kWfRayDir, p)] = uvec4(floatBitsToUint(dir), 0u);
}
void wfSetHit(uint p, uvec4 hit) {
    pathA[wfWord(kWfHit, p)] = hit;
}
void wfSetThroughput(uint p, vec4 throughputPdf) {
    pathB[wfWord(kWfThroughput, p)] = floatBitsToUint(throughputPdf);
}
void wfSetRadiance(uint p, vec3 radiance) {
    pathB[wfWord(kWfRadiance, p)] = uvec4(floatBitsToUint(radiance), 0u);
}
void wfSetPathCounts(uint p, uvec4 counts) {
    pathB[wfWord(kWfPathCounts, p)] = counts;
}
// Shadow slot s of path p: the ray (xyz direction, w distance) and what it brings.
vec4 wfShadowRay(uint s, uint p) {
    return uintBitsToFloat(texelFetch(shadowTexels, wfWord(kWfShadowWords * s + kWfShadowRay, p)));
}
vec3 wfShadowLight(uint s, uint p) {
    return uintBitsToFloat(texelFetch(shadowTexels, wfWord(kWfShadowWords * s + kWfShadowLight, p)).xyz);
}
void wfSetShadow(uint s, uint p, vec4 ray, vec3 arriving) {
    shadowState[wfWord(kWfShadowWords * s + kWfShadowRay, p)] = floatBitsToUint(ray);
    shadowState[wfWord(kWfShadowWords * s + kWfShadowLight, p)] = uvec4(floatBitsToUint(arriving), 0u);
}
// Entry i of queue `entry` (kWfEntry*).
uint wfQueued(uint entry, uint i) {
    return texelFetch(queueTexels, wfWord(entry, i)).x;
}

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
    if (want) queues[wfWord(kWfEntryExtend, slot)] = p;
}

void pushShadow(bool want, uint p) {
    uint slot;
    PENUMBRA_WF_PUSH(headsA[kWfQueueShadow], want, slot);
    if (want) queues[wfWord(kWfEntryShadow, slot)] = p;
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
    if (escaped) queues[wfWord(kWfEntryEscape, slot)] = p;
    bool shade = !escaped && depth < params.maxDepth;
    uint key = shade ? shadeKeyOf(triangle) : 0u;
    for (uint k = 0u; k < kShadeKeys; ++k) {
        bool mine = shade && key == k;
        PENUMBRA_WF_PUSH(headsB[kWfQueueShade + k], mine, slot);
        if (mine) queues[wfWord(kWfEntryShade + k, slot)] = p;
    }
}

#endif
