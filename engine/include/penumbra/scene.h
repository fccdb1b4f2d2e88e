// Scene: plain CPU data, validated, ready to upload. World space, metres; right-handed,
// +Y up. Later loaders (glTF) fill the same structure; here the built-in demo scene does.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace penumbra {

struct Material {
    std::string name;
    glm::vec3 baseColor{0.8f}; // linear RGB albedo
    uint32_t pattern = 0;      // 0: plain, 1: world-space checker between baseColor and patternColor
    glm::vec3 patternColor{0.2f};
    float patternScale = 1.0f; // checker cell size, metres
};

struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions; // world space
    std::vector<glm::vec3> normals;   // world space, unit length
    std::vector<uint32_t> indices;    // triangle list, counter-clockwise front faces
    uint32_t material = 0;
};

struct DirectionalLight {
    glm::vec3 direction{0.0f, -1.0f, 0.0f}; // direction light travels, unit length
    glm::vec3 color{1.0f};                  // linear RGB
    float illuminance = 3.0f;               // irradiance on a surface facing the light
};

// Hemispherical ambient term: radiance from above (sky) and below (ground), blended by normal.y.
struct Ambient {
    glm::vec3 sky{0.30f, 0.40f, 0.55f};
    glm::vec3 ground{0.10f, 0.09f, 0.08f};
};

struct Camera {
    glm::vec3 position{0.0f, 1.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float yFov = 0.8f; // vertical field of view, radians
    float zNear = 0.05f;
    float zFar = 200.0f;
};

struct Scene {
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    DirectionalLight sun;
    Ambient ambient;
    Camera camera;
    glm::vec3 background{0.55f, 0.65f, 0.80f}; // radiance where no geometry is hit
};

// The built-in scene: a checkered ground plane and four spheres under a sun.
Scene makeDemoScene();

} // namespace penumbra
