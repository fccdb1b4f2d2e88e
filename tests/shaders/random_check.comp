// Draws shared/random.h's numbers and shared/mis.h's weights on the device, for each case in
// the buffer, so their GPU test can compare them with the C++ compilation to the bit.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "random_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { RandomCheckCase cases[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    RandomCheckCase c = cases[i];
    vec4 r = random4(c.seed, c.pixel, c.sampleIndex, c.group);
    cases[i].r = r;
    cases[i].weight = powerHeuristic(r.x, r.y);
    cases[i].sobol = sobol4Owen(c.seed, c.pixel, c.sampleIndex, c.group);
}
