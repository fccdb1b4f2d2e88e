// The BVH builder and its GPU layout on the CPU: tree invariants on several meshes,
// determinism across runs and thread counts, SAH quality against an object-median tree,
// degenerate and hostile input, the depth bound, and the storage-buffer size check.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include <gtest/gtest.h>

#include "accel/bvh.h"
#include "accel/bvh_flatten.h"
#include "scene/procedural_meshes.h"

using namespace penumbra;
using scene::TriangleMesh;

namespace {

// A sphere, a clustered soup and a wavy grid: uneven density, where SAH matters.
TriangleMesh mixedMesh(uint32_t scale = 1) {
    TriangleMesh m = scene::makeUvSphere({0.0f, 1.0f, 0.0f}, 1.0f, 16 * scale, 32 * scale);
    m.append(scene::makeTriangleSoup(1500 * scale * scale, 11, {2.0f, 0.0f, -1.0f}, {3.0f, 1.0f, 1.0f}, 0.05f));
    m.append(
        scene::makeGrid({-4.0f, 0.0f, -4.0f}, {8.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 8.0f}, 24 * scale, 24 * scale, 0.3f));
    return m;
}

// Every structural promise of buildBvh(), checked node by node.
void expectInvariants(const accel::Bvh& bvh, const TriangleMesh& m, const accel::BvhBuildOptions& o = {}) {
    const uint32_t n = m.triangleCount();
    ASSERT_EQ(bvh.triangles.size(), n);
    std::vector<int> inLeaf(n, 0), seenId(n, 0), visits(bvh.nodes.size(), 0);
    for (uint32_t id : bvh.triangles)
        ASSERT_LT(id, n);
    for (uint32_t id : bvh.triangles)
        ++seenId[id];
    EXPECT_TRUE(std::all_of(seenId.begin(), seenId.end(), [](int c) { return c == 1; })) << "not a permutation";
    if (n == 0) {
        EXPECT_TRUE(bvh.nodes.empty());
        return;
    }
    uint32_t leaves = 0, deepest = 0;
    std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}}; // node, depth
    while (!stack.empty()) {
        const auto [i, depth] = stack.back();
        stack.pop_back();
        ASSERT_LT(i, bvh.nodes.size());
        ++visits[i];
        deepest = std::max(deepest, depth);
        const accel::BvhNode& node = bvh.nodes[i];
        if (node.leaf()) {
            ++leaves;
            ASSERT_LE(node.count, o.maxLeafSize);
            ASSERT_LE(node.index + node.count, n);
            for (uint32_t k = node.index; k < node.index + node.count; ++k) {
                ++inLeaf[k];
                const uint32_t t = bvh.triangles[k];
                for (int c = 0; c < 3; ++c)
                    EXPECT_TRUE(
                        node.box.contains({m.positions[m.indices[3 * t + c]], m.positions[m.indices[3 * t + c]]}))
                        << "triangle " << t << " sticks out of its leaf";
            }
            continue;
        }
        ASSERT_GT(node.index, i + 1) << "right child must follow the left subtree";
        for (uint32_t c : {i + 1, node.index}) {
            ASSERT_LT(c, bvh.nodes.size());
            EXPECT_TRUE(node.box.contains(bvh.nodes[c].box)) << "child " << c << " outside parent " << i;
            stack.push_back({c, depth + 1});
        }
    }
    EXPECT_TRUE(std::all_of(visits.begin(), visits.end(), [](int c) { return c == 1; })) << "unreachable node";
    EXPECT_TRUE(std::all_of(inLeaf.begin(), inLeaf.end(), [](int c) { return c == 1; })) << "leaf ranges overlap";
    EXPECT_LE(deepest, o.maxDepth);
    EXPECT_EQ(bvh.stats.maxDepth, deepest);
    EXPECT_EQ(accel::maxDepth(bvh), deepest);
    EXPECT_EQ(bvh.stats.leafCount, leaves);
    EXPECT_EQ(bvh.stats.nodeCount, bvh.nodes.size());
    EXPECT_EQ(bvh.stats.nodeCount, 2 * leaves - 1);
}

