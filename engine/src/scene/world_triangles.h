// Every instance's triangles in world space, one position list and one index list: the
// input of the BVH build. A mirroring instance's triangles keep their front face by
// reversing their winding, as the raster pass does.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "penumbra/scene.h"

namespace penumbra {

struct WorldTriangles {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices; // 3 per triangle
};

WorldTriangles flattenTriangles(const Scene& scene);

// A transform with negative determinant mirrors: its triangles need the winding reversed.
bool mirrors(const glm::mat4& worldFromLocal);
// Appends `mesh`'s triangles with indices offset by `base`, reversed when `mirrored`.
void appendInstanceIndices(const Mesh& mesh, bool mirrored, uint32_t base, std::vector<uint32_t>& out);

} // namespace penumbra
