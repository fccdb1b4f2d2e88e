// Watertight ray/triangle intersection (Woop, Benthin, Wald 2013, "Watertight Ray/Triangle
// Intersection", JCGT 2(1)), shared by the GPU traversal and the CPU reference that tests
// it: the same source makes the same hit/miss decision on both sides, bit for bit, because
// every step is PENUMBRA_PRECISE (no fused multiply-add) and IEEE-rounded.
// A ray through an edge or vertex shared by two triangles hits at least one of them: the
// shared edge's 2D edge function is the same product difference with its sign flipped.
// Left out from the paper: the double-precision recomputation when an edge function is
// exactly 0; such a ray hits both triangles (at the same point), not neither.
#ifndef PENUMBRA_SHARED_RAY_TRIANGLE_H
#define PENUMBRA_SHARED_RAY_TRIANGLE_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

// Per ray: the axis the direction is longest on (kz), the two others (kx, ky, swapped for
// a negative kz so the winding stays), and the shear that maps the direction onto +kz.
// A value type, never stored in a buffer. 24 bytes.
struct RayShear {
    ivec3 k;    // kx, ky, kz
    vec3 shear; // Sx = d[kx] / d[kz], Sy = d[ky] / d[kz], Sz = 1 / d[kz]
};
PENUMBRA_GPU_SIZE(RayShear, 24);

// A candidate hit: t along the ray and the barycentric weights of the second and third
// vertex. hit is 0 for a miss (the other members are then 0). 16 bytes.
struct TriangleHit {
    float t;
    vec2 barycentrics;
    uint hit;
};
PENUMBRA_GPU_SIZE(TriangleHit, 16);

PENUMBRA_FN RayShear rayShear(vec3 d) {
    vec3 a = abs(d);
    int kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (d[kz] < 0.0f) {
        int swap = kx;
        kx = ky;
        ky = swap;
    }
    return RayShear(ivec3(kx, ky, kz), vec3(d[kx] / d[kz], d[ky] / d[kz], 1.0f / d[kz]));
}

// Hit when tMin < t < tMax; both sides of the triangle count.
PENUMBRA_FN TriangleHit intersectTriangle(vec3 origin, RayShear r, vec3 p0, vec3 p1, vec3 p2, float tMin, float tMax) {
    PENUMBRA_NO_CONTRACT
    TriangleHit miss = TriangleHit(0.0f, vec2(0.0f), 0u);
    // Vertices relative to the origin, sheared so the ray runs along +z through (0, 0).
    PENUMBRA_PRECISE vec3 a = p0 - origin;
    PENUMBRA_PRECISE vec3 b = p1 - origin;
    PENUMBRA_PRECISE vec3 c = p2 - origin;
    PENUMBRA_PRECISE float ax = a[r.k.x] - r.shear.x * a[r.k.z];
    PENUMBRA_PRECISE float ay = a[r.k.y] - r.shear.y * a[r.k.z];
    PENUMBRA_PRECISE float bx = b[r.k.x] - r.shear.x * b[r.k.z];
    PENUMBRA_PRECISE float by = b[r.k.y] - r.shear.y * b[r.k.z];
    PENUMBRA_PRECISE float cx = c[r.k.x] - r.shear.x * c[r.k.z];
    PENUMBRA_PRECISE float cy = c[r.k.y] - r.shear.y * c[r.k.z];
    // Scaled barycentrics: 2D edge functions of the origin against each edge (paper eq. 3).
    PENUMBRA_PRECISE float u = cx * by - cy * bx;
    PENUMBRA_PRECISE float v = ax * cy - ay * cx;
    PENUMBRA_PRECISE float w = bx * ay - by * ax;
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return miss;
    PENUMBRA_PRECISE float det = u + v + w;
    if (det == 0.0f) return miss; // edge-on, or a zero-area triangle
    // Scaled hit distance: the z of the hit point, interpolated from the sheared vertices.
    PENUMBRA_PRECISE float t =
        (u * (r.shear.z * a[r.k.z]) + v * (r.shear.z * b[r.k.z]) + w * (r.shear.z * c[r.k.z])) / det;
    if (!(t > tMin && t < tMax)) return miss;
    // A hit nearer than t's rounding bound may be the surface the ray starts on: it counts
    // only beyond the bound (Pharr, Jakob, Humphreys, pbrt-v4 section 6.8.7; gamma(n) =
    // n u / (1 - n u), u = 2^-24). With shared/ray_offset.h's origins, no ray leaving a
    // surface meets it again, however thin the triangle.
    float az = abs(r.shear.z * a[r.k.z]), bz = abs(r.shear.z * b[r.k.z]), cz = abs(r.shear.z * c[r.k.z]);
    float maxZ = max(az, max(bz, cz));
    float maxX = max(abs(ax), max(abs(bx), abs(cx)));
    float maxY = max(abs(ay), max(abs(by), abs(cy)));
    float maxE = max(abs(u), max(abs(v), abs(w)));
    float deltaZ = 1.7881396e-7f * maxZ;           // gamma(3)
    float deltaX = 2.9802326e-7f * (maxX + maxZ); // gamma(5)
    float deltaY = 2.9802326e-7f * (maxY + maxZ);
    float deltaE = 2.0f * (1.1920930e-7f * maxX * maxY + deltaY * maxX + deltaX * maxY); // gamma(2)
    float deltaT = 3.0f * (1.7881396e-7f * maxE * maxZ + deltaE * maxZ + deltaZ * maxE) / abs(det);
    if (!(t > deltaT)) return miss;
    return TriangleHit(t, vec2(v / det, w / det), 1u);
}

PENUMBRA_GPU_END
#endif
