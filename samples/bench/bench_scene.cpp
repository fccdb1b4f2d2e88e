// The benchmark's scene and rays (see bench_scene.h).
#include "bench_scene.h"

#include <cmath>

#include "core/random.h"

namespace penumbra::bench {

namespace {
constexpr float kPi = 3.14159265358979f;
constexpr float kInf = 3.4e38f;
} // namespace

scene::TriangleMesh makeBenchMesh(uint32_t triangles) {
    // Terrain: a 40 m square of 2 n^2 triangles with 0.8 m waves.
    const auto n = uint32_t(std::sqrt(double(triangles) / 4.0));
    scene::TriangleMesh m = scene::makeGrid({-20.0f, 0.0f, -20.0f}, {40.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 40.0f},
                                            std::max(n, 1u), std::max(n, 1u), 0.8f);
    // 16 spheres of 2 s (s / 2 - 1) triangles each, radius 1 to 2.5 m, on a 4 x 4 grid.
    const auto s = uint32_t(std::sqrt(double(triangles) * 0.4 / 16.0));
    for (uint32_t i = 0; i < 16 && s >= 8; ++i) {
        const float r = 1.0f + 0.1f * float(i);
        const glm::vec3 c(-12.0f + 8.0f * float(i % 4), 1.0f + r, -12.0f + 8.0f * float(i / 4));
        m.append(scene::makeUvSphere(c, r, s / 2, s));
    }
    if (m.triangleCount() < triangles) // the rest: leaves in the air, 5 to 10 cm
        m.append(scene::makeTriangleSoup(triangles - m.triangleCount(), 17, {-20.0f, 0.5f, -20.0f},
                                         {20.0f, 6.0f, 20.0f}, 0.08f));
    return m;
}

std::vector<gpu::BvhRayGpu> primaryRays(uint32_t width, uint32_t height) {
    const glm::vec3 eye(0.0f, 9.0f, 26.0f), target(0.0f, 0.0f, 0.0f);
    const glm::vec3 forward = glm::normalize(target - eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0.0f, 1.0f, 0.0f)));
    const glm::vec3 up = glm::cross(right, forward);
    const float tanHalf = std::tan(0.5f * 55.0f * kPi / 180.0f), aspect = float(width) / float(height);
    std::vector<gpu::BvhRayGpu> rays;
    rays.reserve(size_t(width) * height);
    for (uint32_t ty = 0; ty < height; ty += 8)
        for (uint32_t tx = 0; tx < width; tx += 8)
            for (uint32_t i = 0; i < 64; ++i) {
                // Morton order inside the tile: each run of 8 (one SIMD packet) is a 4x2 block.
                const uint32_t x = tx + ((i & 1u) | ((i >> 1) & 2u) | ((i >> 2) & 4u));
                const uint32_t y = ty + (((i >> 1) & 1u) | ((i >> 2) & 2u) | ((i >> 3) & 4u));
                if (x >= width || y >= height) continue;
                {
                    const float u = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * tanHalf * aspect;
                    const float v = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * tanHalf;
                    rays.push_back({eye, 0.0f, glm::normalize(forward + u * right + v * up), kInf});
                }
            }
    return rays;
}

std::vector<gpu::BvhRayGpu> bounceRays(const scene::TriangleMesh& mesh, const std::vector<gpu::BvhRayGpu>& primary,
                                       const std::vector<gpu::BvhHitGpu>& hits, uint64_t seed) {
    std::vector<gpu::BvhRayGpu> rays;
    uint64_t state = seed;
    auto uniform = [&] { return uniformFloat(state = splitMix64(state)); };
    for (size_t i = 0; i < primary.size(); ++i) {
        if (hits[i].triangle == gpu::kBvhNoHit) continue;
        const uint32_t* idx = &mesh.indices[3 * size_t(hits[i].triangle)];
        const glm::vec3 p0 = mesh.positions[idx[0]], p1 = mesh.positions[idx[1]], p2 = mesh.positions[idx[2]];
        glm::vec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
        if (glm::dot(n, primary[i].direction) > 0.0f) n = -n;
        // Cosine-weighted direction (Malley): a uniform disc point lifted onto the hemisphere.
        const float r = std::sqrt(uniform()), phi = 2.0f * kPi * uniform();
        const glm::vec3 t = glm::normalize(std::abs(n.x) > 0.5f ? glm::cross(n, glm::vec3(0, 1, 0))
                                                                : glm::cross(n, glm::vec3(1, 0, 0)));
        const glm::vec3 b = glm::cross(n, t);
        const glm::vec3 d = r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0f, 1.0f - r * r)) * n;
        const glm::vec3 hit = p0 + hits[i].barycentrics.x * (p1 - p0) + hits[i].barycentrics.y * (p2 - p0);
        rays.push_back({hit, 1e-3f, d, kInf}); // tMin: 1 mm, above the hit point's rounding
    }
    return rays;
}

} // namespace penumbra::bench
