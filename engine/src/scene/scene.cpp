// Scene helpers: texture transforms, bounds, a framing camera, and validation.
#include <algorithm>
#include <cmath>
#include <string>

#include "penumbra/scene.h"

namespace penumbra {

glm::mat3 TextureTransform::matrix() const {
    const float c = std::cos(rotation), s = std::sin(rotation);
    // Column-major: translation * rotation * scale, as KHR_texture_transform defines it.
    const glm::mat3 t(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    const glm::mat3 r(c, -s, 0, s, c, 0, 0, 0, 1);
    const glm::mat3 sc(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    return t * r * sc;
}

Bounds sceneBounds(const Scene& scene) {
    Bounds b;
    b.min = glm::vec3(INFINITY);
    b.max = glm::vec3(-INFINITY);
    for (const Instance& inst : scene.instances) {
        if (inst.mesh >= scene.meshes.size()) continue;
        for (const glm::vec3& p : scene.meshes[inst.mesh].positions) {
            const glm::vec3 w = glm::vec3(inst.worldFromLocal * glm::vec4(p, 1.0f));
            b.min = glm::min(b.min, w);
            b.max = glm::max(b.max, w);
            b.empty = false;
        }
    }
    if (b.empty) b.min = b.max = glm::vec3(0.0f);
    return b;
}

Camera framingCamera(const Scene& scene, float yFov) {
    const Bounds b = sceneBounds(scene);
    const glm::vec3 centre = 0.5f * (b.min + b.max);
    const float radius = std::max(0.5f * glm::length(b.max - b.min), 1e-3f);
    // Far enough that the bounding sphere fits the vertical field of view.
    const float distance = radius / std::sin(0.5f * yFov);
    Camera c;
    c.name = "framing camera";
    c.target = centre;
    c.position = centre + distance * glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
    c.yFov = yFov;
    c.zNear = std::max(distance - radius, distance * 1e-3f) * 0.5f;
    c.zFar = (distance + radius) * 2.0f;
    c.focusDistance = distance;
    return c;
}

namespace {

template <typename T>
Result<void> checkCount(const std::vector<T>& v, size_t n, const std::string& where, const char* what) {
    if (!v.empty() && v.size() != n) return badInput(where + ": " + what + " count differs from position count");
    return {};
}

Result<void> checkMesh(const Scene& scene, const Mesh& m) {
    const std::string where = "scene: mesh '" + m.name + "'";
    if (m.positions.empty() || m.indices.empty()) return badInput(where + " is empty");
    if (m.normals.size() != m.positions.size()) return badInput(where + ": normal count differs from position count");
    PENUMBRA_TRY(checkCount(m.tangents, m.positions.size(), where, "tangent"));
    PENUMBRA_TRY(checkCount(m.uv0, m.positions.size(), where, "uv0"));
    PENUMBRA_TRY(checkCount(m.uv1, m.positions.size(), where, "uv1"));
    PENUMBRA_TRY(checkCount(m.colors, m.positions.size(), where, "colour"));
    if (m.indices.size() % 3) return badInput(where + ": index count is not a multiple of 3");
    for (uint32_t i : m.indices)
        if (i >= m.positions.size()) return badInput(where + ": index " + std::to_string(i) + " out of range");
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3& p = m.positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return badInput(where + ": position " + std::to_string(i) + " is not finite");
    }
    if (m.material >= scene.materials.size()) return badInput(where + ": material index out of range");
    return {};
}

Result<void> checkTexture(const Scene& scene, const TextureRef& t, const std::string& where) {
    if (!t.present()) return {};
    if (size_t(t.image) >= scene.images.size()) return badInput(where + ": image index out of range");
    if (t.sampler >= scene.samplers.size()) return badInput(where + ": sampler index out of range");
    if (t.texCoord > 1) return badInput(where + ": texCoord " + std::to_string(t.texCoord) + " (only 0 and 1 exist)");
    return {};
}

} // namespace

Result<void> validateScene(const Scene& scene) {
    if (scene.meshes.empty() || scene.instances.empty()) return badInput("scene: has no meshes");
    for (const Mesh& m : scene.meshes)
        PENUMBRA_TRY(checkMesh(scene, m));
    for (const Instance& inst : scene.instances)
        if (inst.mesh >= scene.meshes.size()) return badInput("scene: an instance refers to a missing mesh");
    for (const Material& m : scene.materials) {
        const std::string where = "scene: material '" + m.name + "'";
        for (const TextureRef* t : m.textureRefs())
            PENUMBRA_TRY(checkTexture(scene, *t, where));
    }
    for (const Image& img : scene.images)
        if (img.rgba8.size() != size_t(img.width) * img.height * 4)
            return badInput("scene: image '" + img.name + "' has the wrong number of texels");
    if (scene.cameras.empty()) return badInput("scene: has no camera");
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        PENUMBRA_TRY(validateCamera(scene.cameras[i], "scene: camera " + std::to_string(i)));
    PENUMBRA_TRY(validateEnvironment(scene.environment));
    return {};
}

Result<void> validateCamera(const Camera& c, const std::string& what) {
    const auto finite = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    if (!finite(c.position) || !finite(c.target) || !finite(c.up))
        return badInput(what + ": position, target and up must be finite");
    const glm::vec3 view = c.target - c.position;
    if (glm::dot(view, view) < 1e-12f) return badInput(what + ": target is where the camera is");
    if (glm::length(glm::cross(glm::normalize(view), c.up)) < 1e-6f)
        return badInput(what + ": up is zero or along the view direction");
    if (!(c.yFov > 0.0f && c.yFov < 3.14159f)) return badInput(what + ": vertical field of view must be in (0, pi)");
    if (!(c.zNear > 0.0f && c.zFar > c.zNear && std::isfinite(c.zFar)))
        return badInput(what + ": clip planes must satisfy 0 < near < far");
    if (!(c.apertureRadius >= 0.0f && c.apertureRadius < 1e4f))
        return badInput(what + ": aperture radius must be in 0..1e4 metres");
    if (!(c.focusDistance > 0.0f && c.focusDistance < 1e7f))
        return badInput(what + ": focus distance must be in (0, 1e7) metres");
    return {};
}

} // namespace penumbra
