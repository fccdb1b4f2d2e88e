// The shared watertight ray/triangle test (shaders/shared/ray_triangle.h) on the CPU:
// agreement with an independent double-precision Moller-Trumbore away from edges, no ray
// slipping through a closed mesh (aimed at its vertices and edges too), and the corner cases.
#include <cmath>

#include <gtest/gtest.h>

#include "core/random.h"
#include "scene/procedural_meshes.h"
#include "shared/ray_triangle.h"
#include "test_util.h"

using namespace penumbra;
using glm::dvec3;
using glm::vec3;

namespace {

using Rng = test::TestRng;

gpu::TriangleHit intersect(vec3 o, vec3 d, vec3 a, vec3 b, vec3 c, float tMin = 0.0f, float tMax = 1e30f) {
    return gpu::intersectTriangle(o, gpu::rayShear(d), a, b, c, tMin, tMax);
}

// Moller-Trumbore in double: t and the weights of b and c, or nothing.
struct DoubleHit {
    bool hit = false;
    double t = 0, u = 0, v = 0;
};
DoubleHit referenceHit(dvec3 o, dvec3 d, dvec3 a, dvec3 b, dvec3 c) {
    const dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (det == 0.0) return {};
    const dvec3 s = o - a, q = glm::cross(s, e1);
    const double u = glm::dot(s, p) / det, v = glm::dot(d, q) / det, t = glm::dot(e2, q) / det;
    return {u >= 0 && v >= 0 && u + v <= 1 && t > 0, t, u, v};
}

} // namespace

TEST(RayTriangle, AgreesWithDoublePrecisionAwayFromEdges) {
    Rng rng{42};
    int compared = 0, hits = 0, skipped = 0;
    double maxRelT = 0.0;
    for (int i = 0; i < 200000; ++i) {
        const vec3 a = rng.inCube(), b = rng.inCube(), c = rng.inCube();
        // Aimed at the triangle's plane around it (weights in -0.25..1.25): about half hit.
        const float u = rng.uniform() * 1.5f - 0.25f, v = rng.uniform() * 1.5f - 0.25f;
        const vec3 o = rng.inCube() * 3.0f, target = a + u * (b - a) + v * (c - a);
        const vec3 d = (target - o) * (0.5f + rng.uniform()); // not unit: t is in direction lengths
        const DoubleHit ref = referenceHit(o, d, a, b, c);
        // Skipped, as ill-conditioned: within 1e-4 of an edge (in barycentrics) rounding may
        // decide either way; a grazing ray's t and weights have condition ~1 / cos(angle to the
        // plane); a sliver's weights ~longest edge^2 / area. The GPU test compares the same
        // float algorithm on both sides, and skips nothing.
        const double w = 1.0 - ref.u - ref.v;
        const double margin = std::min({std::abs(ref.u), std::abs(ref.v), std::abs(w)});
        const dvec3 n = glm::cross(dvec3(b - a), dvec3(c - a));
        const double cosine = std::abs(glm::dot(glm::normalize(n), glm::normalize(dvec3(d))));
        const double longest = std::max({glm::length(b - a), glm::length(c - a), glm::length(c - b)});
        const double thinness = glm::length(n) / (longest * longest); // 0.43 for equilateral
        if (margin < 1e-4 || std::abs(ref.t) < 1e-4 || cosine < 0.05 || thinness < 0.05) {
            ++skipped;
            continue;
        }
        const gpu::TriangleHit h = intersect(o, d, a, b, c);
        ++compared;
        ASSERT_EQ(h.hit != 0u, ref.hit) << "ray " << i;
        if (!ref.hit) continue;
        ++hits;
        maxRelT = std::max(maxRelT, std::abs(h.t - ref.t) / ref.t);
        EXPECT_NEAR(h.t, ref.t, 1e-5 * ref.t) << "ray " << i;
        EXPECT_NEAR(h.barycentrics.x, ref.u, 1e-4) << "ray " << i;
        EXPECT_NEAR(h.barycentrics.y, ref.v, 1e-4) << "ray " << i;
    }
    std::printf("compared %d rays (%d hits, %d ill-conditioned skipped); max relative t error %.2e\n", compared, hits,
                skipped, maxRelT);
    EXPECT_GT(hits, 10000);
}

