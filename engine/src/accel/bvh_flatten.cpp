// From the CPU tree to the GPU layout (see bvh_flatten.h).
#include "accel/bvh_flatten.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace penumbra::accel {

namespace {

uint32_t leafLink(uint32_t first, uint32_t count) {
    return gpu::kBvhLeafBit | (count << gpu::kBvhCountShift) | first;
}

// The box a parent stores for a child, grown outward (see kBoxPadding), and by at least one
// ulp even where the padding is below the coordinates' resolution.
void childBox(const Aabb& box, glm::vec3& lo, glm::vec3& hi) {
    const glm::vec3 e = box.hi - box.lo;
    const float pad = std::max(e.x, std::max(e.y, e.z)) * kBoxPadding;
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::nextafter(box.lo[a] - pad, -INFINITY);
        hi[a] = std::nextafter(box.hi[a] + pad, INFINITY);
    }
}

uint64_t ceilMiB(uint64_t bytes) {
    return (bytes + (1u << 20) - 1) >> 20;
}

struct Slot {
    Aabb box; // the child's own box, unpadded
    uint32_t link;
};

// Plane value q on a grid axis, exactly as the traversal computes it (shared/bvh.h).
float dequantize(float origin, float cell, uint32_t q) {
    return gpu::bvhDequantize(q * 0x01010101u, origin, cell).x;
}

// A 4-wide node over `count` children (the rest are empty slots): each child's padded box
// quantised outward on the node's grid, so the box the traversal tests contains it.
Result<gpu::BvhNodeGpu> makeNode(const Slot* slots, uint32_t count) {
    gpu::BvhNodeGpu node{};
    glm::vec3 lo[4], hi[4];
    Aabb all;
    for (uint32_t k = 0; k < count; ++k) {
        childBox(slots[k].box, lo[k], hi[k]);
        all.grow({lo[k], hi[k]});
    }
    uint32_t q[6] = {}; // loX, loY, loZ, hiX, hiY, hiZ: byte k for child k
    for (int a = 0; a < 3; ++a) {
        const float origin = count > 0 ? all.lo[a] : 0.0f;
        const float top = count > 0 ? all.hi[a] : 0.0f;
        // The least cell 2^(e - 127) whose 255 steps from the origin reach the top.
        int exp2 = 0;
        std::frexp((top - origin) / 255.0f, &exp2); // x = m 2^exp2, m in [0.5, 1): 2^exp2 > x
        int e = std::clamp(exp2 + 126, 1, 254);
        while (e < 254 && dequantize(origin, std::ldexp(1.0f, e - 127), 255) < top)
            ++e;
        const float cell = std::ldexp(1.0f, e - 127);
        if (!(dequantize(origin, cell, 255) >= top))
            return unsupported("bvh flatten: a node spans " + std::to_string(top - origin) +
                               " units, beyond what its 8-bit grid can cover");
        node.origin[a] = origin;
        node.exponents |= uint32_t(e) << (8 * a);
        for (uint32_t k = 0; k < 4; ++k) {
            uint32_t ql = 255, qh = 0; // an empty slot: inverted box
            if (k < count) {
                ql = uint32_t(std::clamp(std::floor((lo[k][a] - origin) / cell), 0.0f, 255.0f));
                while (ql > 0 && dequantize(origin, cell, ql) > lo[k][a])
                    --ql;
                qh = uint32_t(std::clamp(std::ceil((hi[k][a] - origin) / cell), 0.0f, 255.0f));
                while (qh < 255 && dequantize(origin, cell, qh) < hi[k][a])
                    ++qh;
            }
            q[a] |= ql << (8 * k);
            q[3 + a] |= qh << (8 * k);
        }
    }
    node.planesA = {q[0], q[1], q[2], q[3]};
    node.planesB = {q[4], q[5], 0u, 0u};
    for (uint32_t k = 0; k < 4; ++k)
        node.child[k] = k < count ? slots[k].link : gpu::kBvhEmptyChild;
    return node;
}

// The binary nodes that become 4-wide nodes: the root and every inner node at an even
// depth (its parent's children are folded into the 4-wide node above).
std::vector<uint8_t> wideNodes(const Bvh& bvh) {
    std::vector<uint8_t> depth(bvh.nodes.size(), 0), wide(bvh.nodes.size(), 0);
    for (size_t i = 0; i < bvh.nodes.size(); ++i) {
        if (bvh.nodes[i].leaf()) continue;
        wide[i] = (depth[i] & 1u) == 0;
        const uint8_t d = uint8_t(depth[i] + 1);
        depth[i + 1] = d;
        depth[bvh.nodes[i].index] = d;
    }
    return wide;
}

} // namespace

