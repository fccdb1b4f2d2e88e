// Samples shared/brdf_sampling.h's sampleMaterial on the device for each case in the buffer,
// so the BRDF GPU test can compare the GLSL compilation with the C++ one.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "brdf_sampling_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { BrdfSamplingCase cases[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    BrdfSamplingCase c = cases[i];
    float pdf;
    vec3 l = sampleMaterial(c.surface, c.n, c.v, c.u, pdf);
    cases[i].l = l;
    cases[i].pdf = pdf;
}
