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

gpu::BvhNodeGpu emptyNode() {
    const glm::vec4 lo(3.4e38f), hi(-3.4e38f);
    return {lo, hi, lo, hi, lo, hi, glm::uvec4(gpu::kBvhEmptyChild)};
}

void setChild(gpu::BvhNodeGpu& node, uint32_t k, const Aabb& box, uint32_t link) {
    glm::vec3 lo, hi;
    childBox(box, lo, hi);
    node.loX[k] = lo.x;
    node.loY[k] = lo.y;
    node.loZ[k] = lo.z;
    node.hiX[k] = hi.x;
    node.hiY[k] = hi.y;
    node.hiZ[k] = hi.z;
    node.child[k] = link;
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
        f.nodes.push_back(emptyNode());
        if (!bvh.nodes.empty())
            setChild(f.nodes[0], 0, bvh.nodes[0].box, leafLink(bvh.nodes[0].index, bvh.nodes[0].count));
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
        gpu::BvhNodeGpu& node = f.nodes[g];
        node = emptyNode();
        uint32_t s[4];
        const uint32_t k = slots(order[g], s);
        for (uint32_t j = 0; j < k; ++j) {
            const BvhNode& c = bvh.nodes[s[j]];
            setChild(node, j, c.box, c.leaf() ? leafLink(c.index, c.count) : gpuIndex[s[j]]);
        }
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