FlatBvhBytes flatBytes(const Bvh& bvh) {
    uint64_t wide = 0;
    if (!bvh.nodes.empty() && !bvh.nodes[0].leaf())
        for (uint8_t w : wideNodes(bvh))
            wide += w;
    const uint64_t triangles = bvh.triangles.size();
    return {std::max<uint64_t>(wide, 1) * sizeof(gpu::BvhNodeGpu), triangles * sizeof(gpu::BvhTriangleGpu)};
}

FlatBvhBytes flatBytes(const FlatBvh& flat) {
    return {flat.nodes.size() * sizeof(gpu::BvhNodeGpu), flat.triangles.size() * sizeof(gpu::BvhTriangleGpu)};
}

Result<FlatBvh> flattenBvh(const Bvh& bvh, std::span<const glm::vec3> positions, std::span<const uint32_t> indices) {
    if (bvh.triangles.size() != indices.size() / 3)
        return badInput("bvh flatten: the tree holds " + std::to_string(bvh.triangles.size()) +
                        " triangles, the index list " + std::to_string(indices.size() / 3));
    FlatBvh f;
    const size_t n = bvh.triangles.size();
    f.triangles.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t t = bvh.triangles[i];
        if (t >= n || std::max({indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]}) >= positions.size())
            return badInput("bvh flatten: triangle " + std::to_string(t) + " is not in the mesh");
        f.triangles[i] = {positions[indices[3 * t]],     t, positions[indices[3 * t + 1]], 0,
                          positions[indices[3 * t + 2]], 0};
    }
    if (bvh.nodes.empty() || bvh.nodes[0].leaf()) {
        Slot root;
        if (!bvh.nodes.empty()) root = {bvh.nodes[0].box, leafLink(bvh.nodes[0].index, bvh.nodes[0].count)};
        auto node = makeNode(&root, bvh.nodes.empty() ? 0u : 1u);
        PENUMBRA_TRY(node);
        f.nodes.push_back(*node);
        return f;
    }
    // 4-wide nodes in depth-first pre-order over the 4-wide tree, so a node's first inner
    // child usually follows it. Each takes its binary node's children, and the children of
    // those that are inner nodes (2 to 4 slots).
    std::vector<uint32_t> order; // binary node of each 4-wide node
    std::vector<uint32_t> pending{0};
    std::vector<uint32_t> gpuIndex(bvh.nodes.size(), UINT32_MAX);
    auto slots = [&](uint32_t i, uint32_t out[4]) {
        uint32_t k = 0;
        for (uint32_t c : {i + 1, bvh.nodes[i].index}) {
            if (bvh.nodes[c].leaf()) {
                out[k++] = c;
            } else {
                out[k++] = c + 1;
                out[k++] = bvh.nodes[c].index;
            }
        }
        return k;
    };
    while (!pending.empty()) {
        const uint32_t i = pending.back();
        pending.pop_back();
        gpuIndex[i] = uint32_t(order.size());
        order.push_back(i);
        uint32_t s[4];
        const uint32_t k = slots(i, s);
        for (uint32_t j = k; j-- > 0;)
            if (!bvh.nodes[s[j]].leaf()) pending.push_back(s[j]);
    }
    f.nodes.resize(order.size());
    for (size_t g = 0; g < order.size(); ++g) {
        uint32_t s[4];
        const uint32_t k = slots(order[g], s);
        Slot children[4];
        for (uint32_t j = 0; j < k; ++j) {
            const BvhNode& c = bvh.nodes[s[j]];
            children[j] = {c.box, c.leaf() ? leafLink(c.index, c.count) : gpuIndex[s[j]]};
        }
        auto node = makeNode(children, k);
        PENUMBRA_TRY(node);
        f.nodes[g] = *node;
    }
    return f;
}

Result<void> checkBindingLimits(const FlatBvhBytes& bytes, uint64_t maxTexelBufferElements, std::string_view device) {
    struct Buffer {
        const char* name;
        uint64_t bytes;
        uint64_t elementSize;
        const char* element;
    };
    const Buffer buffers[] = {
        {"node", bytes.nodes, sizeof(gpu::BvhNodeGpu), "nodes"},
        {"triangle", bytes.triangles, sizeof(gpu::BvhTriangleGpu), "triangles"},
    };
    for (const Buffer& b : buffers) {
        const uint64_t texels = b.bytes / gpu::kBvhTexelBytes;
        if (texels > maxTexelBufferElements)
            return unsupported("BVH " + std::string(b.name) + " buffer needs " + std::to_string(ceilMiB(b.bytes)) +
                               " MiB (" + std::to_string(texels) + " texels) for " +
                               std::to_string(b.bytes / b.elementSize) + " " + b.element + "; " + std::string(device) +
                               " binds at most " + std::to_string(maxTexelBufferElements) + " texels of " +
                               std::to_string(gpu::kBvhTexelBytes) + " bytes (maxTexelBufferElements)");
    }
    return {};
}

} // namespace penumbra::accel
