// BVH traversal on the device (tests/shaders/bvh_trace.comp with lib/bvh.glsl) against a
// brute-force CPU reference over every triangle, using the same watertight test
// (shared/ray_triangle.h), so hit/miss decisions must agree exactly: closest hit (same
// triangle or an equal-t tie, t within 1e-5 relative) and any hit, on a sphere, a soup and
// two grids, with rays through edges and vertices, from surfaces, missing, cut by tMax and
// axis-aligned. Also: overflow reporting, the empty tree, and the binding-size check.
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "accel/bvh.h"
#include "accel/bvh_flatten.h"
#include "bvh_trace.comp.spv.h"
#include "bvh_trace_stack4.comp.spv.h"
#include "compute_device.h"
#include "core/random.h"
#include "gpu_test.h"
#include "render/bvh_trace_kernel.h"
#include "scene/procedural_meshes.h"
#include "shared/ray_triangle.h"
#include "test_util.h"
#include "vk/context.h"

using namespace penumbra;
using glm::vec3;
using scene::TriangleMesh;

namespace {

constexpr double kRelT = 1e-5; // t tolerance, relative

using Device = test::ComputeDevice;

using Trace = render::BvhTraceResult;

Result<Trace> trace(Device& d, const render::BvhTraceKernel& kernel, const render::GpuBvh& bvh,
                    const std::vector<gpu::BvhRayGpu>& rays, bool anyHit) {
    return kernel.run(*d.ctx, *d.alloc, d.submitter, bvh, rays, anyHit);
}

using Rng = test::TestRng;

vec3 corner(const TriangleMesh& m, uint32_t triangle, uint32_t k) {
    return m.positions[m.indices[3 * triangle + k]];
}

// `count` rays of eight kinds, meant to find the traversal's weak spots (see the file head).
std::vector<gpu::BvhRayGpu> makeRays(const TriangleMesh& m, uint32_t count, uint64_t seed) {
    accel::Aabb box;
    for (const vec3& p : m.positions)
        box.grow(p);
    const vec3 center = 0.5f * (box.lo + box.hi);
    const float radius = 0.5f * glm::length(box.hi - box.lo);
    constexpr float kInf = 3.4e38f;
    const vec3 axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    Rng rng{seed};
    std::vector<gpu::BvhRayGpu> rays;
    for (uint32_t i = 0; i < count; ++i) {
        const vec3 outside = center + rng.direction() * (2.5f * radius);
        const vec3 inBox = center + rng.inCube() * (0.5f * (box.hi - box.lo));
        const uint32_t t = rng.below(m.triangleCount()), k = rng.below(3);
        const vec3 a = corner(m, t, k), b = corner(m, t, (k + 1) % 3), c = corner(m, t, (k + 2) % 3);
        const vec3 awayFrom = rng.direction() * (0.5f + 1.5f * rng.uniform()) * radius;
        switch (i % 20) {
        case 0:
        case 1:
        case 2:
        case 3:
        case 4:
        case 5: // random, from outside into the box
            rays.push_back({outside, 0.0f, inBox - outside, kInf});
            break;
        case 6:
        case 7:
        case 8: { // exactly through a point on an edge
            const vec3 p = a + rng.uniform() * (b - a);
            rays.push_back({p - awayFrom, 0.0f, awayFrom, kInf});
            break;
        }
        case 9:
        case 10: // exactly through a vertex
            rays.push_back({a - awayFrom, 0.0f, awayFrom, kInf});
            break;
        case 11:
        case 12:
        case 13: { // from a point on a surface, either side; tMin skips the start
            float u = rng.uniform(), v = rng.uniform();
            if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
            rays.push_back({a + u * (b - a) + v * (c - a), 1e-4f * radius, rng.direction(), kInf});
            break;
        }
        case 14:
        case 15: // from outside, pointing away: misses
            rays.push_back({outside, 0.0f, glm::normalize(outside - center) + 0.3f * rng.inCube(), kInf});
            break;
        case 16:
        case 17: // cut short by tMax (direction length 1: t in world units)
            rays.push_back(
                {outside, 0.0f, glm::normalize(inBox - outside), rng.uniform() * glm::length(center - outside) * 1.3f});
            break;
        case 18: // axis-aligned: zero direction components
            rays.push_back({inBox - axes[i % 6] * (2.0f * radius), 0.0f, axes[i % 6], kInf});
            break;
        default: { // in the plane y = centre (the flat grid's own plane), horizontal
            const vec3 o(outside.x, center.y, outside.z), target(inBox.x, center.y, inBox.z);
            rays.push_back({o, 0.0f, target - o, kInf});
            break;
        }
        }
    }
    return rays;
}

gpu::TriangleHit cpuHit(const TriangleMesh& m, const gpu::BvhRayGpu& r, uint32_t t) {
    return gpu::intersectTriangle(r.origin, gpu::rayShear(r.direction), corner(m, t, 0), corner(m, t, 1),
                                  corner(m, t, 2), r.tMin, r.tMax);
}

// Brute force: the nearest hit over all triangles (the first in index order on a tie), or
// (anyHit) whether any triangle is hit at all.
std::pair<uint32_t, float> bruteForce(const TriangleMesh& m, gpu::BvhRayGpu r, bool anyHit) {
    uint32_t best = gpu::kBvhNoHit;
    for (uint32_t t = 0; t < m.triangleCount(); ++t) {
        const gpu::TriangleHit h = cpuHit(m, r, t);
        if (!h.hit) continue;
        best = t;
        r.tMax = h.t;
        if (anyHit) break;
    }
    return {best, r.tMax};
}

struct Comparison {
    uint32_t rays = 0, hits = 0, mismatches = 0, ties = 0;
    double maxRelT = 0.0;
};

// Closest hit: same hit/miss; the same triangle or another hit at the same t; t within kRelT.
void compareClosest(const TriangleMesh& m, const std::vector<gpu::BvhRayGpu>& rays, const Trace& gpuTrace,
                    Comparison& c) {
    for (size_t i = 0; i < rays.size(); ++i) {
        const auto [refTri, refT] = bruteForce(m, rays[i], false);
        const gpu::BvhHitGpu& g = gpuTrace.hits[i];
        ++c.rays;
        bool ok = g.flags == 0 && (g.triangle == gpu::kBvhNoHit) == (refTri == gpu::kBvhNoHit);
        if (ok && refTri != gpu::kBvhNoHit) {
            ++c.hits;
            ok = g.triangle < m.triangleCount();
            const gpu::TriangleHit same = ok ? cpuHit(m, rays[i], g.triangle) : gpu::TriangleHit{};
            const double relT = std::abs(double(g.t) - refT) / refT;
            c.maxRelT = std::max(c.maxRelT, relT);
            ok = ok && same.hit && relT <= kRelT && std::abs(double(same.t) - refT) <= kRelT * refT &&
                 glm::all(glm::lessThanEqual(glm::abs(same.barycentrics - g.barycentrics), glm::vec2(1e-5f)));
            c.ties += ok && g.triangle != refTri;
        }
        if (!ok && ++c.mismatches <= 5)
            ADD_FAILURE() << "ray " << i << ": GPU triangle " << g.triangle << " t " << g.t << " flags " << g.flags
                          << ", reference triangle " << refTri << " t " << refT;
    }
}

// Any hit: hit exactly when brute force finds one, and what it reports is a real hit.
void compareAny(const TriangleMesh& m, const std::vector<gpu::BvhRayGpu>& rays, const Trace& gpuTrace, Comparison& c) {
    for (size_t i = 0; i < rays.size(); ++i) {
        const uint32_t refTri = bruteForce(m, rays[i], true).first;
        const gpu::BvhHitGpu& g = gpuTrace.hits[i];
        ++c.rays;
        c.hits += refTri != gpu::kBvhNoHit;
        bool ok = g.flags == 0 && (g.triangle == gpu::kBvhNoHit) == (refTri == gpu::kBvhNoHit);
        if (ok && g.triangle != gpu::kBvhNoHit) {
            const gpu::TriangleHit h =
                g.triangle < m.triangleCount() ? cpuHit(m, rays[i], g.triangle) : gpu::TriangleHit{};
            ok = h.hit && std::abs(double(h.t) - g.t) <= kRelT * h.t;
        }
        if (!ok && ++c.mismatches <= 5)
            ADD_FAILURE() << "any-hit ray " << i << ": GPU triangle " << g.triangle << ", reference " << refTri;
    }
}

struct Uploaded {
    accel::Bvh bvh;
    render::GpuBvh gpu;
};

Result<Uploaded> buildAndUpload(Device& d, const TriangleMesh& m) {
    auto bvh = accel::buildBvh(m.positions, m.indices);
    PENUMBRA_TRY(bvh);
    auto flat = accel::flattenBvh(*bvh, m.positions, m.indices);
    PENUMBRA_TRY(flat);
    auto gpu = render::GpuBvh::upload(*d.ctx, *d.alloc, d.submitter, *flat);
    PENUMBRA_TRY(gpu);
    return Uploaded{std::move(*bvh), std::move(*gpu)};
}

} // namespace

