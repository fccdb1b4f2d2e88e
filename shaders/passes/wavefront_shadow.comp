// Wavefront path tracer, shadow kernel: every light sample a queued path took at this bounce
// (punctual lights in order, then the environment, then an emitter), one any-hit ray each
// (lib/bvh.glsl); what arrives from those that nothing blocks is added to the path's
// radiance in that order, so the sum is the same whatever order the queue holds the paths in.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/wavefront.h"
#define PENUMBRA_PATH_PARAMS WavefrontParams
#define PENUMBRA_PATH_NO_LIGHT_SAMPLES
#include "lib/path.glsl"
#include "lib/wavefront.glsl"

void main() {
    loadPathUniforms();
    uint count = headsA[kWfQueueShadow].count;
    wfCount(kWfKernelShadow, count, 1u);
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    uint p = wfQueued(kWfEntryShadow, i);
    uvec4 counts = wfPathCounts(p);
    uint rays = counts.w >> kWfShadowShift;
    vec3 from = wfRayOrigin(p);
    vec3 radiance = wfRadiance(p);
    for (uint s = 0u; s < rays; ++s) {
        vec4 ray = wfShadowRay(s, p);
        if (visible(from, ray.xyz, ray.w)) radiance += wfShadowLight(s, p);
    }
    wfSetRadiance(p, radiance);
    wfSetPathCounts(p, uvec4(counts.x + raysTraced, counts.y + bvhNodeVisits, counts.z, counts.w & kWfFlagDelta));
}
