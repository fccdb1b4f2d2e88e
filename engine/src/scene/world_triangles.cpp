// World-space triangle soup from instances (see world_triangles.h).
#include "scene/world_triangles.h"

namespace penumbra {

WorldTriangles flattenTriangles(const Scene& scene) {
    WorldTriangles w;
    size_t vertices = 0, indices = 0;
    for (const Instance& inst : scene.instances) {
        vertices += scene.meshes[inst.mesh].positions.size();
        indices += scene.meshes[inst.mesh].indices.size();
    }
    w.positions.reserve(vertices);
    w.indices.reserve(indices);
    for (const Instance& inst : scene.instances) {
        const Mesh& m = scene.meshes[inst.mesh];
        const bool mirrored = glm::determinant(glm::mat3(inst.worldFromLocal)) < 0.0f;
        const uint32_t base = uint32_t(w.positions.size());
        for (const glm::vec3& p : m.positions)
            w.positions.push_back(glm::vec3(inst.worldFromLocal * glm::vec4(p, 1.0f)));
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            w.indices.push_back(base + m.indices[t]);
            w.indices.push_back(base + m.indices[mirrored ? t + 2 : t + 1]);
            w.indices.push_back(base + m.indices[mirrored ? t + 1 : t + 2]);
        }
    }
    return w;
}

} // namespace penumbra