// Object median on the widest centroid axis, leaves of up to maxLeaf: the baseline SAH beats.
uint32_t medianNode(accel::Bvh& bvh, std::vector<glm::vec3>& centroids, std::vector<accel::Aabb>& boxes, uint32_t begin,
                    uint32_t end, uint32_t maxLeaf) {
    const auto node = uint32_t(bvh.nodes.size());
    accel::Aabb box, cbox;
    for (uint32_t i = begin; i < end; ++i) {
        box.grow(boxes[bvh.triangles[i]]);
        cbox.grow(centroids[bvh.triangles[i]]);
    }
    bvh.nodes.push_back({box, begin, end - begin});
    if (end - begin <= maxLeaf) return node;
    const glm::vec3 e = cbox.hi - cbox.lo;
    const int a = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    const uint32_t mid = (begin + end) / 2;
    std::nth_element(bvh.triangles.begin() + begin, bvh.triangles.begin() + mid, bvh.triangles.begin() + end,
                     [&](uint32_t p, uint32_t q) { return centroids[p][a] < centroids[q][a]; });
    bvh.nodes[node].count = 0;
    medianNode(bvh, centroids, boxes, begin, mid, maxLeaf);
    const uint32_t right = medianNode(bvh, centroids, boxes, mid, end, maxLeaf);
    bvh.nodes[node].index = right;
    return node;
}

accel::Bvh medianTree(const TriangleMesh& m, uint32_t maxLeaf) {
    accel::Bvh bvh;
    std::vector<glm::vec3> centroids;
    std::vector<accel::Aabb> boxes;
    for (uint32_t t = 0; t < m.triangleCount(); ++t) {
        accel::Aabb b;
        for (int c = 0; c < 3; ++c)
            b.grow(m.positions[m.indices[3 * t + c]]);
        boxes.push_back(b);
        centroids.push_back(b.lo + b.hi);
    }
    bvh.triangles.resize(m.triangleCount());
    std::iota(bvh.triangles.begin(), bvh.triangles.end(), 0u);
    medianNode(bvh, centroids, boxes, 0, m.triangleCount(), maxLeaf);
    bvh.stats.nodeCount = uint32_t(bvh.nodes.size());
    bvh.stats.leafCount = uint32_t(std::count_if(bvh.nodes.begin(), bvh.nodes.end(), [](auto& n) { return n.leaf(); }));
    bvh.stats.maxDepth = accel::maxDepth(bvh);
    return bvh;
}

bool sameTree(const accel::Bvh& a, const accel::Bvh& b) {
    return a.triangles == b.triangles && a.nodes.size() == b.nodes.size() &&
           std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(accel::BvhNode)) == 0;
}

} // namespace

TEST(Bvh, InvariantsHoldOnSeveralMeshes) {
    const TriangleMesh meshes[] = {
        scene::makeUvSphere({0.0f, 0.0f, 0.0f}, 1.0f, 24, 48),
        scene::makeTriangleSoup(3000, 5, glm::vec3(-1.0f), glm::vec3(1.0f), 0.1f),
        scene::makeGrid({-1.0f, 0.0f, -1.0f}, {2.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 2.0f}, 40, 40),
        mixedMesh(),
        scene::makeUvSphere({0.0f, 0.0f, 0.0f}, 1.0f, 2, 3), // 6 triangles: a root leaf or one split
    };
    for (const TriangleMesh& m : meshes) {
        auto bvh = accel::buildBvh(m.positions, m.indices);
        ASSERT_TRUE(bvh) << bvh.error().message;
        expectInvariants(*bvh, m);
        std::printf("%u triangles: %u nodes, depth %u, SAH %.3f, %.2f ms\n", m.triangleCount(), bvh->stats.nodeCount,
                    bvh->stats.maxDepth, bvh->stats.sahCost, bvh->stats.buildMs);
    }
}

TEST(Bvh, OptionsChangeTheTreeWithinTheirLimits) {
    const TriangleMesh m = mixedMesh();
    for (uint32_t leaf : {1u, 2u, 7u}) {
        accel::BvhBuildOptions o;
        o.maxLeafSize = leaf;
        o.binCount = leaf == 7 ? 8 : 32;
        auto bvh = accel::buildBvh(m.positions, m.indices, o);
        ASSERT_TRUE(bvh) << bvh.error().message;
        expectInvariants(*bvh, m, o);
    }
    accel::BvhBuildOptions bad;
    bad.maxLeafSize = 8;
    EXPECT_FALSE(accel::buildBvh(m.positions, m.indices, bad)) << "8 does not fit the 3-bit leaf count";
    bad = {};
    bad.binCount = 65;
    EXPECT_FALSE(accel::buildBvh(m.positions, m.indices, bad));
}

