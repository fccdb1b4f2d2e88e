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

} // namespace penumbra