TEST(BvhTrace, MatchesBruteForceOnLavapipe) {
    auto d = Device::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    {
        auto kernel = render::BvhTraceKernel::create(*d->ctx, PENUMBRA_SPIRV(kSpirv_bvh_trace_comp));
        ASSERT_TRUE(kernel) << kernel.error().message;
        const struct {
            const char* name;
            TriangleMesh mesh;
        } meshes[] = {
            {"uv sphere", scene::makeUvSphere({0.1f, -0.2f, 0.3f}, 1.0f, 24, 48)},
            {"triangle soup", scene::makeTriangleSoup(2000, 3, glm::vec3(-1.0f), glm::vec3(1.0f), 0.2f)},
            {"flat grid", scene::makeGrid({-1.0f, 0.0f, -1.0f}, {2.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 2.0f}, 32, 32)},
            {"wavy grid", scene::makeGrid({-1.0f, 0.0f, -1.0f}, {2.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 2.0f}, 32, 32, 0.15f)},
            // 2 mm triangles 1 km out: quantised node grids down to a few ulps of the coordinates.
            {"far tiny soup", scene::makeTriangleSoup(2000, 7, glm::vec3(1000.0f), glm::vec3(1000.05f), 0.002f)},
        };
        Comparison closest, any;
        uint32_t overflows = 0;
        double closestMs = 0.0, anyMs = 0.0;
        uint64_t seed = 1;
        for (const auto& [name, mesh] : meshes) {
            auto up = buildAndUpload(*d, mesh);
            ASSERT_TRUE(up) << up.error().message;
            const std::vector<gpu::BvhRayGpu> rays = makeRays(mesh, 32768, seed++);
            auto c = trace(*d, *kernel, up->gpu, rays, false);
            auto a = trace(*d, *kernel, up->gpu, rays, true);
            ASSERT_TRUE(c && a);
            const uint32_t earlier = closest.mismatches + any.mismatches;
            compareClosest(mesh, rays, *c, closest);
            compareAny(mesh, rays, *a, any);
            overflows += c->stackOverflows + a->stackOverflows;
            closestMs += c->ms;
            anyMs += a->ms;
            std::printf("%-13s %5u triangles, depth %2u: %zu rays, %u mismatches\n", name, mesh.triangleCount(),
                        up->bvh.stats.maxDepth, rays.size(), closest.mismatches + any.mismatches - earlier);
        }
        std::printf("closest hit: %u rays, %u hits (%u equal-t ties on another triangle), %u mismatches, max relative "
                    "t error %.2e, %.2f Mrays/s\n",
                    closest.rays, closest.hits, closest.ties, closest.mismatches, closest.maxRelT,
                    closest.rays / closestMs / 1e3);
        std::printf("any hit:     %u rays, %u hits, %u mismatches, %.2f Mrays/s; stack overflows: %u\n", any.rays,
                    any.hits, any.mismatches, any.rays / anyMs / 1e3, overflows);
        EXPECT_GE(closest.rays, 100000u);
        EXPECT_EQ(closest.mismatches, 0u);
        EXPECT_EQ(any.mismatches, 0u);
        EXPECT_EQ(overflows, 0u);
        EXPECT_LE(closest.maxRelT, kRelT);
    }
    EXPECT_TRUE(test::noValidationMessagesSince(d->ctx->validationLog(), before));
}

