// Scene: plain CPU data, validated, ready to upload. Right-handed, +Y up, metres; glTF's
// units and conventions (radiance-like quantities linear, lights in candela and lux).
// Loaders (glTF) and the built-in demo scene fill the same structure.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "penumbra/camera.h"
#include "penumbra/environment.h"
#include "penumbra/error.h"

namespace penumbra {

// Decoded texels of one image as stored in the file: 8-bit RGBA, top row first. Whether
// they are sRGB-encoded depends on how a material uses them (baseColor and emissive are,
// everything else is linear data), so the image itself carries no colour space.
struct Image {
    std::string name;
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba8;
};

// glTF sampler modes: texture coordinates outside [0, 1], and texel filtering.
enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };
enum class FilterMode { Nearest, Linear };

struct Sampler {
    WrapMode wrapU = WrapMode::Repeat;
    WrapMode wrapV = WrapMode::Repeat;
    FilterMode magFilter = FilterMode::Linear;
    FilterMode minFilter = FilterMode::Linear;
    FilterMode mipFilter = FilterMode::Linear;
    bool mipmaps = true; // false: the glTF minFilter was NEAREST or LINEAR (no mip level selection)
};

// KHR_texture_transform: uv' = T(offset) R(rotation) S(scale) uv.
struct TextureTransform {
    glm::vec2 offset{0.0f};
    float rotation = 0.0f; // radians, counter-clockwise in uv space
    glm::vec2 scale{1.0f};
    glm::mat3 matrix() const;
};

// A material's use of a texture; image < 0 means none.
struct TextureRef {
    int32_t image = -1;
    uint32_t sampler = 0;  // index into Scene::samplers (the loader always provides one)
    uint32_t texCoord = 0; // which UV set: 0 or 1
    TextureTransform transform;
    bool present() const { return image >= 0; }
};

// glTF alphaMode: Blend is rendered as Opaque (no transparency yet), Mask cuts out.
enum class AlphaMode { Opaque, Mask, Blend };

// Penumbra's own procedural patterns, for scenes built in code (the demo).
enum class Procedural : uint32_t { None = 0, Checker = 1 };

// glTF 2.0 metallic-roughness with the extensions Penumbra reads.
struct Material {
    std::string name;
    glm::vec4 baseColorFactor{0.8f, 0.8f, 0.8f, 1.0f}; // linear RGBA
    TextureRef baseColorTexture;                       // sRGB-encoded
    float metallicFactor = 0.0f;
    float roughnessFactor = 1.0f;
    TextureRef metallicRoughnessTexture; // linear: roughness in G, metallic in B
    TextureRef normalTexture;            // linear, tangent space
    float normalScale = 1.0f;
    TextureRef occlusionTexture; // linear, R
    float occlusionStrength = 1.0f;
    glm::vec3 emissiveFactor{0.0f}; // linear
    TextureRef emissiveTexture;     // sRGB-encoded
    float emissiveStrength = 1.0f;  // KHR_materials_emissive_strength
    // KHR_materials_specular: specularFactor 0 leaves a pure Lambert surface.
    float specularFactor = 1.0f;
    glm::vec3 specularColorFactor{1.0f};
    TextureRef specularTexture;      // linear, A
    TextureRef specularColorTexture; // sRGB-encoded
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    // Scenes built in code only: a world-space checker between the base colour and
    // `patternColor`, cells `patternScale` metres wide.
    Procedural procedural = Procedural::None;
    glm::vec3 patternColor{0.2f};
    float patternScale = 1.0f;

    // Every texture slot, for code that treats them alike (validation, usage scans).
    std::array<const TextureRef*, 7> textureRefs() const {
        return {&baseColorTexture, &metallicRoughnessTexture, &normalTexture,       &occlusionTexture,
                &emissiveTexture,  &specularTexture,          &specularColorTexture};
    }
};

// A triangle list in the mesh's own space. Optional attributes are empty when absent,
// otherwise one entry per position. (A new per-vertex array must also be copied where the
// glTF loader splits vertices for tangents: engine/src/scene/tangents.cpp, splitVertices.)
struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // unit length
    std::vector<glm::vec4> tangents; // xyz unit length, w = +-1 handedness (bitangent = w cross(n, t))
    std::vector<glm::vec2> uv0;
    std::vector<glm::vec2> uv1;
    std::vector<glm::vec4> colors; // linear RGBA
    std::vector<uint32_t> indices; // counter-clockwise front faces
    uint32_t material = 0;
};

// A mesh placed in the world.
struct Instance {
    uint32_t mesh = 0;
    glm::mat4 worldFromLocal{1.0f};
};

// KHR_lights_punctual light types.
enum class LightType { Directional, Point, Spot };

// KHR_lights_punctual, in world space.
struct Light {
    std::string name;
    LightType type = LightType::Directional;
    glm::vec3 color{1.0f};                  // linear RGB
    float intensity = 1.0f;                 // lux (directional) or candela (point, spot)
    glm::vec3 position{0.0f};               // point, spot
    glm::vec3 direction{0.0f, -1.0f, 0.0f}; // direction the light travels (directional, spot), unit length
    float range = 0.0f;                     // 0: infinite
    float innerConeAngle = 0.0f;            // spot, radians
    float outerConeAngle = 0.7853982f;      // spot, radians (pi / 4)
};

// Hemispherical ambient term: radiance from above (sky) and below (ground), split by the horizon.
struct Ambient {
    glm::vec3 sky{0.30f, 0.40f, 0.55f};
    glm::vec3 ground{0.10f, 0.09f, 0.08f};
};

// Everything a render needs to know about what is rendered.
struct Scene {
    std::vector<Mesh> meshes;
    std::vector<Instance> instances;
    std::vector<Material> materials;
    std::vector<Image> images;
    std::vector<Sampler> samplers;
    std::vector<Camera> cameras; // at least one once loaded (a framing camera when the file has none)
    std::vector<Light> lights;
    Ambient ambient;
    Environment environment; // radiance from infinitely far away: what rays that hit nothing see
};

// The built-in scene: a checkered ground plane and four spheres under a sun.
Scene makeDemoScene();

// World-space bounds of every instance.
struct Bounds {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    bool empty = true;
};
Bounds sceneBounds(const Scene& scene);

// A camera that looks at the whole scene from the front-upper side with the given
// vertical field of view.
Camera framingCamera(const Scene& scene, float yFov = 0.8f);

// Checks a scene before upload: indices and references in range, attribute counts match.
Result<void> validateScene(const Scene& scene);

} // namespace penumbra
