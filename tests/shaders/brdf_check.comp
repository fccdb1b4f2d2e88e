// Evaluates shared/brdf.h's materialBrdf on the device for each case in the buffer, so the
// BRDF GPU test can compare the GLSL compilation of the formulas with their C++ one.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "brdf_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { BrdfCheckCase cases[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    BrdfCheckCase c = cases[i];
    cases[i].f = materialBrdf(c.surface, c.n, c.v, c.l);
}