TEST(BvhTrace, StackOverflowIsCountedNotHidden) {
    // The same tree through a kernel with a 4-entry stack: deep paths must overflow, and each
    // overflowing ray must say so. With the real stack, the same rays never overflow.
    auto d = Device::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    {
        auto small = render::BvhTraceKernel::create(*d->ctx, PENUMBRA_SPIRV(kSpirv_bvh_trace_stack4_comp));
        auto full = render::BvhTraceKernel::create(*d->ctx, PENUMBRA_SPIRV(kSpirv_bvh_trace_comp));
        ASSERT_TRUE(small && full);
        const TriangleMesh mesh = scene::makeTriangleSoup(4000, 9, glm::vec3(-1.0f), glm::vec3(1.0f), 0.3f);
        auto up = buildAndUpload(*d, mesh);
        ASSERT_TRUE(up) << up.error().message;
        ASSERT_GT(up->bvh.stats.maxDepth, 6u);
        const std::vector<gpu::BvhRayGpu> rays = makeRays(mesh, 4096, 77);
        auto s = trace(*d, *small, up->gpu, rays, false);
        auto f = trace(*d, *full, up->gpu, rays, false);
        ASSERT_TRUE(s && f);
        uint32_t flagged = 0;
        for (const gpu::BvhHitGpu& h : s->hits)
            flagged += (h.flags & gpu::kBvhFlagStackOverflow) != 0;
        std::printf("4-entry stack: %u of %zu rays overflowed (counter %u); full stack: %u\n", flagged, rays.size(),
                    s->stackOverflows, f->stackOverflows);
        EXPECT_GT(s->stackOverflows, 0u);
        EXPECT_EQ(s->stackOverflows, flagged);
        EXPECT_EQ(f->stackOverflows, 0u);
    }
    EXPECT_TRUE(test::noValidationMessagesSince(d->ctx->validationLog(), before));
}

