// Generates shared/lens.h's primary ray on the device for each case in the buffer, so the
// lens GPU test can compare the GLSL compilation with the C++ one.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "lens_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { LensCheckCase cases[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    LensCheckCase c = cases[i];
    vec3 origin, direction;
    lensRay(c.camera, c.ndc, c.u, origin, direction);
    cases[i].origin = origin;
    cases[i].direction = direction;
}
