// Accumulation pass: folds one sample into the running mean and M2 with Welford's update,
// which stays accurate for thousands of samples where sum / sum-of-squares would cancel.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/accumulate.h"

layout(local_size_x = kAccumulateTile, local_size_y = kAccumulateTile) in;
layout(set = 0, binding = kBindAccumulateSample, rgba32f) uniform readonly image2D sampleImage;
layout(scalar, set = 0, binding = kBindAccumulateMean) buffer Mean { vec4 means[]; };
layout(scalar, set = 0, binding = kBindAccumulateM2) buffer M2 { vec4 m2s[]; };
layout(scalar, push_constant) uniform Push { AccumulateParams params; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(p), params.size))) return;
    uint i = uint(p.y) * params.size.x + uint(p.x);
    vec4 x = imageLoad(sampleImage, p);
    if (params.sampleIndex == 0) {
        means[i] = x;
        m2s[i] = vec4(0.0);
        return;
    }
    vec4 mean = means[i];
    vec4 delta = x - mean;
    mean += delta / float(params.sampleIndex + 1);
    m2s[i] += delta * (x - mean);
    means[i] = mean;
}
