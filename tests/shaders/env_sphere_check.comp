// Samples the tessellated-sphere environment light on the device and evaluates its pdf at a
// probe direction, for each case in the buffer, so its GPU test can compare the GLSL
// compilation of shared/env_sphere.h with the C++ one.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "env_sphere_check.h"

layout(local_size_x = 64) in;
layout(scalar, set = 0, binding = 0) buffer Cases { EnvSphereCase cases[]; };
layout(scalar, set = 0, binding = 1) readonly buffer Table { AliasEntry table[]; };
layout(scalar, push_constant) uniform Push { uint count; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    EnvSphereCase c = cases[i];
    uint n = c.subdivisions;
    float fraction;
    uint slot = aliasSlot(c.u.x, envSphereTriangleCount(n), fraction);
    uint tri = aliasPick(slot, table[slot], fraction);
    vec3 a, b, v;
    envSphereTriangle(tri, n, a, b, v);
    vec3 d = normalize(envSpherePoint(a, b, v, c.u.yz));
    cases[i].direction = d;
    cases[i].pdf = envSpherePdf(table[tri].pdf, a, b, v, d);
    uint at = envSphereLocate(c.probe, n);
    envSphereTriangle(at, n, a, b, v);
    cases[i].probeTriangle = at;
    cases[i].probePdf = envSpherePdf(table[at].pdf, a, b, v, c.probe);
}
