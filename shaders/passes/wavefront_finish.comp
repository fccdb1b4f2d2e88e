// Wavefront path tracer, finish kernel: one invocation per pixel of the stripe, which folds
// the launch's samples of that pixel in sample order: each path's radiance (dropped and
// counted when not finite; scaled down to params.radianceClamp when that is set, a bias)
// into the pixel's running mean and M2, and its cost into the pixel's counters: read once,
// folded in registers, written once.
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
    vec4 mean = vec4(0.0), m2 = vec4(0.0);
    if (params.sampleIndex != 0u) { // the first sample starts the sums
        sums = loadCounters(index);
        mean = loadMean(index);
        m2 = loadM2(index);
    }
    for (uint j = 0u; j < params.batch; ++j) {
        uint p = j * params.stripePixels + q;
        bool finite;
        vec3 x = sampleRadiance(wfRadiance(p), params.radianceClamp, finite);
        sums += uvec4(wfPathCounts(p).xyz, finite ? 0u : 1u);
        welfordUpdate(mean, m2, params.sampleIndex + j, vec4(x, 1.0));
    }
    means[index] = mean;
    m2s[index] = m2;
    storeCounters(index, sums);
}
