// The BVH in the layout the GPU walks (shaders/shared/bvh.h): 4-wide inner nodes only, the
// binary tree with every odd level folded into its parent, each with up to four children's
// boxes and links (112 bytes), then the triangles in leaf order, each its three corners
// and original number (48 bytes). One buffer per array, each read through a texel-buffer
// view of at most maxTexelBufferElements 16-byte texels.
#pragma once

#include <string_view>

#include "accel/bvh.h"

namespace penumbra::accel {

struct FlatBvh {
    std::vector<gpu::BvhNodeGpu> nodes;         // nodes[0] is the root; never empty
    std::vector<gpu::BvhTriangleGpu> triangles; // leaf order
};

// Bytes of each GPU buffer, so a device's limits can be checked before anything is built.
struct FlatBvhBytes {
    uint64_t nodes = 0;
    uint64_t triangles = 0;
    uint64_t total() const { return nodes + triangles; }
};
FlatBvhBytes flatBytes(const Bvh& bvh);
FlatBvhBytes flatBytes(const FlatBvh& flat);

// Child boxes grow by kBoxPadding times their largest extent (and one ulp) on every side:
// the watertight test's rounding error scales with the vertices' distance from the ray
// origin, and the traversal's box test must never reject a ray that test would hit. For
// distant origins the traversal also widens each box's far distance (lib/bvh.glsl).
inline constexpr float kBoxPadding = 1.0f / 1048576.0f; // 2^-20

// `positions` and `indices` must be those the tree was built from. A tree without triangles
// becomes one root with four empty children; a single leaf becomes a root with the leaf in
// slot 0 and three empty slots.
Result<FlatBvh> flattenBvh(const Bvh& bvh, std::span<const glm::vec3> positions, std::span<const uint32_t> indices);

// Unsupported when a buffer would exceed the largest texel buffer the device binds:
// "BVH triangle buffer needs 2304 MiB (150994944 texels) for 50331648 triangles; llvmpipe
// (...) binds at most 134217728 texels of 16 bytes (maxTexelBufferElements)".
Result<void> checkBindingLimits(const FlatBvhBytes& bytes, uint64_t maxTexelBufferElements, std::string_view device);

} // namespace penumbra::accel
