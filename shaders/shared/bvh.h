// The BVH as the GPU walks it (built by engine/src/accel, walked by shaders/lib/bvh.glsl).
// Only inner nodes are stored, 4-wide: each holds up to four children's boxes (quantised)
// and links (the binary SAH tree with every second level folded into its parent), so a
// visit is one node read and a ray visits about half as many nodes as in the binary tree. Triangles are
// stored in traversal order, leaf by leaf: three vertex positions (what the watertight test
// reads) and the original triangle number, 48 bytes.
// Both arrays are read through uniform texel buffers of R32G32B32A32_UINT texels (a node is
// kBvhNodeTexels texels, a triangle kBvhTriangleTexels), not as storage buffers: lavapipe
// (Mesa 22.3) loads a storage buffer one lane and one 32-bit component at a time, each with
// its own bounds check and branch, while a texel fetch is one 16-byte load per lane. The
// bench measured 1.5x the rays per second for the same tree; any Vulkan device supports
// these texel buffers (the format's uniform-texel-buffer support is required).
#ifndef PENUMBRA_SHARED_BVH_H
#define PENUMBRA_SHARED_BVH_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// The builder never makes a leaf deeper than kBvhMaxDepth edges below the binary root, so
// the 4-wide node at level k stands for a binary node at depth 2k and inner 4-wide nodes
// lie at levels 0..kBvhMaxDepth/2 - 1. The traversal pushes at most three entries per node
// visited and holds at most 3k entries while at level k, so its stack (kBvhStackSize
// entries) cannot overflow; it still checks, and reports kBvhFlagStackOverflow instead of
// dropping work silently.
const uint kBvhMaxDepth = 48;
const uint kBvhWidth = 4;
const uint kBvhStackSize = (kBvhWidth - 1u) * (kBvhMaxDepth / 2u); // 72

// A child link: an inner node's index, or (kBvhLeafBit set) a leaf: `count` (3 bits,
// 0 = an empty child) triangles from `first` (28 bits) in the triangle planes.
const uint kBvhLeafBit = 0x80000000u;
const uint kBvhCountShift = 28;
const uint kBvhFirstMask = 0x0FFFFFFFu;
const uint kBvhMaxLeafSize = 7;
const uint kBvhMaxTriangles = 0x10000000u; // 2^28: `first` must fit its 28 bits
const uint kBvhEmptyChild = kBvhLeafBit;   // a leaf of no triangles

const uint kBvhNoHit = 0xFFFFFFFFu;    // BvhHitGpu::triangle of a miss
const uint kBvhFlagStackOverflow = 1u; // BvhHitGpu::flags: a push found the stack full

// Uniform-texel-buffer bindings of the BVH, relative to the first one the including shader
// picks (PENUMBRA_BVH_BINDING in lib/bvh.glsl): set 0, these offsets.
const uint kBvhBindNodes = 0;     // BvhNodeGpu[] as kBvhNodeTexels texels each
const uint kBvhBindTriangles = 1; // BvhTriangleGpu[] as kBvhTriangleTexels texels each, traversal order
const uint kBvhBindingCount = 2;
const uint kBvhTexelBytes = 16; // R32G32B32A32_UINT
const uint kBvhNodeTexels = 4;
const uint kBvhTriangleTexels = 3;

