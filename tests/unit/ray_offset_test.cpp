// Robust ray origins (shaders/shared/ray_offset.h) with the shared watertight triangle test:
// rays leaving a surface never meet their own triangle, at every offset and scale the issue
// names (the triangle test's own t bound, shared/ray_triangle.h, does its part), and shadow
// rays between two surfaces that see each other are never blocked by either. The same
// checks show that without an offset, or with a fixed epsilon, they fail.
#include <cmath>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "shared/ray_offset.h"
#include "shared/ray_triangle.h"
#include "test_util.h"

using namespace penumbra;
using glm::vec3;

namespace {

bool hits(vec3 o, vec3 d, vec3 a, vec3 b, vec3 c, float tMax = 3.4e38f) {
    return gpu::intersectTriangle(o, gpu::rayShear(d), a, b, c, 0.0f, tMax).hit != 0u;
}

struct Surface {
    vec3 a, b, c, ng;
};

// A triangle with corners offset + scale x (a point in the unit cube), not too thin.
Surface randomTriangle(test::TestRng& rng, float offset, float scale) {
    for (;;) {
        Surface s{vec3(offset) + scale * rng.inCube(), vec3(offset) + scale * rng.inCube(),
                  vec3(offset) + scale * rng.inCube(), vec3(0.0f)};
        const glm::dvec3 n = glm::cross(glm::dvec3(s.b - s.a), glm::dvec3(s.c - s.a));
        if (glm::length(n) > 1e-3 * double(scale) * double(scale)) {
            s.ng = vec3(glm::normalize(n));
            return s;
        }
    }
}

// A point on the surface as the path tracer computes it (weights 1 - b1 - b2, b1, b2 in
// float), and its error bound.
vec3 pointOn(const Surface& s, test::TestRng& rng, vec3& err) {
    float b1 = rng.uniform(), b2 = rng.uniform();
    if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
    const vec3 w(1.0f - b1 - b2, b1, b2);
    err = gpu::barycentricPointError(w, s.a, s.b, s.c);
    return w.x * s.a + w.y * s.b + w.z * s.c;
}

// A direction on ng's side, often grazing.
vec3 leaving(test::TestRng& rng, vec3 ng) {
    for (;;) {
        vec3 d = rng.direction();
        if (dot(d, ng) < 0.0f) d = -d;
        if (rng.uniform() < 0.3f) d = glm::normalize(d - 0.999f * dot(d, ng) * ng); // grazing
        if (dot(d, ng) > 0.0f) return d;
    }
}

using Spawn = std::function<vec3(vec3 p, vec3 err, vec3 ng, vec3 side)>;

const Spawn kRobust = [](vec3 p, vec3 err, vec3 ng, vec3 side) { return gpu::offsetRayOrigin(p, err, ng, side); };

// Self-hits of rays leaving random triangles at this offset and scale.
size_t selfHits(float offset, float scale, const Spawn& spawn, uint32_t rays, uint64_t seed) {
    test::TestRng rng{seed};
    size_t count = 0;
    for (uint32_t i = 0; i < rays; ++i) {
        const Surface s = randomTriangle(rng, offset, scale);
        vec3 err;
        const vec3 p = pointOn(s, rng, err);
        const vec3 side = rng.uniform() < 0.5f ? s.ng : -s.ng; // either face
        const vec3 d = leaving(rng, side);
        count += hits(spawn(p, err, s.ng, side), d, s.a, s.b, s.c);
    }
    return count;
}

struct Scale {
    float offset, scale;
};
constexpr Scale kScales[] = {{0.0f, 1.0f}, {1e3f, 1.0f}, {0.0f, 1e-3f}, {1e4f, 1e3f}};

} // namespace

