// Where a ray leaving a surface starts, so that it cannot hit that surface again (issue 6's
// robust offsets; pbrt-v4's error-bounded spawn, Pharr, Jakob, Humphreys 2023, section 6.8).
// A point interpolated from its triangle's corners in float, p = b0 p0 + b1 p1 + b2 p2, is
// within gamma(7) (|b0 p0| + |b1 p1| + |b2 p2|) of the exact point in each component
// (gamma(n) = n u / (1 - n u), u = 2^-24): the bound scales with the corners' magnitude, not
// p's, which matters for a big triangle near the origin. The origin moves along the geometric
// normal by that box's extent along it, to the side the ray leaves on, and each moved
// component is then pushed one float further away, so the rounding of the addition cannot
// bring it back. This is the smallest offset that is still safe: a fixed epsilon, or a fixed
// count of p's own ulps (Waechter and Binder 2019), either leaks at some scale or is larger.
// The shared triangle test (shared/ray_triangle.h) is exact in its decisions, so a ray from
// such an origin that leaves the surface never meets its own triangle (tests/unit/ray_offset_test.cpp).
#ifndef PENUMBRA_SHARED_RAY_OFFSET_H
#define PENUMBRA_SHARED_RAY_OFFSET_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

// gamma(7) = 7 u / (1 - 7 u) with u = 2^-24, rounded up.
const float kRayOffsetGamma7 = 4.1723266e-7f;

// The per-component error bound of b.x p0 + b.y p1 + b.z p2 evaluated in float.
PENUMBRA_FN vec3 barycentricPointError(vec3 b, vec3 p0, vec3 p1, vec3 p2) {
    return kRayOffsetGamma7 * (abs(b.x * p0) + abs(b.y * p1) + abs(b.z * p2));
}

// The next float above v (toward +infinity) and below it; infinities stay.
PENUMBRA_FN float rayOffsetNextUp(float v) {
    if (v >= 3.4028235e38f) return v;
    if (v == 0.0f) return 1.17549435e-38f; // the smallest normal float: denormals may be flushed
    uint bits = floatBitsToUint(v);
    return uintBitsToFloat(v > 0.0f ? bits + 1u : bits - 1u);
}
PENUMBRA_FN float rayOffsetNextDown(float v) {
    return -rayOffsetNextUp(-v);
}

// The origin for a ray leaving surface point p (error bound err, from barycentricPointError)
// toward the side of unit geometric normal ng that `side` points to (ng or -ng).
PENUMBRA_FN vec3 offsetRayOrigin(vec3 p, vec3 err, vec3 ng, vec3 side) {
    float d = max(dot(abs(ng), err), 1e-30f); // never 0: a point at the exact origin moves too
    vec3 offset = d * ng;
    if (dot(side, ng) < 0.0f) offset = -offset;
    vec3 o = p + offset;
    o.x = offset.x > 0.0f ? rayOffsetNextUp(o.x) : (offset.x < 0.0f ? rayOffsetNextDown(o.x) : o.x);
    o.y = offset.y > 0.0f ? rayOffsetNextUp(o.y) : (offset.y < 0.0f ? rayOffsetNextDown(o.y) : o.y);
    o.z = offset.z > 0.0f ? rayOffsetNextUp(o.z) : (offset.z < 0.0f ? rayOffsetNextDown(o.z) : o.z);
    return o;
}

PENUMBRA_GPU_END
#endif
