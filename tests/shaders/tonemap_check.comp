// Maps each case's colour through shared/tonemap.h on the device, so its GPU test can compare
// the GLSL compilation with the C++ one.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "tonemap_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { TonemapCheckCase cases[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    cases[i].mapped = tonemap(cases[i].op, cases[i].color);
}
