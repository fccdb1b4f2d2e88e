// Emissive triangles by power (see emitters.h).
#include "precompute/emitters.h"

#include <algorithm>

#include "precompute/alias_table.h"

namespace penumbra::precompute {

EmitterList buildEmitterList(const Scene& scene, const WorldTriangles& world) {
    EmitterList list;
    std::vector<double> power;
    uint32_t triangle = 0;
    for (const Instance& inst : scene.instances) {
        const Mesh& mesh = scene.meshes[inst.mesh];
        const uint32_t count = uint32_t(mesh.indices.size() / 3);
        const Material& m = scene.materials[mesh.material];
        const glm::vec3 e = m.emissiveFactor * m.emissiveStrength;
        const double luminance = 0.2126 * e.x + 0.7152 * e.y + 0.0722 * e.z;
        if (luminance > 0.0)
            for (uint32_t t = triangle; t < triangle + count; ++t) {
                const glm::vec3 a = world.positions[world.indices[3 * t]];
                const glm::vec3 b = world.positions[world.indices[3 * t + 1]];
                const glm::vec3 c = world.positions[world.indices[3 * t + 2]];
                const double area = 0.5 * double(glm::length(glm::cross(b - a, c - a)));
                if (!(area > 0.0)) continue; // degenerate: it cannot be hit or sampled
                list.triangles.push_back(t);
                list.areas.push_back(float(area));
                power.push_back(luminance * area);
            }
        triangle += count;
    }
    if (!power.empty()) {
        list.table = buildAliasTable(power);
        realiseAliasPdfs(list.table); // the pdf the shaders divide by is what their uniforms pick
    }
    return list;
}

float EmitterList::selectionProbability(uint32_t t) const {
    const auto it = std::lower_bound(triangles.begin(), triangles.end(), t);
    return it != triangles.end() && *it == t ? table[size_t(it - triangles.begin())].pdf : 0.0f;
}

} // namespace penumbra::precompute