TEST(Bvh, DeterministicAcrossRunsAndThreadCounts) {
    const TriangleMesh m = mixedMesh(4); // ~58k triangles: above the task grain, so threads split work
    accel::BvhBuildOptions one, two, many;
    one.threads = 1;
    two.threads = 2;
    many.threads = 5;
    auto a = accel::buildBvh(m.positions, m.indices, two);
    auto b = accel::buildBvh(m.positions, m.indices, two);
    auto c = accel::buildBvh(m.positions, m.indices, one);
    auto d = accel::buildBvh(m.positions, m.indices, many);
    ASSERT_TRUE(a && b && c && d);
    expectInvariants(*a, m);
    EXPECT_TRUE(sameTree(*a, *b)) << "two builds with 2 threads differ";
    EXPECT_TRUE(sameTree(*a, *c)) << "1 thread and 2 threads differ";
    EXPECT_TRUE(sameTree(*a, *d)) << "5 threads and 2 threads differ";
    EXPECT_EQ(a->stats.sahCost, c->stats.sahCost);
}

TEST(Bvh, SahBeatsObjectMedianSplit) {
    const TriangleMesh m = mixedMesh();
    auto sah = accel::buildBvh(m.positions, m.indices);
    ASSERT_TRUE(sah);
    const accel::Bvh median = medianTree(m, 4);
    expectInvariants(median, m);
    const double medianCost = accel::sahCost(median, 1.0f, 1.0f);
    std::printf("SAH cost: binned SAH %.3f, object median %.3f (%u triangles)\n", sah->stats.sahCost, medianCost,
                m.triangleCount());
    EXPECT_LT(sah->stats.sahCost, 0.8 * medianCost);
}

TEST(Bvh, SahCostOfSmallTreesByHand) {
    // One triangle: a single leaf, cost = intersectionCost.
    TriangleMesh one{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}};
    auto a = accel::buildBvh(one.positions, one.indices);
    ASSERT_TRUE(a);
    EXPECT_EQ(a->nodes.size(), 1u);
    EXPECT_DOUBLE_EQ(accel::sahCost(*a, 1.0f, 2.0f), 2.0);
    // Two unit triangles 10 apart on x: root + two leaves.
    TriangleMesh two = one;
    two.append({{{10, 0, 0}, {11, 0, 0}, {10, 1, 0}}, {0, 1, 2}});
    accel::BvhBuildOptions o;
    o.maxLeafSize = 1;
    auto b = accel::buildBvh(two.positions, two.indices, o);
    ASSERT_TRUE(b);
    ASSERT_EQ(b->nodes.size(), 3u);
    const double root = 11.0 * 1.0, leaf = 1.0 * 1.0; // half areas: the boxes are flat in z
    EXPECT_NEAR(accel::sahCost(*b, 1.0f, 1.0f), 1.0 + 2.0 * leaf / root, 1e-9);
}

TEST(Bvh, DegenerateTrianglesAreKept) {
    TriangleMesh m = scene::makeUvSphere({0.0f, 0.0f, 0.0f}, 1.0f, 8, 16);
    const auto base = uint32_t(m.positions.size());
    m.positions.push_back({0.5f, 0.5f, 0.5f});
    m.positions.push_back({1.5f, 1.5f, 1.5f});
    m.positions.push_back({1.0f, 1.0f, 1.0f});
    for (uint32_t i = 0; i < 50; ++i) // collinear, repeated-vertex and single-point triangles
        m.indices.insert(m.indices.end(),
                         {base, base + 1, base + 2, base, base, base + 1, base + 2, base + 2, base + 2});
    auto bvh = accel::buildBvh(m.positions, m.indices);
    ASSERT_TRUE(bvh) << bvh.error().message;
    expectInvariants(*bvh, m);
    EXPECT_TRUE(std::isfinite(bvh->stats.sahCost));
}

