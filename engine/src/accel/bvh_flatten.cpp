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

} // namespace

FlatBvhBytes flatBytes(const Bvh& bvh) {
    const uint64_t inner = bvh.stats.nodeCount - bvh.stats.leafCount;
    const uint64_t triangles = bvh.triangles.size();
    return {std::max<uint64_t>(inner, 1) * sizeof(gpu::BvhNodeGpu), triangles * sizeof(glm::vec3),
            triangles * sizeof(uint32_t)};
}

FlatBvhBytes flatBytes(const FlatBvh& flat) {
    return {flat.nodes.size() * sizeof(gpu::BvhNodeGpu), flat.vertex0.size() * sizeof(glm::vec3),
            flat.triangleIds.size() * sizeof(uint32_t)};
}

Result<FlatBvh> flattenBvh(const Bvh& bvh, std::span<const glm::vec3> positions, std::span<const uint32_t> indices) {
    if (bvh.triangles.size() != indices.size() / 3)
        return badInput("bvh flatten: the tree holds " + std::to_string(bvh.triangles.size()) +
                        " triangles, the index list " + std::to_string(indices.size() / 3));
    FlatBvh f;
    const size_t n = bvh.triangles.size();
    f.vertex0.resize(n);
    f.vertex1.resize(n);
    f.vertex2.resize(n);
    f.triangleIds = bvh.triangles;
    for (size_t i = 0; i < n; ++i) {
        const uint32_t t = bvh.triangles[i];
        if (t >= n || std::max({indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]}) >= positions.size())
            return badInput("bvh flatten: triangle " + std::to_string(t) + " is not in the mesh");
        f.vertex0[i] = positions[indices[3 * t]];
        f.vertex1[i] = positions[indices[3 * t + 1]];
        f.vertex2[i] = positions[indices[3 * t + 2]];
    }
    const gpu::BvhNodeGpu emptyRoot{{}, {}, {}, {}, gpu::kBvhEmptyChild, gpu::kBvhEmptyChild};
    if (bvh.nodes.empty() || bvh.nodes[0].leaf()) {
        f.nodes.push_back(emptyRoot);
        if (!bvh.nodes.empty()) {
            childBox(bvh.nodes[0].box, f.nodes[0].lo0, f.nodes[0].hi0);
            f.nodes[0].child0 = leafLink(bvh.nodes[0].index, bvh.nodes[0].count);
        }
        return f;
    }
    // Inner nodes keep their depth-first order; gpuIndex maps a CPU node to its GPU node.
    std::vector<uint32_t> gpuIndex(bvh.nodes.size(), UINT32_MAX);
    uint32_t inner = 0;
    for (size_t i = 0; i < bvh.nodes.size(); ++i)
        if (!bvh.nodes[i].leaf()) gpuIndex[i] = inner++;
    f.nodes.resize(inner);
    for (size_t i = 0; i < bvh.nodes.size(); ++i) {
        if (bvh.nodes[i].leaf()) continue;
        gpu::BvhNodeGpu& g = f.nodes[gpuIndex[i]];
        const BvhNode& left = bvh.nodes[i + 1];
        const BvhNode& right = bvh.nodes[bvh.nodes[i].index];
        childBox(left.box, g.lo0, g.hi0);
        childBox(right.box, g.lo1, g.hi1);
        g.child0 = left.leaf() ? leafLink(left.index, left.count) : gpuIndex[i + 1];
        g.child1 = right.leaf() ? leafLink(right.index, right.count) : gpuIndex[bvh.nodes[i].index];
    }
    return f;
}

Result<void> checkBindingLimits(const FlatBvhBytes& bytes, uint64_t maxStorageBufferRange, std::string_view device) {
    struct Buffer {
        const char* name;
        uint64_t bytes;
        uint64_t elementSize;
        const char* element;
    };
    const Buffer buffers[] = {
        {"node", bytes.nodes, sizeof(gpu::BvhNodeGpu), "nodes"},
        {"vertex", bytes.vertexPlane, sizeof(glm::vec3), "triangles"},
        {"triangle id", bytes.triangleIds, sizeof(uint32_t), "triangles"},
    };
    for (const Buffer& b : buffers)
        if (b.bytes > maxStorageBufferRange)
            return unsupported("BVH " + std::string(b.name) + " buffer needs " + std::to_string(ceilMiB(b.bytes)) +
                               " MiB for " + std::to_string(b.bytes / b.elementSize) + " " + b.element + "; " +
                               std::string(device) + " binds at most " + std::to_string(maxStorageBufferRange >> 20) +
                               " MiB (maxStorageBufferRange)");
    return {};
}

} // namespace penumbra::accel
