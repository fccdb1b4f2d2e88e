// Draws shared/brdf_sampling.h's sampleMaterialWeighted on the device for each case in the
// buffer: what the path tracer multiplies its throughput by, from the SPIR-V it runs.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "material_sample_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { MaterialSampleCase cases[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    MaterialSampleCase c = cases[i];
    MaterialSample m = sampleMaterialWeighted(c.surface, c.n, c.v, c.u);
    cases[i].l = m.l;
    cases[i].pdf = m.pdf;
    cases[i].weight = m.weight;
    cases[i].delta = m.delta ? 1u : 0u;
}