TEST(Bvh, AllTrianglesAtOnePoint) {
    TriangleMesh m;
    m.positions.assign(3, glm::vec3(2.0f, -1.0f, 0.5f));
    for (uint32_t i = 0; i < 1000; ++i)
        m.indices.insert(m.indices.end(), {0, 1, 2});
    auto bvh = accel::buildBvh(m.positions, m.indices);
    ASSERT_TRUE(bvh) << bvh.error().message;
    expectInvariants(*bvh, m);
    // No split separates anything: median splits, a balanced tree of 1000 / 4 leaves.
    EXPECT_EQ(bvh->stats.maxDepth, 8u);
    EXPECT_TRUE(std::isfinite(bvh->stats.sahCost));
}

TEST(Bvh, EmptyInputIsAnEmptyTree) {
    auto bvh = accel::buildBvh({}, {});
    ASSERT_TRUE(bvh) << bvh.error().message;
    EXPECT_TRUE(bvh->nodes.empty());
    EXPECT_TRUE(bvh->triangles.empty());
    EXPECT_EQ(accel::sahCost(*bvh, 1.0f, 1.0f), 0.0);
    auto flat = accel::flattenBvh(*bvh, {}, {});
    ASSERT_TRUE(flat);
    ASSERT_EQ(flat->nodes.size(), 1u) << "the GPU always finds a root";
    for (int k = 0; k < 4; ++k)
        EXPECT_EQ(flat->nodes[0].child[k], gpu::kBvhEmptyChild);
}

TEST(Bvh, HostileInputIsAClearError) {
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<uint32_t> notTriangles = {0, 1};
    auto a = accel::buildBvh(p, notTriangles);
    ASSERT_FALSE(a);
    EXPECT_EQ(a.error().kind, ErrorKind::BadInput);
    EXPECT_NE(a.error().message.find("multiple of 3"), std::string::npos) << a.error().message;
    const std::vector<uint32_t> outOfRange = {0, 1, 3};
    auto b = accel::buildBvh(p, outOfRange);
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().message.find("vertex 3 of 3"), std::string::npos) << b.error().message;
    std::vector<glm::vec3> nan = p;
    nan[1].y = std::nanf("");
    auto c = accel::buildBvh(nan, std::vector<uint32_t>{0, 1, 2});
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("non-finite"), std::string::npos) << c.error().message;
}

TEST(Bvh, DepthBoundHoldsWhereSahWouldGoDeeper) {
    // The same mechanism keeps every tree within gpu::kBvhMaxDepth; a tight bound shows it.
    const TriangleMesh m = mixedMesh();
    auto free = accel::buildBvh(m.positions, m.indices);
    ASSERT_TRUE(free);
    accel::BvhBuildOptions o;
    o.maxDepth = 11; // ceil(log2(ceil(3612 / 4))) = 10 levels are the least possible
    ASSERT_GT(free->stats.maxDepth, o.maxDepth + 2) << "SAH alone must go deeper for this test to mean anything";
    auto tight = accel::buildBvh(m.positions, m.indices, o);
    ASSERT_TRUE(tight) << tight.error().message;
    expectInvariants(*tight, m, o);
    EXPECT_EQ(tight->stats.maxDepth, o.maxDepth);
    std::printf("depth %u -> %u under the bound, SAH %.3f -> %.3f\n", free->stats.maxDepth, tight->stats.maxDepth,
                free->stats.sahCost, tight->stats.sahCost);
    EXPECT_GE(tight->stats.sahCost, free->stats.sahCost);
    o.maxDepth = 9;
    auto impossible = accel::buildBvh(m.positions, m.indices, o);
    ASSERT_FALSE(impossible);
    EXPECT_NE(impossible.error().message.find("too small"), std::string::npos) << impossible.error().message;
    o.maxDepth = gpu::kBvhMaxDepth + 1;
    EXPECT_FALSE(accel::buildBvh(m.positions, m.indices, o)) << "deeper than the GPU stack allows";
}

