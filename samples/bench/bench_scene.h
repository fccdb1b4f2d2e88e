// The benchmark's scene and rays: a wavy terrain with spheres and a scatter of small
// triangles, sized to any triangle count; primary rays from a pinhole camera in 8x8 pixel
// tiles (coherent), and cosine-distributed bounces from their hits (incoherent).
#pragma once

#include <vector>

#include "scene/procedural_meshes.h"
#include "shared/bvh.h"

namespace penumbra::bench {

// About `triangles` triangles (exactly, give or take 0.1%): half terrain, 40% in 16
// spheres, the rest small triangles scattered above the terrain. World space, metres.
scene::TriangleMesh makeBenchMesh(uint32_t triangles);

// width x height primary rays, ordered tile by tile (8x8 pixels: one workgroup of the
// trace kernel) and in Morton order inside a tile, so the 8 lanes of a lavapipe SIMD
// packet trace a 4x2 block of neighbouring pixels.
std::vector<gpu::BvhRayGpu> primaryRays(uint32_t width, uint32_t height);

// One diffuse bounce per primary hit: from the hit point, cosine-distributed about the
// geometric normal on the side the ray came from. Deterministic for a given seed.
std::vector<gpu::BvhRayGpu> bounceRays(const scene::TriangleMesh& mesh, const std::vector<gpu::BvhRayGpu>& primary,
                                       const std::vector<gpu::BvhHitGpu>& hits, uint64_t seed);

} // namespace penumbra::bench