TEST(RayTriangle, NoRaySlipsThroughAClosedMesh) {
    const scene::TriangleMesh m = scene::makeUvSphere({0.3f, -0.2f, 0.1f}, 1.0f, 12, 24);
    const vec3 center(0.3f, -0.2f, 0.1f);
    Rng rng{7};
    int leaks = 0, rays = 0;
    auto hitsAnything = [&](vec3 o, vec3 d) {
        for (size_t t = 0; t < m.indices.size(); t += 3)
            if (intersect(o, d, m.positions[m.indices[t]], m.positions[m.indices[t + 1]], m.positions[m.indices[t + 2]])
                    .hit)
                return true;
        return false;
    };
    for (int i = 0; i < 30000; ++i) {
        const vec3 o = center + rng.inCube() * 0.4f;
        // A third each: random directions, straight at a vertex, straight at a point on an edge.
        const size_t t = 3 * (size_t(rng.uniform() * float(m.triangleCount())) % m.triangleCount());
        const vec3 p0 = m.positions[m.indices[t]], p1 = m.positions[m.indices[t + 1]];
        const vec3 target = i % 3 == 0 ? o + rng.direction() : i % 3 == 1 ? p0 : p0 + rng.uniform() * (p1 - p0);
        ++rays;
        leaks += !hitsAnything(o, target - o);
    }
    // Axis-aligned directions: zero components exercise the shear's axis choice.
    for (const vec3 d : {vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0), vec3(0, 0, 1), vec3(0, 0, -1)}) {
        ++rays;
        leaks += !hitsAnything(center, d);
    }
    std::printf("%d rays from inside a closed sphere of %u triangles: %d leaked\n", rays, m.triangleCount(), leaks);
    EXPECT_EQ(leaks, 0);
}

TEST(RayTriangle, CornerCases) {
    const vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    const vec3 o(0.25f, 0.25f, -2.0f);
    auto front = intersect(o, {0, 0, 1}, a, b, c);
    ASSERT_TRUE(front.hit);
    EXPECT_FLOAT_EQ(front.t, 2.0f);
    EXPECT_FLOAT_EQ(front.barycentrics.x, 0.25f); // weight of b
    EXPECT_FLOAT_EQ(front.barycentrics.y, 0.25f); // weight of c
    EXPECT_TRUE(intersect({0.25f, 0.25f, 2.0f}, {0, 0, -1}, a, b, c).hit) << "both sides count";
    EXPECT_FALSE(intersect(o, {0, 0, 1}, a, b, c, 0.0f, 2.0f).hit) << "t == tMax is outside (tMin, tMax)";
    EXPECT_FALSE(intersect(o, {0, 0, 1}, a, b, c, 2.0f, 3.0f).hit) << "t == tMin is outside";
    EXPECT_FALSE(intersect(o, {0, 0, -1}, a, b, c).hit) << "behind the origin";
    EXPECT_FALSE(intersect({-1, 0.25f, 0}, {1, 0, 0}, a, b, c).hit) << "in the triangle's plane";
    EXPECT_FALSE(intersect(o, {0, 0, 1}, a, b, b).hit) << "zero area";
    EXPECT_FALSE(intersect(o, {0, 0, 1}, a, a, a).hit) << "a point";
    EXPECT_TRUE(intersect({0, 0, -1}, {0, 0, 1}, a, b, c).hit) << "through a vertex";
    EXPECT_TRUE(intersect({0.5f, 0, -1}, {0, 0, 1}, a, b, c).hit) << "along an edge's line";
    EXPECT_FALSE(intersect({1.01f, 0, -1}, {0, 0, 1}, a, b, c).hit) << "just past a vertex";
}