// Walks the CPU and GPU trees of `m` together (see the test below).
void expectGpuLayoutMirrors(const TriangleMesh& m) {
    auto bvh = accel::buildBvh(m.positions, m.indices);
    ASSERT_TRUE(bvh);
    auto flat = accel::flattenBvh(*bvh, m.positions, m.indices);
    ASSERT_TRUE(flat) << flat.error().message;
    // Walk both trees together: each 4-wide node holds its binary node's children, with an
    // inner child replaced by that child's two children; every GPU link names the CPU node,
    // padded boxes contain it, unused slots are empty, and every GPU node is reached once.
    std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}}; // CPU node, GPU node
    std::vector<uint32_t> reached(flat->nodes.size(), 0);
    uint32_t leafTriangles = 0, usedSlots = 0;
    while (!stack.empty()) {
        const auto [cpu, g] = stack.back();
        stack.pop_back();
        ASSERT_LT(g, flat->nodes.size());
        ++reached[g];
        const gpu::BvhNodeGpu& node = flat->nodes[g];
        const gpu::BvhChildBoxes boxes = gpu::bvhChildBoxes(node);
        std::vector<uint32_t> children;
        for (uint32_t c : {cpu + 1, bvh->nodes[cpu].index}) {
            if (bvh->nodes[c].leaf()) {
                children.push_back(c);
            } else {
                children.push_back(c + 1);
                children.push_back(bvh->nodes[c].index);
            }
        }
        for (uint32_t k = 0; k < 4; ++k) {
            const accel::Aabb box{{boxes.loX[k], boxes.loY[k], boxes.loZ[k]},
                                  {boxes.hiX[k], boxes.hiY[k], boxes.hiZ[k]}};
            if (k >= children.size()) {
                EXPECT_EQ(node.child[k], gpu::kBvhEmptyChild);
                EXPECT_TRUE(box.empty());
                continue;
            }
            ++usedSlots;
            const accel::BvhNode& c = bvh->nodes[children[k]];
            EXPECT_TRUE(box.contains(c.box));
            EXPECT_TRUE(glm::all(glm::lessThan(box.lo, c.box.lo))) << "padding moves every face outward";
            for (uint32_t a = 0; a < 3; ++a) {
                // Quantisation widens each face by at most one grid cell, or one rounding
                // step of the coordinate where cells are finer than that (plus the padding).
                const float cell = gpu::bvhCellSize(node.exponents, a);
                const float pad = 2.0f * accel::kBoxPadding * glm::length(c.box.hi - c.box.lo) + 1e-30f;
                const float ulpLo = 2.0f * std::abs(c.box.lo[a]) * 0x1p-23f;
                const float ulpHi = 2.0f * std::abs(c.box.hi[a]) * 0x1p-23f;
                EXPECT_LE(c.box.lo[a] - box.lo[a], std::max(cell, ulpLo) + pad) << "axis " << a;
                EXPECT_LE(box.hi[a] - c.box.hi[a], std::max(cell, ulpHi) + pad) << "axis " << a;
            }
            if (c.leaf()) {
                EXPECT_EQ(node.child[k], gpu::kBvhLeafBit | (c.count << gpu::kBvhCountShift) | c.index);
                leafTriangles += c.count;
            } else {
                ASSERT_EQ(node.child[k] & gpu::kBvhLeafBit, 0u);
                stack.push_back({children[k], node.child[k]});
            }
        }
    }
    EXPECT_EQ(leafTriangles, m.triangleCount());
    for (uint32_t r : reached)
        EXPECT_EQ(r, 1u);
    std::printf("%u binary nodes -> %zu 4-wide nodes, %.2f children each\n", bvh->stats.nodeCount, flat->nodes.size(),
                double(usedSlots) / double(flat->nodes.size()));
    EXPECT_LT(flat->nodes.size(), bvh->stats.nodeCount - bvh->stats.leafCount);
    for (size_t i = 0; i < bvh->triangles.size(); ++i) {
        const uint32_t t = bvh->triangles[i];
        EXPECT_EQ(flat->triangles[i].id, t);
        EXPECT_EQ(flat->triangles[i].v0, m.positions[m.indices[3 * t]]);
        EXPECT_EQ(flat->triangles[i].v1, m.positions[m.indices[3 * t + 1]]);
        EXPECT_EQ(flat->triangles[i].v2, m.positions[m.indices[3 * t + 2]]);
    }
    const accel::FlatBvhBytes bytes = accel::flatBytes(*flat);
    EXPECT_EQ(bytes.total(), accel::flatBytes(*bvh).total()) << "sizes are known before flattening";
    EXPECT_EQ(bytes.total(), flat->nodes.size() * 64 + m.triangleCount() * 48ull);
}

