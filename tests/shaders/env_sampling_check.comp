// Samples the environment distribution on the device, for each case in the buffer, so its
// GPU test can compare the GLSL compilation of shared/env_sampling.h with the C++ one.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "env_sampling_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { EnvSamplingCase cases[]; };
layout(scalar, set = 0, binding = 1) readonly buffer Table { AliasEntry table[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    EnvSamplingCase c = cases[i];
    float fraction;
    uint slot = aliasSlot(c.u.x, c.width * c.height, fraction);
    uint texel = aliasPick(slot, table[slot], fraction);
    vec3 d = envTexelDirection(texel, c.width, c.height, c.u.yz);
    float sinTheta;
    uint at = envTexelOf(d, c.width, c.height, sinTheta);
    cases[i].direction = d;
    cases[i].pdf = envSolidAnglePdf(table[at].pdf, c.width, c.height, sinTheta);
}