// An inner node: up to four children's boxes and links in 64 bytes (4 texels, one cache
// line). The boxes are quantised to 8 bits per plane on a grid over the node (as in Ylitie,
// Karras, Laine 2017, "Efficient incoherent ray traversal on GPUs through compressed wide
// BVHs"): on axis a, plane value q stands for origin[a] + q * 2^(e_a - 127), computed in
// float. The product is exact (8 bits times a power of two), so the sum is rounded once and
// alike on every device and on the CPU, and the builder checks that each dequantised box
// contains its child's box: the traversal stays conservative. Traversal is bound by node
// fetches (cache misses); 64 bytes instead of 112 measured 1.2-1.4x the rays per second on
// lavapipe at 1M triangles. An unused slot has link kBvhEmptyChild and an inverted box.
struct BvhNodeGpu {
    vec3 origin;    // grid origin: the lower corner of the union of the child boxes
    uint exponents; // byte a (axis x, y, z): biased exponent e_a of the grid's cell size
    uvec4 planesA;  // byte k of x, y, z, w: child k's quantised loX, loY, loZ, hiX
    uvec4 planesB;  // byte k of x, y: child k's quantised hiY, hiZ; z and w are 0
    uvec4 child;    // child k's link
};
PENUMBRA_GPU_SIZE(BvhNodeGpu, 64);
PENUMBRA_GPU_OFFSET(BvhNodeGpu, origin, 0); // texel k of a node is bytes 16k..16k+15
PENUMBRA_GPU_OFFSET(BvhNodeGpu, exponents, 12);
PENUMBRA_GPU_OFFSET(BvhNodeGpu, planesA, 16);
PENUMBRA_GPU_OFFSET(BvhNodeGpu, planesB, 32);
PENUMBRA_GPU_OFFSET(BvhNodeGpu, child, 48);

// A node's four child boxes, one vec4 per plane (component k: child k).
struct BvhChildBoxes {
    vec4 loX;
    vec4 hiX;
    vec4 loY;
    vec4 hiY;
    vec4 loZ;
    vec4 hiZ;
};

// The grid's cell size on `axis`: 2^(e - 127), e in 1..254.
PENUMBRA_FN float bvhCellSize(uint exponents, uint axis) {
    return uintBitsToFloat(((exponents >> (8u * axis)) & 255u) << 23u);
}

// The four plane values packed in `bytes` (byte k: child k) on a grid axis.
PENUMBRA_FN vec4 bvhDequantize(uint bytes, float origin, float cell) {
    uvec4 q = (uvec4(bytes) >> uvec4(0u, 8u, 16u, 24u)) & uvec4(255u);
    return vec4(origin) + vec4(q) * cell;
}

PENUMBRA_FN BvhChildBoxes bvhChildBoxes(BvhNodeGpu n) {
    float cx = bvhCellSize(n.exponents, 0u), cy = bvhCellSize(n.exponents, 1u), cz = bvhCellSize(n.exponents, 2u);
    BvhChildBoxes b;
    b.loX = bvhDequantize(n.planesA.x, n.origin.x, cx);
    b.hiX = bvhDequantize(n.planesA.w, n.origin.x, cx);
    b.loY = bvhDequantize(n.planesA.y, n.origin.y, cy);
    b.hiY = bvhDequantize(n.planesB.x, n.origin.y, cy);
    b.loZ = bvhDequantize(n.planesA.z, n.origin.z, cz);
    b.hiZ = bvhDequantize(n.planesB.y, n.origin.z, cz);
    return b;
}

// A triangle in traversal order: its corners and its original number (index-list position
// / 3). 48 bytes: texel 0 is (v0, id), texels 1 and 2 are (v1, 0) and (v2, 0).
struct BvhTriangleGpu {
    vec3 v0;
    uint id;
    vec3 v1;
    uint pad1;
    vec3 v2;
    uint pad2;
};
PENUMBRA_GPU_SIZE(BvhTriangleGpu, 48);
PENUMBRA_GPU_OFFSET(BvhTriangleGpu, v0, 0);
PENUMBRA_GPU_OFFSET(BvhTriangleGpu, id, 12);
PENUMBRA_GPU_OFFSET(BvhTriangleGpu, v1, 16);
PENUMBRA_GPU_OFFSET(BvhTriangleGpu, v2, 32);

// A ray: points origin + t * direction for tMin < t < tMax. 32 bytes.
struct BvhRayGpu {
    vec3 origin; // world space
    float tMin;
    vec3 direction; // any length but zero; t is in units of its length
    float tMax;
};
PENUMBRA_GPU_SIZE(BvhRayGpu, 32);

// What a trace returns. 20 bytes.
struct BvhHitGpu {
    uint triangle;     // original triangle number, or kBvhNoHit
    float t;           // hit distance along the ray, in direction lengths
    vec2 barycentrics; // weights of the triangle's second and third vertex
    uint flags;        // kBvhFlag* bits
};
PENUMBRA_GPU_SIZE(BvhHitGpu, 20);

PENUMBRA_GPU_END
#endif
