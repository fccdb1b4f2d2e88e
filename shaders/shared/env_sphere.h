// The "tessellated sphere" environment light (the lecture's alternative to texel sampling;
// docs/techniques.md, section 3.4):
// a regular octahedron |x| + |y| + |z| = 1 whose 8 faces are cut into an N x N triangular
// grid (8 N^2 triangles), its vertices pushed onto the unit sphere; each triangle stays flat
// between its three unit vertices and carries the environment's luminance integrated over
// its solid angle (built on the CPU by engine/src/precompute/env_sphere.h).
//
// Geometry is never stored. Triangle index <-> (face, row, column, up/down) is closed form
// both ways, vertices are normalised integer lattice points, and the triangle a direction w
// falls in is found exactly by central projection onto the octahedron: the cone of rays
// through a flat triangle with vertices a, b, c is the cone through any positive rescaling of
// them, so the cone through the sphere-inscribed triangle is the cone through the octahedron
// triangle it came from, and p = w / (|wx| + |wy| + |wz|) lands in that triangle. No search.
//
// Sampling: an alias table (shared/alias_table.h, its pdf field = the triangle's probability
// P) picks a triangle, then a point x uniform in the flat triangle's area A (the sqrt
// barycentric map), direction w = x / |x|. The density is P / A per unit area; the area to
// solid angle Jacobian is |x|^2 / cos, with cos = |n . w| against the triangle's unit normal n,
// so pdf(w) = P |x|^2 / (A cos) exactly. With h = |n . a| the plane's distance from the centre,
// |x| = h / cos and pdf(w) = P h^2 / (A cos^3): for any direction, locate its triangle and
// evaluate that. It integrates to 1 whatever P is; P only steers the samples. The shading
// uses the original map's radiance in the sampled direction (not the triangle's average), so
// the estimator stays unbiased: the triangles are a proposal, never the light's value.
// Directions are in map space (the caller applies the environment's rotation).
#ifndef PENUMBRA_SHARED_ENV_SPHERE_H
#define PENUMBRA_SHARED_ENV_SPHERE_H
#include "shared/alias_table.h"
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

// Layout of the triangles, for N subdivisions. Face f (0..7) is the octant with x < 0 when
// bit 0 is set, y < 0 for bit 1, z < 0 for bit 2. On a face, lattice point (i, j) with
// i + j <= N is the octahedron point (i sx, j sy, (N - i - j) sz) / N. Row r (0..N-1, from the
// z corner) is the band r <= i + j <= r + 1: 2r + 1 triangles, alternately "up"
// {(i, j), (i, j+1), (i+1, j)} with i + j = r and "down" {(i+1, j), (i, j+1), (i+1, j+1)} with
// i + j = r - 1, column i. Index = f N^2 + r^2 + 2 i + down.
PENUMBRA_FN uint envSphereTriangleCount(uint n) {
    return 8u * n * n;
}

PENUMBRA_FN uint envSphereIndex(uint face, uint row, uint column, uint down, uint n) {
    return face * n * n + row * row + 2u * column + down;
}

// (face, row, column, down) of triangle `tri`: the inverse of envSphereIndex.
PENUMBRA_FN uvec4 envSphereCellOf(uint tri, uint n) {
    uint face = tri / (n * n);
    uint t = tri - face * n * n;
    uint row = uint(sqrt(float(t))); // exact for t < 2^24 up to sqrt's rounding, fixed below
    row = row * row > t ? row - 1u : row;
    row = (row + 1u) * (row + 1u) <= t ? row + 1u : row;
    uint k = t - row * row;
    return uvec4(face, row, k >> 1u, k & 1u);
}

// The unit vertex at lattice point (i, j) of face `face`.
PENUMBRA_FN vec3 envSphereVertex(uint face, uint i, uint j, uint n) {
    vec3 s = vec3((face & 1u) != 0u ? -1.0f : 1.0f, (face & 2u) != 0u ? -1.0f : 1.0f, (face & 4u) != 0u ? -1.0f : 1.0f);
    return normalize(s * vec3(float(i), float(j), float(n - i - j)));
}

// The three unit vertices of triangle `tri`.
PENUMBRA_FN void envSphereTriangle(uint tri, uint n, PENUMBRA_OUT(vec3) a, PENUMBRA_OUT(vec3) b, PENUMBRA_OUT(vec3) c) {
    uvec4 cell = envSphereCellOf(tri, n);
    uint i = cell.z, down = cell.w;
    uint j = cell.y - i - down;
    a = envSphereVertex(cell.x, i + down, j, n);
    b = envSphereVertex(cell.x, i, j + 1u, n);
    c = envSphereVertex(cell.x, i + 1u, j + down, n);
}

// The triangle non-zero direction d falls in: the octant by the signs, then central projection
// onto that face, whose barycentrics (|dx|, |dy|, |dz|) / (|dx| + |dy| + |dz|) scaled by N give
// the grid cell and, by the sum of their fractions, its up or down half. Directions on an edge
// or vertex get one of the triangles that share it (clamped onto the face when rounding
// pushes them past its border).
PENUMBRA_FN uint envSphereLocate(vec3 d, uint n) {
    uint face = (d.x < 0.0f ? 1u : 0u) | (d.y < 0.0f ? 2u : 0u) | (d.z < 0.0f ? 4u : 0u);
    vec3 m = abs(d);
    float scale = float(n) / (m.x + m.y + m.z);
    float u = m.x * scale, v = m.y * scale;
    uint i = min(uint(u), n - 1u);
    uint j = min(uint(v), n - 1u - i);
    uint down = (u - float(i)) + (v - float(j)) >= 1.0f && i + j + 1u < n ? 1u : 0u;
    return envSphereIndex(face, i + j + down, i, down, n);
}

// A point uniform in the area of the flat triangle (a, b, c), from u in [0, 1)^2.
PENUMBRA_FN vec3 envSpherePoint(vec3 a, vec3 b, vec3 c, vec2 u) {
    float su = sqrt(u.x);
    return (1.0f - su) * a + (su * (1.0f - u.y)) * b + (su * u.y) * c;
}

// The solid-angle pdf of direction d (unit) through the flat triangle (a, b, c) that the
// alias table chooses with probability triPdf: P h^2 / (A cos^3) (see the head comment).
// Inside the triangle's cone |x| <= 1, so cos >= h; clamping cos to h only moves rounding on
// the vertices, and keeps directions that rounding located in a neighbour finite.
PENUMBRA_FN float envSpherePdf(float triPdf, vec3 a, vec3 b, vec3 c, vec3 d) {
    vec3 m = cross(b - a, c - a);
    float twiceArea = length(m);
    vec3 normal = m / twiceArea;
    float h = abs(dot(normal, a));
    float cosine = max(abs(dot(normal, d)), h);
    return triPdf * 2.0f * h * h / (twiceArea * cosine * cosine * cosine);
}

PENUMBRA_GPU_END
#endif
