// The built-in demo scene, built in code (no files): the lecture's five metals
// (docs/techniques.md, section 5.8) with their Schlick k_s at two roughnesses, a dielectric and
// a Lambert object, on a plane with a procedural normal map, under a sun; the camera has a lens
// focused on the middle row.
#include <cmath>

#include "penumbra/materials.h"
#include "penumbra/scene.h"

namespace penumbra {

namespace {

constexpr float kPi = 3.14159265358979f;

Mesh makeSphere(std::string name, uint32_t material, uint32_t rings = 32, uint32_t segments = 64) {
    Mesh m;
    m.name = std::move(name);
    m.material = material;
    for (uint32_t r = 0; r <= rings; ++r) {
        const float phi = kPi * float(r) / float(rings); // polar angle from +Y
        for (uint32_t s = 0; s <= segments; ++s) {
            const float theta = 2.0f * kPi * float(s) / float(segments);
            const glm::vec3 n(std::sin(phi) * std::sin(theta), std::cos(phi), std::sin(phi) * std::cos(theta));
            m.normals.push_back(n);
            m.positions.push_back(n); // unit sphere: instances scale and place it
            m.uv0.push_back({float(s) / float(segments), float(r) / float(rings)});
            m.tangents.push_back({std::cos(theta), 0.0f, -std::sin(theta), 1.0f}); // d(position)/d(theta)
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

// An axis-aligned unit cube [-1, 1]^3 with per-face normals and UVs.
Mesh makeCube(uint32_t material) {
    Mesh m;
    m.name = "cube";
    m.material = material;
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.0f, -1.0f}) {
            glm::vec3 n(0.0f), u(0.0f), v(0.0f);
            n[axis] = sign;
            u[(axis + 1) % 3] = 1.0f;
            v[(axis + 2) % 3] = 1.0f;
            if (sign < 0) u = -u;
            const uint32_t base = uint32_t(m.positions.size());
            for (float b : {-1.0f, 1.0f})
                for (float a : {-1.0f, 1.0f}) {
                    m.positions.push_back(n + a * u + b * v);
                    m.normals.push_back(n);
                    m.uv0.push_back({0.5f + 0.5f * a, 0.5f - 0.5f * b});
                    m.tangents.push_back(glm::vec4(u, 1.0f));
                }
            // (u, v, n) is right-handed: counter-clockwise seen from outside.
            m.indices.insert(m.indices.end(), {base, base + 1, base + 3, base, base + 3, base + 2});
        }
    return m;
}

Mesh makeGround(float halfSize, uint32_t material, float uvRepeat) {
    Mesh m;
    m.name = "ground";
    m.material = material;
    for (float z : {-halfSize, halfSize})
        for (float x : {-halfSize, halfSize}) {
            m.positions.push_back({x, 0.0f, z});
            m.normals.push_back({0.0f, 1.0f, 0.0f});
            m.uv0.push_back({(x / halfSize * 0.5f + 0.5f) * uvRepeat, (z / halfSize * 0.5f + 0.5f) * uvRepeat});
            m.tangents.push_back({1.0f, 0.0f, 0.0f, 1.0f});
        }
    m.indices = {0, 2, 1, 1, 2, 3}; // counter-clockwise seen from above
    return m;
}

// Tangent-space normal map of rounded tiles: flat tile tops, bevelled edges. 256 x 256.
Image tileNormalMap() {
    constexpr uint32_t kSide = 256, kTile = 64;
    constexpr float kBevel = 10.0f; // texels
    Image img{"tile normals", kSide, kSide, std::vector<uint8_t>(size_t(kSide) * kSide * 4)};
    for (uint32_t y = 0; y < kSide; ++y)
        for (uint32_t x = 0; x < kSide; ++x) {
            // Distance to the tile border along each axis, signed slope inside the bevel.
            auto slope = [&](uint32_t c) {
                const float f = float(c % kTile) + 0.5f;
                if (f < kBevel) return -(1.0f - f / kBevel);
                if (f > kTile - kBevel) return 1.0f - (kTile - f) / kBevel;
                return 0.0f;
            };
            const glm::vec3 n = glm::normalize(glm::vec3(-0.8f * slope(x), 0.8f * slope(y), 1.0f));
            uint8_t* p = &img.rgba8[(size_t(y) * kSide + x) * 4];
            for (int c = 0; c < 3; ++c)
                p[c] = uint8_t(std::lround((0.5f * n[c] + 0.5f) * 255.0f));
            p[3] = 255;
        }
    return img;
}

glm::mat4 placed(glm::vec3 position, float scale) {
    glm::mat4 m(scale);
    m[3] = glm::vec4(position, 1.0f);
    return m;
}

Material material(const char* name, glm::vec3 baseColor, float metallic, float roughness) {
    Material m;
    m.name = name;
    m.baseColorFactor = glm::vec4(baseColor, 1.0f);
    m.metallicFactor = metallic;
    m.roughnessFactor = roughness;
    return m;
}

} // namespace

Scene makeDemoScene() {
    Scene s;
    s.samplers = {Sampler{}};
    s.images = {tileNormalMap()};
    s.meshes = {makeSphere("sphere", 0), makeCube(0), makeGround(400.0f, 0, 400.0f)};

    // Two rows of metal spheres: polished in front, rough behind. The metals are the lecture's
    // table (docs/techniques.md, section 5.8).
    const float roughness[] = {0.15f, 0.55f};
    for (int row = 0; row < 2; ++row)
        for (int i = 0; i < 5; ++i) {
            Material metal = metalMaterial(MetalPreset(i), roughness[row]); // the lecture's table, in its order
            metal.name += row ? " rough" : " polished";
            s.materials.push_back(std::move(metal));
            const uint32_t mat = uint32_t(s.materials.size() - 1);
            Mesh sphere = s.meshes[0];
            sphere.material = mat;
            sphere.name = s.materials[mat].name + " sphere";
            s.meshes.push_back(std::move(sphere));
            s.instances.push_back({uint32_t(s.meshes.size() - 1),
                                   placed({-3.0f + 1.5f * float(i), 0.6f, 0.9f - 1.8f * float(row)}, 0.6f)});
        }
    // A dielectric (k_s of about 0.04) and a pure Lambert object (KHR_materials_specular 0).
    s.materials.push_back(material("glossy dielectric", {0.05f, 0.20f, 0.60f}, 0.0f, 0.05f));
    Mesh dielectric = s.meshes[0];
    dielectric.material = uint32_t(s.materials.size() - 1);
    dielectric.name = "dielectric sphere";
    s.meshes.push_back(std::move(dielectric));
    s.instances.push_back({uint32_t(s.meshes.size() - 1), placed({-1.5f, 0.45f, 2.4f}, 0.45f)});
    Material lambert = material("lambert", {0.75f, 0.72f, 0.68f}, 0.0f, 1.0f);
    lambert.specularFactor = 0.0f;
    s.materials.push_back(lambert);
    s.meshes[1].material = uint32_t(s.materials.size() - 1);
    s.instances.push_back({1, placed({1.6f, 0.4f, 2.3f}, 0.4f)});

    // The tiled ground: checker albedo, normal-mapped bevels.
    Material ground = material("tiled ground", {0.70f, 0.70f, 0.68f}, 0.0f, 0.6f);
    ground.procedural = Procedural::Checker;
    ground.patternColor = {0.32f, 0.33f, 0.35f};
    ground.patternScale = 1.0f;
    ground.normalTexture.image = 0;
    ground.normalScale = 1.0f;
    s.materials.push_back(ground);
    s.meshes[2].material = uint32_t(s.materials.size() - 1);
    s.instances.push_back({2, glm::mat4(1.0f)});
    // The prototypes (meshes 0 and 1 without instances of their own, but mesh 1 is the cube)
    // keep material 0 valid: give it the first metal.
    s.meshes[0].material = 0;

    Light sun;
    sun.name = "sun";
    sun.direction = glm::normalize(glm::vec3(-0.45f, -0.75f, -0.5f));
    sun.color = {1.0f, 0.95f, 0.88f};
    sun.intensity = 2.6f;
    s.lights.push_back(sun);
    // The procedural sky, its sun disc where the directional light comes from. The disc is
    // what camera rays see; the light does the direct lighting (a path tracer that also
    // samples the sky's sun must not count it twice).
    s.environment.kind = EnvironmentKind::Sky;
    s.environment.sky.toSun = -sun.direction;
    s.environment.sky.sunColor = sun.color;
    s.environment.sky.sunIrradiance = sun.intensity;
    s.environment.sky.sunIsLight = true; // the directional light is this sun
    s.ambient.sky = 0.5f * (s.environment.sky.zenith + s.environment.sky.horizon);
    s.ambient.ground = s.environment.sky.ground;

    Camera camera;
    camera.name = "demo";
    camera.position = {0.0f, 1.9f, 11.0f};
    camera.target = {0.0f, 0.8f, 0.0f};
    camera.yFov = 0.5f;
    camera.zFar = 1000.0f;
    camera.focusDistance = glm::length(glm::vec3(0.0f, 0.6f, 0.9f) - camera.position); // the polished row
    camera.apertureRadius = 0.06f;
    s.cameras.push_back(camera);
    return s;
}

} // namespace penumbra
