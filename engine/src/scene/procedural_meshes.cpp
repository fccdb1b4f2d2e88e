// Procedural triangle meshes (see procedural_meshes.h).
#include "scene/procedural_meshes.h"

#include <cmath>

#include "core/random.h"

namespace penumbra::scene {

namespace {
constexpr float kPi = 3.14159265358979f;
}

void TriangleMesh::append(const TriangleMesh& other) {
    const auto base = uint32_t(positions.size());
    positions.insert(positions.end(), other.positions.begin(), other.positions.end());
    for (uint32_t i : other.indices)
        indices.push_back(base + i);
}

TriangleMesh makeUvSphere(glm::vec3 center, float radius, uint32_t rings, uint32_t segments) {
    TriangleMesh m;
    m.positions.push_back(center + glm::vec3(0.0f, radius, 0.0f)); // north pole: vertex 0
    for (uint32_t r = 1; r < rings; ++r) {
        const float phi = kPi * float(r) / float(rings); // polar angle from +Y
        for (uint32_t s = 0; s < segments; ++s) {
            const float theta = 2.0f * kPi * float(s) / float(segments);
            m.positions.push_back(center + radius * glm::vec3(std::sin(phi) * std::sin(theta), std::cos(phi),
                                                              std::sin(phi) * std::cos(theta)));
        }
    }
    const auto south = uint32_t(m.positions.size());
    m.positions.push_back(center - glm::vec3(0.0f, radius, 0.0f));
    auto at = [&](uint32_t ring, uint32_t s) { return 1 + (ring - 1) * segments + s % segments; }; // ring 1..rings-1
    for (uint32_t s = 0; s < segments; ++s) {
        m.indices.insert(m.indices.end(), {0, at(1, s), at(1, s + 1)});
        m.indices.insert(m.indices.end(), {south, at(rings - 1, s + 1), at(rings - 1, s)});
        for (uint32_t r = 1; r + 1 < rings; ++r) {
            const uint32_t a = at(r, s), b = at(r + 1, s), c = at(r, s + 1), d = at(r + 1, s + 1);
            m.indices.insert(m.indices.end(), {a, b, c, c, b, d});
        }
    }
    return m;
}

TriangleMesh makeGrid(glm::vec3 origin, glm::vec3 du, glm::vec3 dv, uint32_t nu, uint32_t nv, float height) {
    TriangleMesh m;
    const glm::vec3 up = height != 0.0f ? glm::normalize(glm::cross(du, dv)) : glm::vec3(0.0f);
    for (uint32_t j = 0; j <= nv; ++j)
        for (uint32_t i = 0; i <= nu; ++i) {
            const float u = float(i) / float(nu), v = float(j) / float(nv);
            const float lift = height * std::sin(2.0f * kPi * u) * std::cos(2.0f * kPi * v);
            m.positions.push_back(origin + u * du + v * dv + lift * up);
        }
    const uint32_t stride = nu + 1;
    for (uint32_t j = 0; j < nv; ++j)
        for (uint32_t i = 0; i < nu; ++i) {
            const uint32_t a = j * stride + i, b = a + 1, c = a + stride, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

TriangleMesh makeTriangleSoup(uint32_t count, uint64_t seed, glm::vec3 lo, glm::vec3 hi, float size) {
    TriangleMesh m;
    uint64_t state = seed;
    auto uniform = [&] { return uniformFloat(state = splitMix64(state)); };
    auto unit3 = [&] { return glm::vec3(uniform(), uniform(), uniform()); };
    for (uint32_t t = 0; t < count; ++t) {
        const glm::vec3 c = lo + unit3() * (hi - lo);
        for (int k = 0; k < 3; ++k) {
            m.indices.push_back(uint32_t(m.positions.size()));
            m.positions.push_back(c + (unit3() * 2.0f - 1.0f) * size);
        }
    }
    return m;
}

} // namespace penumbra::scene
