// Draws the chi-square test's samples of shared/brdf_sampling.h's sampleMaterial on the device:
// one direction and its pdf per invocation, for the cases in binding 1 (see brdf_lobe_samples.h).
#version 460
#extension GL_GOOGLE_include_directive : require
#include "brdf_lobe_samples.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) writeonly buffer Samples { vec4 samples[]; };
layout(scalar, set = 0, binding = 1) readonly buffer Cases { BrdfLobeSamplesCase cases[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    uint k = i / kBrdfLobeSamplesPerCase;
    uint j = i - k * kBrdfLobeSamplesPerCase;
    BrdfLobeSamplesCase c = cases[k];
    vec3 u = random4(c.seed, uvec2(j, 0u), 0u, 0u).xyz;
    float pdf;
    vec3 l = sampleMaterial(c.surface, c.n, c.v, u, pdf);
    samples[i] = vec4(l, pdf);
}
