// Wavefront path tracer, finish kernel: one invocation per pixel of the stripe, which folds
// the launch's samples of that pixel in sample order: each path's radiance (dropped and
// counted when not finite; scaled down to params.radianceClamp when that is set, a bias)
// into the pixel's running mean and M2, and its cost into the pixel's counters.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/wavefront.h"
#define PENUMBRA_PATH_PARAMS WavefrontParams
#define PENUMBRA_PATH_NO_LIGHT_SAMPLES
#include "lib/path.glsl"
#include "lib/wavefront.glsl"

void main() {
    loadPathUniforms();
    uint q = gl_GlobalInvocationID.x;
    wfCount(kWfKernelFinish, params.pathCount, params.batch);
    if (q >= params.stripePixels) return;
    uint index = params.pathBase + q;
    uvec4 sums = uvec4(0u);
    if (params.sampleIndex != 0u) // the first sample starts the sums
        sums = uvec4(counters[index].rays, counters[index].nodeVisits, counters[index].interactions,
                     counters[index].rejected);
    for (uint j = 0u; j < params.batch; ++j) {
        uint p = j * params.stripePixels + q;
        vec3 radiance = radiances[p].xyz;
        // A non-finite sample would poison the pixel's mean for good: it is dropped, and counted.
        bool finite = !any(isnan(radiance)) && !any(isinf(radiance));
        float largest = max(radiance.r, max(radiance.g, radiance.b));
        if (finite && params.radianceClamp > 0.0 && largest > params.radianceClamp)
            radiance *= params.radianceClamp / largest;
        sums += uvec4(pathCounts[p].xyz, finite ? 0u : 1u);
        accumulateSample(index, params.sampleIndex + j, vec4(finite ? radiance : vec3(0.0), 1.0));
    }
    counters[index].rays = sums.x;
    counters[index].nodeVisits = sums.y;
    counters[index].interactions = sums.z;
    counters[index].rejected = sums.w;
}
