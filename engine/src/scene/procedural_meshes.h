// Triangle meshes generated from a few parameters: UV spheres, grids with shared vertices
// and seeded random triangle soups. World space, metres. Used by the BVH tests and the
// benchmark, which need meshes of any size without files.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace penumbra::scene {

struct TriangleMesh {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices; // 3 per triangle into positions
    uint32_t triangleCount() const { return uint32_t(indices.size() / 3); }
    void append(const TriangleMesh& other); // other's indices are offset past this mesh's vertices
};

// A closed UV sphere: rings x segments quads split in two, with triangle fans at the poles
// (no zero-area triangles). 2 * segments * (rings - 1) triangles; rings >= 2, segments >= 3.
TriangleMesh makeUvSphere(glm::vec3 center, float radius, uint32_t rings, uint32_t segments);

// A grid of nu x nv cells spanning origin + [0,1] * du + [0,1] * dv, each cell two triangles
// sharing a diagonal; neighbouring cells share edges and vertices. If `height` is non-zero,
// vertices are lifted along cross(du, dv) by height * sin(2 pi u) * cos(2 pi v) (a wavy
// terrain). 2 * nu * nv triangles.
TriangleMesh makeGrid(glm::vec3 origin, glm::vec3 du, glm::vec3 dv, uint32_t nu, uint32_t nv, float height = 0.0f);

// `count` independent triangles: centres uniform in [lo, hi], vertices within `size` of the
// centre. Same seed, same soup.
TriangleMesh makeTriangleSoup(uint32_t count, uint64_t seed, glm::vec3 lo, glm::vec3 hi, float size);

} // namespace penumbra::scene