TEST(BvhTrace, EmptyTreeMissesEverything) {
    auto d = Device::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    {
        auto kernel = render::BvhTraceKernel::create(*d->ctx, PENUMBRA_SPIRV(kSpirv_bvh_trace_comp));
        ASSERT_TRUE(kernel);
        auto up = buildAndUpload(*d, TriangleMesh{});
        ASSERT_TRUE(up) << up.error().message;
        const std::vector<gpu::BvhRayGpu> rays =
            makeRays(scene::makeUvSphere(glm::vec3(0.0f), 1.0f, 4, 8), 1000, 5); // rays from some other scene
        for (bool anyHit : {false, true}) {
            auto t = trace(*d, *kernel, up->gpu, rays, anyHit);
            ASSERT_TRUE(t);
            for (const gpu::BvhHitGpu& h : t->hits)
                ASSERT_EQ(h.triangle, gpu::kBvhNoHit);
        }
    }
    EXPECT_TRUE(test::noValidationMessagesSince(d->ctx->validationLog(), before));
}

TEST(BvhTrace, OversizedBufferFailsBeforeAllocating) {
    auto d = Device::create();
    ASSERT_TRUE(d);
    // One triangle past the device's texel-buffer limit (2 GiB on lavapipe): the check the
    // upload makes, on the sizes alone, since such a tree would not fit this machine's memory.
    const uint64_t limit = d->ctx->properties().limits.maxTexelBufferElements;
    accel::FlatBvhBytes bytes{sizeof(gpu::BvhNodeGpu),
                              (limit / gpu::kBvhTriangleTexels + 1) * sizeof(gpu::BvhTriangleGpu)};
    auto fits = render::checkBvhFits(*d->ctx, bytes);
    ASSERT_FALSE(fits);
    EXPECT_EQ(fits.error().kind, ErrorKind::Unsupported);
    EXPECT_NE(fits.error().message.find("BVH triangle buffer needs"), std::string::npos) << fits.error().message;
    EXPECT_NE(fits.error().message.find(d->ctx->deviceInfo().name), std::string::npos) << fits.error().message;
    EXPECT_NE(fits.error().message.find("(maxTexelBufferElements)"), std::string::npos) << fits.error().message;
    bytes.triangles -= sizeof(gpu::BvhTriangleGpu);
    EXPECT_TRUE(render::checkBvhFits(*d->ctx, bytes)) << "one triangle fewer fits";
    std::printf("%s\n", fits.error().message.c_str());
}
