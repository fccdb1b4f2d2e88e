// The node hierarchy of the default scene (glTF 2.0 sections 3.5, 3.10 and
// KHR_lights_punctual): world transforms composed parent first, an Instance per mesh
// primitive, cameras and lights placed by their node (both look down local -Z, up +Y).
// Traversal is depth first in the file's order, which fixes the order of cameras.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scene/gltf_internal.h"

namespace penumbra::gltf {

namespace {

struct Walk {
    const Context& ctx;
    Scene& scene;
    const std::vector<uint32_t>& firstMesh;
    std::vector<uint8_t> state; // per node: 0 unseen, 1 on the current path, 2 done
};

Result<glm::mat4> localMatrix(const Context& ctx, const tinygltf::Node& n, int index) {
    const std::string where = "node " + std::to_string(index);
    glm::mat4 m(1.0f);
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) return ctx.fail(where + ": matrix needs 16 numbers");
        for (int i = 0; i < 16; ++i)
            m[i / 4][i % 4] = float(n.matrix[size_t(i)]); // column-major, as glTF stores it
    } else {
        if (!n.translation.empty() && n.translation.size() != 3)
            return ctx.fail(where + ": translation needs 3 numbers");
        if (!n.rotation.empty() && n.rotation.size() != 4) return ctx.fail(where + ": rotation needs 4 numbers");
        if (!n.scale.empty() && n.scale.size() != 3) return ctx.fail(where + ": scale needs 3 numbers");
        glm::vec3 t(0.0f), s(1.0f);
        glm::quat r(1.0f, 0.0f, 0.0f, 0.0f);
        if (!n.translation.empty()) t = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
        if (!n.scale.empty()) s = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
        if (!n.rotation.empty()) // glTF stores x, y, z, w; glm::quat's constructor takes w first
            r = glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
        const float len = glm::length(r);
        r = len > 1e-20f ? r / len : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
        // T * R * S (glTF 3.5.3)
        m = glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), s);
    }
    for (int i = 0; i < 16; ++i)
        if (!std::isfinite(m[i / 4][i % 4])) return ctx.fail(where + ": transform is not finite");
    return m;
}

glm::vec3 axis(const glm::mat4& m, const glm::vec3& a) {
    const glm::vec3 v(m * glm::vec4(a, 0.0f));
    const float len = glm::length(v);
    return len > 1e-20f ? v / len : a;
}