TEST(BvhFlatten, GpuLayoutMirrorsTheTree) {
    expectGpuLayoutMirrors(mixedMesh());
}

TEST(BvhFlatten, QuantisedBoxesHoldAtEveryScaleAndOffset) {
    // Tiny triangles far from the origin are the hard case for an 8-bit grid over a float
    // origin: the grid cells shrink to a few ulps of the coordinates.
    for (float size : {1e-6f, 1e-2f, 1.0f, 1e4f})
        for (float offset : {0.0f, 1e3f, -3e6f}) {
            SCOPED_TRACE("size " + std::to_string(size) + ", offset " + std::to_string(offset));
            const glm::vec3 lo(offset), hi = lo + glm::vec3(size * 20.0f, size * 3.0f, size * 20.0f);
            expectGpuLayoutMirrors(scene::makeTriangleSoup(400, 3, lo, hi, size));
        }
}

TEST(BvhFlatten, SpanBeyondTheGridFailsClearly) {
    TriangleMesh m{{{-3e38f, 0, 0}, {-3e38f, 1, 0}, {-3e38f, 0, 1}, {3e38f, 0, 0}, {3e38f, 1, 0}, {3e38f, 0, 1}},
                   {0, 1, 2, 3, 4, 5}};
    auto bvh = accel::buildBvh(m.positions, m.indices);
    ASSERT_TRUE(bvh) << bvh.error().message;
    auto flat = accel::flattenBvh(*bvh, m.positions, m.indices);
    ASSERT_FALSE(flat);
    EXPECT_EQ(flat.error().kind, ErrorKind::Unsupported);
    EXPECT_NE(flat.error().message.find("beyond what its 8-bit grid can cover"), std::string::npos)
        << flat.error().message;
}

TEST(BvhFlatten, SingleLeafTreeGetsARoot) {
    TriangleMesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}};
    auto bvh = accel::buildBvh(m.positions, m.indices);
    ASSERT_TRUE(bvh);
    auto flat = accel::flattenBvh(*bvh, m.positions, m.indices);
    ASSERT_TRUE(flat);
    ASSERT_EQ(flat->nodes.size(), 1u);
    EXPECT_EQ(flat->nodes[0].child[0], gpu::kBvhLeafBit | (1u << gpu::kBvhCountShift));
    for (int k = 1; k < 4; ++k)
        EXPECT_EQ(flat->nodes[0].child[k], gpu::kBvhEmptyChild);
    auto mismatched = accel::flattenBvh(*bvh, m.positions, std::vector<uint32_t>{});
    EXPECT_FALSE(mismatched) << "a tree flattened with another mesh's indices";
}

TEST(BvhFlatten, BindingLimitIsCheckedPerBuffer) {
    constexpr uint64_t kLimit = 1ull << 27; // texels: lavapipe's maxTexelBufferElements
    accel::FlatBvhBytes bytes{kLimit * 16, kLimit * 16};
    EXPECT_TRUE(accel::checkBindingLimits(bytes, kLimit, "test device")) << "exactly the limit fits";
    bytes.nodes = kLimit * 16 + 64;
    auto nodes = accel::checkBindingLimits(bytes, kLimit, "test device");
    ASSERT_FALSE(nodes);
    EXPECT_EQ(nodes.error().kind, ErrorKind::Unsupported);
    EXPECT_EQ(nodes.error().message, "BVH node buffer needs 2049 MiB (134217732 texels) for 33554433 nodes; test "
                                     "device binds at most 134217728 texels of 16 bytes (maxTexelBufferElements)");
    bytes.nodes = 1024;
    bytes.triangles = 48ull * 50000000; // 50 M triangles
    auto triangles = accel::checkBindingLimits(bytes, kLimit, "test device");
    ASSERT_FALSE(triangles);
    EXPECT_NE(
        triangles.error().message.find("triangle buffer needs 2289 MiB (150000000 texels) for 50000000 triangles"),
        std::string::npos)
        << triangles.error().message;
}
