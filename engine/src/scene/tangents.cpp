// Generated shading frames for meshes that lack them: area-weighted vertex normals, and
// per-vertex tangents from UV derivatives (Lengyel's method) with MikkTSpace's handedness
// convention. Not full MikkTSpace: vertices are never split, so a vertex shared by
// mirrored and unmirrored triangles gets one averaged frame.
#include <cmath>

#include "scene/gltf_internal.h"

namespace penumbra::gltf {

void generateNormals(Mesh& mesh) {
    // The cross product of two edges has length 2 x area: summing it weights by area.
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
        const glm::vec3 n = glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
        mesh.normals[a] += n;
        mesh.normals[b] += n;
        mesh.normals[c] += n;
    }
    // normalizeFrames (the caller) makes them unit length; unused vertices get +Z there.
}

namespace {

// Any unit vector perpendicular to n.
glm::vec3 perpendicular(const glm::vec3& n) {
    const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(glm::cross(axis, n));
}

} // namespace

void generateTangents(Mesh& mesh, const std::vector<glm::vec2>& uv) {
    const size_t n = mesh.positions.size();
    std::vector<glm::vec3> tan(n, glm::vec3(0.0f)), bit(n, glm::vec3(0.0f));
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
        const glm::vec3 e1 = mesh.positions[b] - mesh.positions[a], e2 = mesh.positions[c] - mesh.positions[a];
        // glTF's UV origin is the image's top left (v down); MikkTSpace, as glTF exporters
        // apply it, works with v up, so the bitangent follows -v: the normal map's +Y is
        // "up" in the image (glTF 3.9.3). Hence the negated dv.
        const glm::vec2 d1(uv[b].x - uv[a].x, uv[a].y - uv[b].y), d2(uv[c].x - uv[a].x, uv[a].y - uv[c].y);
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(det) < 1e-20f || !std::isfinite(det)) continue; // no UV area: no direction
        // Solve [e1 e2] = [T B] [d1 d2]: T = dP/du, B = dP/dv per unit of UV.
        const glm::vec3 t = (e1 * d2.y - e2 * d1.y) / det, bt = (e2 * d1.x - e1 * d2.x) / det;
        for (uint32_t v : {a, b, c}) {
            tan[v] += t;
            bit[v] += bt;
        }
    }
    mesh.tangents.resize(n);
    for (size_t v = 0; v < n; ++v) {
        const glm::vec3& nrm = mesh.normals[v];
        // Gram-Schmidt: the part of the tangent perpendicular to the normal.
        glm::vec3 t = tan[v] - nrm * glm::dot(nrm, tan[v]);
        const float len = glm::length(t);
        t = (len > 1e-20f && std::isfinite(len)) ? t / len : perpendicular(nrm);
        // Handedness: +1 where (T, B, N) is right-handed, -1 where the UVs are mirrored.
        const float w = glm::dot(glm::cross(nrm, t), bit[v]) < 0.0f ? -1.0f : 1.0f;
        mesh.tangents[v] = glm::vec4(t, w);
    }
}

} // namespace penumbra::gltf
