// The built-in demo scene: a checkered ground plane, four spheres, a low sun.
// Geometry is generated here (UV spheres with analytic normals), so the demo needs no files.
#include <cmath>

#include "penumbra/scene.h"

namespace penumbra {

namespace {

constexpr float kPi = 3.14159265358979f;

Mesh makeSphere(std::string name, glm::vec3 center, float radius, uint32_t material, uint32_t rings = 32,
                uint32_t segments = 64) {
    Mesh m;
    m.name = std::move(name);
    m.material = material;
    for (uint32_t r = 0; r <= rings; ++r) {
        const float phi = kPi * float(r) / float(rings); // polar angle from +Y
        for (uint32_t s = 0; s <= segments; ++s) {
            const float theta = 2.0f * kPi * float(s) / float(segments);
            const glm::vec3 n(std::sin(phi) * std::sin(theta), std::cos(phi), std::sin(phi) * std::cos(theta));
            m.normals.push_back(n);
            m.positions.push_back(center + radius * n);
        }
    }
    const uint32_t stride = segments + 1;
    for (uint32_t r = 0; r < rings; ++r)
        for (uint32_t s = 0; s < segments; ++s) {
            const uint32_t a = r * stride + s, b = a + stride; // b is one ring further down
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return m;
}

Mesh makeGround(float halfSize, uint32_t material) {
    Mesh m;
    m.name = "ground";
    m.material = material;
    for (float z : {-halfSize, halfSize})
        for (float x : {-halfSize, halfSize}) {
            m.positions.push_back({x, 0.0f, z});
            m.normals.push_back({0.0f, 1.0f, 0.0f});
        }
    m.indices = {0, 2, 1, 1, 2, 3}; // counter-clockwise seen from above
    return m;
}

} // namespace

Scene makeDemoScene() {
    Scene s;
    auto material = [](const char* name, glm::vec3 albedo) {
        Material m;
        m.name = name;
        m.baseColorFactor = glm::vec4(albedo, 1.0f);
        return m;
    };
    Material ground = material("ground", {0.75f, 0.75f, 0.72f});
    ground.procedural = Procedural::Checker;
    ground.patternColor = {0.25f, 0.26f, 0.28f};
    ground.patternScale = 0.5f;
    s.materials = {ground, material("red", {0.80f, 0.12f, 0.10f}), material("gold", {0.90f, 0.65f, 0.20f}),
                   material("blue", {0.15f, 0.30f, 0.80f}), material("white", {0.90f, 0.90f, 0.90f})};
    s.meshes.push_back(makeGround(20.0f, 0));
    s.meshes.push_back(makeSphere("red sphere", {0.0f, 1.0f, 0.0f}, 1.0f, 1));
    s.meshes.push_back(makeSphere("gold sphere", {-2.1f, 0.6f, 0.9f}, 0.6f, 2));
    s.meshes.push_back(makeSphere("blue sphere", {2.0f, 0.75f, -0.6f}, 0.75f, 3));
    s.meshes.push_back(makeSphere("white sphere", {1.0f, 0.35f, 1.6f}, 0.35f, 4));
    for (uint32_t i = 0; i < s.meshes.size(); ++i)
        s.instances.push_back({i, glm::mat4(1.0f)});
    Light sun;
    sun.name = "sun";
    sun.direction = glm::normalize(glm::vec3(-0.5f, -0.8f, -0.35f));
    sun.color = {1.0f, 0.95f, 0.88f};
    sun.intensity = 2.6f;
    s.lights.push_back(sun);
    Camera camera;
    camera.name = "demo";
    camera.position = {0.4f, 2.4f, 7.0f};
    camera.target = {0.0f, 0.6f, 0.0f};
    camera.yFov = 0.65f;
    camera.zFar = 200.0f;
    camera.focusDistance = glm::length(camera.target - camera.position);
    s.cameras.push_back(camera);
    return s;
}

} // namespace penumbra