Result<void> addCamera(Walk& w, int index, const glm::mat4& world) {
    const auto& cams = w.ctx.model.cameras;
    if (index < 0 || size_t(index) >= cams.size())
        return w.ctx.fail("camera " + std::to_string(index) + " does not exist");
    const tinygltf::Camera& src = cams[size_t(index)];
    const std::string where = "camera " + std::to_string(index);
    if (src.type != "perspective") {
        w.ctx.warn(where + " is " + src.type + "; skipped (only perspective cameras are supported)");
        return {};
    }
    const auto& p = src.perspective;
    if (!(p.yfov > 0.0 && p.yfov < 3.14159) || !(p.znear > 0.0) || (p.zfar != 0.0 && !(p.zfar > p.znear)))
        return w.ctx.fail(where + ": needs 0 < yfov < pi, znear > 0 and zfar (if given) > znear");
    Camera c;
    c.name = src.name.empty() ? where : src.name;
    c.position = glm::vec3(world * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    c.target = c.position + axis(world, glm::vec3(0.0f, 0.0f, -1.0f));
    c.up = axis(world, glm::vec3(0.0f, 1.0f, 0.0f));
    c.yFov = float(p.yfov);
    c.zNear = float(p.znear);
    // No zfar is an infinite projection; Penumbra's projection needs a finite far plane.
    c.zFar = p.zfar > 0.0 ? float(p.zfar) : std::max(1.0e5f, c.zNear * 1.0e6f);
    w.scene.cameras.push_back(c);
    return {};
}

Result<void> addLight(Walk& w, const tinygltf::Node& n, const glm::mat4& world) {
    const auto it = n.extensions.find("KHR_lights_punctual");
    if (it == n.extensions.end() || !it->second.IsObject() || !it->second.Has("light")) return {};
    const tinygltf::Value& ref = it->second.Get("light");
    const int index = ref.IsInt() ? ref.GetNumberAsInt() : -1;
    if (index < 0 || size_t(index) >= w.ctx.model.lights.size())
        return w.ctx.fail("KHR_lights_punctual: light " + std::to_string(index) + " does not exist");
    const tinygltf::Light& src = w.ctx.model.lights[size_t(index)];
    const std::string where = "light " + std::to_string(index);
    Light l;
    l.name = src.name.empty() ? where : src.name;
    if (src.type == "directional")
        l.type = LightType::Directional;
    else if (src.type == "point")
        l.type = LightType::Point;
    else if (src.type == "spot")
        l.type = LightType::Spot;
    else
        return w.ctx.fail(where + ": type '" + src.type + "' is not directional, point or spot");
    if (!src.color.empty() && src.color.size() != 3) return w.ctx.fail(where + ": color needs 3 numbers");
    if (src.color.size() == 3) l.color = glm::vec3(src.color[0], src.color[1], src.color[2]);
    l.intensity = float(src.intensity);
    l.range = float(src.range);
    l.position = glm::vec3(world * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    l.direction = axis(world, glm::vec3(0.0f, 0.0f, -1.0f));
    if (l.type == LightType::Spot) {
        l.innerConeAngle = float(src.spot.innerConeAngle);
        l.outerConeAngle = float(src.spot.outerConeAngle);
        if (!(l.innerConeAngle >= 0.0f && l.innerConeAngle < l.outerConeAngle && l.outerConeAngle <= 1.5707964f))
            return w.ctx.fail(where + ": spot cone angles need 0 <= inner < outer <= pi/2");
    }
    if (!(l.intensity >= 0.0f) || !(l.range >= 0.0f)) return w.ctx.fail(where + ": intensity and range must be >= 0");
    w.scene.lights.push_back(l);
    return {};
}

Result<void> visit(Walk& w, int index, const glm::mat4& parent, size_t depth) {
    const auto& nodes = w.ctx.model.nodes;
    if (index < 0 || size_t(index) >= nodes.size())
        return w.ctx.fail("node " + std::to_string(index) + " does not exist (" + std::to_string(nodes.size()) +
                          " nodes)");
    const std::string where = "node " + std::to_string(index);
    if (w.state[size_t(index)] == 1) return w.ctx.fail(where + ": the hierarchy has a cycle through it");
    if (w.state[size_t(index)] == 2)
        return w.ctx.fail(where + ": is reached twice (a node has at most one parent, glTF 3.5.1)");
    // Deeper hierarchies are hostile, and the recursion is bounded by the limit.
    if (depth >= w.ctx.limits.nodeDepth)
        return w.ctx.fail(where + ": hierarchy depth" + overLimit("node-depth", w.ctx.limits.nodeDepth));
    w.state[size_t(index)] = 1;
    const tinygltf::Node& n = nodes[size_t(index)];
    auto local = localMatrix(w.ctx, n, index);
    if (!local) return local.error();
    const glm::mat4 world = parent * local.value();
    for (int i = 0; i < 16; ++i) // finite factors whose product is not (two scales of 1e30)
        if (!std::isfinite(world[i / 4][i % 4]))
            return w.ctx.fail(where + ": its world transform (its own times its parents') is not finite");
    if (n.mesh >= 0) {
        if (size_t(n.mesh) + 1 >= w.firstMesh.size())
            return w.ctx.fail(where + ": mesh " + std::to_string(n.mesh) + " does not exist");
        for (uint32_t k = w.firstMesh[size_t(n.mesh)]; k < w.firstMesh[size_t(n.mesh) + 1]; ++k)
            w.scene.instances.push_back({k, world});
    }
    if (n.camera >= 0) PENUMBRA_TRY(addCamera(w, n.camera, world));
    PENUMBRA_TRY(addLight(w, n, world));
    for (int child : n.children)
        PENUMBRA_TRY(visit(w, child, world, depth + 1));
    w.state[size_t(index)] = 2;
    return {};
}

} // namespace

Result<void> loadNodes(const Context& ctx, Scene& scene, const std::vector<uint32_t>& firstMesh) {
    const auto& m = ctx.model;
    Walk w{ctx, scene, firstMesh, std::vector<uint8_t>(m.nodes.size(), 0)};
    if (m.scenes.empty()) return ctx.fail("has no scenes");
    const int s = m.defaultScene >= 0 ? m.defaultScene : 0; // no "scene": the first one
    if (size_t(s) >= m.scenes.size()) return ctx.fail("scene " + std::to_string(s) + " does not exist");
    for (int root : m.scenes[size_t(s)].nodes)
        PENUMBRA_TRY(visit(w, root, glm::mat4(1.0f), 0));
    return {};
}

} // namespace penumbra::gltf
