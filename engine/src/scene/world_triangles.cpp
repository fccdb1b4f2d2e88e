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
        const uint32_t base = uint32_t(w.positions.size());
        for (const glm::vec3& p : m.positions)
            w.positions.push_back(glm::vec3(inst.worldFromLocal * glm::vec4(p, 1.0f)));
        appendInstanceIndices(m, mirrors(inst.worldFromLocal), base, w.indices);
    }
    return w;
}

bool mirrors(const glm::mat4& worldFromLocal) {
    return glm::determinant(glm::mat3(worldFromLocal)) < 0.0f;
}

void appendInstanceIndices(const Mesh& mesh, bool mirrored, uint32_t base, std::vector<uint32_t>& out) {
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        out.push_back(base + mesh.indices[t]);
        out.push_back(base + mesh.indices[mirrored ? t + 2 : t + 1]);
        out.push_back(base + mesh.indices[mirrored ? t + 1 : t + 2]);
    }
}

} // namespace penumbra
