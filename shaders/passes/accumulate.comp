// Accumulation pass: folds one sample into the running mean and M2 with Welford's update,
// which stays accurate for thousands of samples where sum / sum-of-squares would cancel.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/accumulate.h"

layout(local_size_x = kAccumulateTile, local_size_y = kAccumulateTile) in;
layout(set = 0, binding = kBindAccumulateSample, rgba32f) uniform readonly image2D sampleImage;
layout(set = 0, binding = kBindAccumulateMean, rgba32f) uniform image2D meanImage;
layout(set = 0, binding = kBindAccumulateM2, rgba32f) uniform image2D m2Image;
layout(scalar, push_constant) uniform Push { AccumulateParams params; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(p), params.size))) return;
    vec4 x = imageLoad(sampleImage, p);
    if (params.sampleIndex == 0) {
        imageStore(meanImage, p, x);
        imageStore(m2Image, p, vec4(0.0));
        return;
    }
    vec4 mean = imageLoad(meanImage, p);
    vec4 delta = x - mean;
    mean += delta / float(params.sampleIndex + 1);
    vec4 m2 = imageLoad(m2Image, p) + delta * (x - mean);
    imageStore(meanImage, p, mean);
    imageStore(m2Image, p, m2);
}