TEST(RayOffset, RaysLeavingASurfaceNeverMeetIt) {
    constexpr uint32_t kRays = 1000000;
    for (const Scale& sc : kScales) {
        const size_t robust = selfHits(sc.offset, sc.scale, kRobust, kRays, 1);
        const size_t none = selfHits(
            sc.offset, sc.scale, [](vec3 p, vec3, vec3, vec3) { return p; }, kRays, 1);
        std::printf("offset %g, scale %g: %zu self-hits of %u rays with the robust origin, %zu without an offset\n",
                    double(sc.offset), double(sc.scale), robust, kRays, none);
        EXPECT_EQ(robust, 0u) << "offset " << sc.offset << ", scale " << sc.scale;
        EXPECT_GT(none, 0u) << "the check must see self-hits where there is no offset";
    }
    // A fixed epsilon that is fine at unit scale near the origin fails far from it.
    const size_t fixed = selfHits(
        1e4f, 1e3f, [](vec3 p, vec3, vec3 ng, vec3 side) { return p + 1e-4f * (dot(side, ng) < 0 ? -ng : ng); }, kRays,
        1);
    std::printf("fixed 1e-4 epsilon at offset 1e4, scale 1e3: %zu self-hits\n", fixed);
    EXPECT_GT(fixed, 0u);
}

TEST(RayOffset, ShadowRaysBetweenFacingSurfacesAreNotBlocked) {
    // Two triangles facing each other across a gap: a shadow ray from a point on one to a
    // point on the other (both origins spawned toward each other, the ray stopped just short
    // as the path tracer's visible() does) must meet neither.
    constexpr uint32_t kConnections = 10000;
    for (const Scale& sc : kScales) {
        test::TestRng rng{7};
        size_t blocked = 0;
        for (uint32_t i = 0; i < kConnections; ++i) {
            Surface a = randomTriangle(rng, sc.offset, sc.scale);
            // The second: the first's mirror image across a plane a little above it, facing it.
            const vec3 centre = (a.a + a.b + a.c) / 3.0f;
            const float gap = sc.scale * (0.01f + rng.uniform());
            auto mirror = [&](vec3 v) { return v + 2.0f * (gap - dot(v - centre, a.ng)) * a.ng; };
            Surface b{mirror(a.a), mirror(a.c), mirror(a.b), vec3(0.0f)};
            b.ng = vec3(glm::normalize(glm::cross(glm::dvec3(b.b - b.a), glm::dvec3(b.c - b.a))));
            if (dot(b.ng, a.ng) > 0.0f) b.ng = -b.ng; // facing the first
            vec3 errA, errB;
            const vec3 p = pointOn(a, rng, errA), q = pointOn(b, rng, errB);
            const vec3 from = gpu::offsetRayOrigin(p, errA, a.ng, a.ng);
            const vec3 to = gpu::offsetRayOrigin(q, errB, b.ng, b.ng);
            const vec3 dir = to - from;
            const float distance = glm::length(dir);
            if (!(distance > 0.0f)) continue;
            const vec3 d = dir / distance;
            const float tMax = distance * (1.0f - 1e-4f);
            blocked += hits(from, d, a.a, a.b, a.c, tMax) || hits(from, d, b.a, b.b, b.c, tMax);
        }
        std::printf("offset %g, scale %g: %zu of %u shadow connections blocked\n", double(sc.offset), double(sc.scale),
                    blocked, kConnections);
        EXPECT_EQ(blocked, 0u) << "offset " << sc.offset << ", scale " << sc.scale;
    }
}

TEST(RayOffset, TheOffsetIsFiniteAndSmall) {
    // On exact zeros, infinities stay put, and at 1e5 the move is a few ulps, not metres.
    const vec3 o = gpu::offsetRayOrigin(vec3(0.0f), vec3(0.0f), vec3(0, 1, 0), vec3(0, 1, 0));
    EXPECT_TRUE(std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z));
    EXPECT_GT(o.y, 0.0f);
    const vec3 p(1e5f, 1e5f, 1e5f), err = gpu::barycentricPointError(vec3(1.0f / 3.0f), p, p, p);
    const vec3 far = gpu::offsetRayOrigin(p, err, vec3(0, 1, 0), vec3(0, 1, 0));
    std::printf("at 1e5: moved %.4f m (an ulp is %.4f m)\n", double(far.y - p.y),
                double(std::nextafter(1e5f, 1e6f) - 1e5f));
    EXPECT_GT(far.y, p.y);
    EXPECT_LT(far.y - p.y, 0.1f);
}
