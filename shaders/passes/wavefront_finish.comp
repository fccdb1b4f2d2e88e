// Wavefront path tracer, finish kernel: one invocation per path of the stripe. Its radiance
// (dropped and counted when not finite; scaled down to params.radianceClamp when that is set,
// a bias) folds into the pixel's running mean and M2, and its cost into the pixel's counters.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/wavefront.h"
#define PENUMBRA_PATH_PARAMS WavefrontParams
#define PENUMBRA_PATH_NO_LIGHT_SAMPLES
#include "lib/path.glsl"
#include "lib/wavefront.glsl"

void main() {
    uint p = gl_GlobalInvocationID.x;
    wfCount(kWfKernelFinish, params.pathCount);
    if (p >= params.pathCount) return;
    uint index = params.pathBase + p;
    vec3 radiance = radiances[p].xyz;
    // A non-finite sample would poison the pixel's mean for good: it is dropped, and counted.
    bool finite = !any(isnan(radiance)) && !any(isinf(radiance));
    float largest = max(radiance.r, max(radiance.g, radiance.b));
    if (finite && params.radianceClamp > 0.0 && largest > params.radianceClamp)
        radiance *= params.radianceClamp / largest;
    uvec4 sums = uvec4(pathCounts[p].xyz, finite ? 0u : 1u);
    if (params.sampleIndex != 0u) // the first sample starts the sums
        sums += uvec4(counters[index].rays, counters[index].nodeVisits, counters[index].interactions,
                      counters[index].rejected);
    counters[index].rays = sums.x;
    counters[index].nodeVisits = sums.y;
    counters[index].interactions = sums.z;
    counters[index].rejected = sums.w;
    accumulateSample(index, params.sampleIndex, vec4(finite ? radiance : vec3(0.0), 1.0));
}
