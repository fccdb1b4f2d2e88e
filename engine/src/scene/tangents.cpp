// Generated shading frames for meshes that lack them: area-weighted vertex normals, and
// MikkTSpace tangents (mikktspace.cpp) in glTF's UV convention, with vertices split where
// their corners' tangents differ.
#include "scene/tangents.h"

#include <cmath>
#include <cstring>
#include <unordered_map>

#include "scene/mikktspace.h"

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

// MikkTSpace's tangent where it is a unit vector perpendicular to n (it is, up to
// rounding, wherever a triangle gave the corner a direction). Otherwise (its default
// (1, 0, 0) at corners no triangle reaches, zero where directions cancel, NaN from
// non-finite input) the part of it perpendicular to n, or any perpendicular.
glm::vec3 usable(const glm::vec3& t, const glm::vec3& n) {
    const float len = glm::length(t);
    if (std::abs(len - 1.0f) < 1e-3f && std::abs(glm::dot(t, n)) < 1e-3f) return t; // false for NaN
    const glm::vec3 p = t - n * glm::dot(n, t);
    const float pl = glm::length(p);
    return (pl > 1e-6f && std::isfinite(pl)) ? p / pl : perpendicular(n);
}

struct CopyKey {
    uint32_t vertex;
    glm::vec4 tangent;
    bool operator==(const CopyKey& o) const { return vertex == o.vertex && tangent == o.tangent; }
};
struct CopyHash {
    size_t operator()(const CopyKey& k) const {
        uint32_t w[4];
        std::memcpy(w, &k.tangent, 16);
        size_t h = k.vertex;
        for (uint32_t x : w)
            h = h * 0x9E3779B97F4A7C15ull + x;
        return h;
    }
};

template <typename T> void appendCopies(std::vector<T>& values, const std::vector<uint32_t>& source) {
    if (values.empty()) return;
    values.reserve(values.size() + source.size()); // so values[v] stays valid while appending
    for (uint32_t v : source)
        values.push_back(values[v]);
}

// One vertex per distinct tangent among a vertex's corners: the first keeps the vertex,
// each other gets a copy of all its attributes (every per-vertex array of Mesh).
void splitVertices(Mesh& mesh, const std::vector<glm::vec4>& corner) {
    const size_t n = mesh.positions.size();
    std::vector<bool> seen(n, false);
    mesh.tangents.resize(n);
    std::unordered_map<CopyKey, uint32_t, CopyHash> copies;
    std::vector<uint32_t> source; // the vertex each copy was made from
    std::vector<glm::vec4> copyTangents;
    for (size_t c = 0; c < corner.size(); ++c) {
        const uint32_t v = mesh.indices[c];
        if (!seen[v]) {
            seen[v] = true;
            mesh.tangents[v] = corner[c];
        } else if (mesh.tangents[v] != corner[c]) { // float ==: -0 and 0 are one tangent
            const auto [it, added] = copies.try_emplace({v, corner[c] + glm::vec4(0.0f)}, uint32_t(n + source.size()));
            if (added) {
                source.push_back(v);
                copyTangents.push_back(corner[c]);
            }
            mesh.indices[c] = it->second;
        }
    }
    for (size_t v = 0; v < n; ++v) // unused vertices: any valid frame
        if (!seen[v]) mesh.tangents[v] = glm::vec4(perpendicular(mesh.normals[v]), 1.0f);
    appendCopies(mesh.positions, source);
    appendCopies(mesh.normals, source);
    appendCopies(mesh.uv0, source);
    appendCopies(mesh.uv1, source);
    appendCopies(mesh.colors, source);
    mesh.tangents.insert(mesh.tangents.end(), copyTangents.begin(), copyTangents.end());
}

} // namespace

void generateTangents(Mesh& mesh, uint32_t texCoord) {
    // glTF's UV origin is the image's top left (v down, glTF 3.9.3: the normal map's +Y is
    // up in the image). MikkTSpace works with v up: so it gets (u, 1 - v) and its w is
    // kept. (Running it on the raw UVs and negating w gives the same tangents, except w at
    // corners no triangle gives a direction to, MikkTSpace's default: -1 here, +1 there.)
    const std::vector<glm::vec2>& uv = texCoord == 1 ? mesh.uv1 : mesh.uv0;
    std::vector<glm::vec2> vUp(uv.size());
    for (size_t i = 0; i < uv.size(); ++i)
        vUp[i] = glm::vec2(uv[i].x, 1.0f - uv[i].y);
    std::vector<glm::vec4> corner = mikktspace::cornerTangents(mesh.positions, mesh.normals, vUp, mesh.indices);
    for (size_t c = 0; c < corner.size(); ++c)
        corner[c] = glm::vec4(usable(glm::vec3(corner[c]), mesh.normals[mesh.indices[c]]), corner[c].w);
    splitVertices(mesh, corner);
}

} // namespace penumbra::gltf
