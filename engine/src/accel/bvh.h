// Bounding volume hierarchy over triangles, built on the CPU with binned SAH (Wald 2007,
// "On fast construction of SAH-based bounding volume hierarchies"). Binary tree, nodes in
// depth-first order; leaves hold at most a few triangles. The GPU layout that the path
// tracer walks is made from this tree by flattenBvh() (bvh_flatten.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "penumbra/error.h"
#include "shared/bvh.h"

namespace penumbra::accel {

// Axis-aligned box, world space. Empty: lo = +max, hi = -max (grow() fixes both).
struct Aabb {
    glm::vec3 lo{3.4e38f};
    glm::vec3 hi{-3.4e38f};

    void grow(const glm::vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const Aabb& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    bool empty() const { return lo.x > hi.x; }
    bool contains(const Aabb& b) const {
        return glm::all(glm::lessThanEqual(lo, b.lo) && glm::lessThanEqual(b.hi, hi));
    }
    // Half the surface area: SAH only ever uses ratios of areas.
    float halfArea() const {
        if (empty()) return 0.0f;
        const glm::vec3 e = hi - lo;
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

// 32 bytes. Inner node: the left child is the next node, `index` is the right child.
// Leaf: `count` triangles from Bvh::triangles[index].
struct BvhNode {
    Aabb box;
    uint32_t index = 0;
    uint32_t count = 0; // 0 for an inner node
    bool leaf() const { return count != 0; }
};

struct BvhBuildOptions {
    // SAH cost model: a node visit costs traversalCost, one ray/triangle test intersectionCost.
    // On lavapipe one binary-node visit loaded a 2-wide node (14 floats/uints) and tested two
    // boxes, about as much work as one watertight triangle test (9 floats and ~40 flops): 1:1.
    // Measured with penumbra-bench at 100k triangles: 1.5:1, 2:1 and 3:1 trace no faster; with
    // the 4-wide GPU nodes (bvh_flatten.h), 0.5:1 traces no faster at 100k and 1M either.
    float traversalCost = 1.0f;
    float intersectionCost = 1.0f;
    uint32_t binCount = 32;   // bins per axis (2..64) for big nodes; min(binCount, 4 + n / 16) for n triangles
    uint32_t maxLeafSize = 4; // 1..gpu::kBvhMaxLeafSize triangles per leaf
    uint32_t maxDepth = gpu::kBvhMaxDepth; // edges from the root to the deepest leaf
    uint32_t threads = 0;                  // 0: std::thread::hardware_concurrency()
};

struct BvhStats {
    double sahCost = 0.0;   // expected cost of a ray through the root box (sahCost() below)
    uint32_t nodeCount = 0; // inner nodes + leaves
    uint32_t leafCount = 0;
    uint32_t maxDepth = 0; // edges from the root to the deepest leaf
    double buildMs = 0.0;  // wall clock, triangles in to tree out (sahCost is computed after)
};

struct Bvh {
    std::vector<BvhNode> nodes;      // depth-first pre-order; nodes[0] is the root; empty without triangles
    std::vector<uint32_t> triangles; // triangle numbers (index-list position / 3) in leaf order
    BvhStats stats;
};

// `indices` holds 3 entries per triangle into `positions` (world space). Zero-area
// triangles are kept (they are in the tree and never hit). No triangles: an empty tree.
// Errors: index count not a multiple of 3, an index out of range, a non-finite position,
// more than gpu::kBvhMaxTriangles triangles, or options out of range.
Result<Bvh> buildBvh(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                     const BvhBuildOptions& options = {});

// The standard SAH cost of a finished tree, normalised by the root's area:
//   sum over inner nodes  traversalCost    * area(node) / area(root)
// + sum over leaves       intersectionCost * count(leaf) * area(leaf) / area(root).
// 0 for an empty tree. When the root box has no area (every triangle on one point or one
// axis-aligned line) rays hit all boxes or none, so every area ratio counts as 1.
double sahCost(const Bvh& bvh, float traversalCost, float intersectionCost);

// Edges from the root to the deepest leaf (0 for a single leaf or an empty tree).
uint32_t maxDepth(const Bvh& bvh);

} // namespace penumbra::accel
