// The scene's emissive triangles for next event estimation, chosen in proportion to their
// power through an alias table (shared/alias_table.h). A triangle's weight is its world
// area times the luminance of its material's emission (emissiveFactor x emissiveStrength; an
// emissive texture can only lower it, so no emitting triangle gets weight 0). Triangles are
// named by their world index (flattenTriangles' order, the BVH's and the G-buffer's).
#pragma once

#include <cstdint>
#include <vector>

#include "penumbra/scene.h"
#include "scene/world_triangles.h"
#include "shared/alias_table.h"

namespace penumbra::precompute {

struct EmitterList {
    std::vector<uint32_t> triangles;    // world triangle ids of the emitters, ascending
    std::vector<float> areas;           // their world areas, m^2
    std::vector<gpu::AliasEntry> table; // over `triangles`, by power

    bool empty() const { return triangles.empty(); }
    // The probability of choosing world triangle `t` (0 for a triangle that does not emit);
    // per unit area it is this over the triangle's area.
    float selectionProbability(uint32_t t) const;
};

EmitterList buildEmitterList(const Scene& scene, const WorldTriangles& world);

} // namespace penumbra::precompute
