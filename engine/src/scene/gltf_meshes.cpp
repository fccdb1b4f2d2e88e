// glTF mesh primitives -> Penumbra meshes (glTF 2.0 section 3.7.2): one Mesh per primitive,
// triangle lists only (strips and fans converted), attributes validated and converted to
// floats, missing normals and (where a normal map needs them) tangents generated.
#include <cmath>

#include "scene/gltf_internal.h"

namespace penumbra::gltf {

namespace {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
constexpr int kU8 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kU16 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kU32 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;

// glTF 3.7.2.1: the accessor types each attribute may use (core, no KHR_mesh_quantization).
const AccessorRule kPosition{"POSITION", {TINYGLTF_TYPE_VEC3}, {kFloat}, {}};
const AccessorRule kNormal{"NORMAL", {TINYGLTF_TYPE_VEC3}, {kFloat}, {}};
const AccessorRule kTangent{"TANGENT", {TINYGLTF_TYPE_VEC4}, {kFloat}, {}};
const AccessorRule kTexcoord{"TEXCOORD", {TINYGLTF_TYPE_VEC2}, {kFloat}, {kU8, kU16}};
const AccessorRule kColor{"COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, {kFloat}, {kU8, kU16}};
const AccessorRule kIndices{"indices", {TINYGLTF_TYPE_SCALAR}, {kU8, kU16, kU32}, {}};

std::string modeName(int mode) {
    switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    default: return "mode " + std::to_string(mode);
    }
}

// An attribute's accessor, checked and with the primitive's vertex count; -1: absent.
Result<AccessorView> attribute(const Context& ctx, const tinygltf::Primitive& p, const std::string& name,
                               const AccessorRule& rule, const std::string& where, size_t vertexCount) {
    AccessorView v;
    const auto it = p.attributes.find(name);
    if (it == p.attributes.end()) return v;
    AccessorRule r = rule;
    r.what = name.c_str();
    auto view = viewAccessor(ctx, it->second, r);
    if (!view) return view.error();
    if (vertexCount && view->count != vertexCount)
        return ctx.fail(where + ": " + name + " has " + std::to_string(view->count) + " elements, POSITION has " +
                        std::to_string(vertexCount));
    return view;
}

// Strips and fans to lists (glTF 3.7.2.1 gives the vertex order of triangle i).
// Degenerate triangles (two equal indices, used to stitch strips) are dropped.
std::vector<uint32_t> toTriangleList(const std::vector<uint32_t>& in, int mode) {
    if (mode == TINYGLTF_MODE_TRIANGLES) return in;
    std::vector<uint32_t> out;
    for (size_t i = 0; i + 2 < in.size(); ++i) {
        uint32_t a, b, c;
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) // {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}
            a = in[i], b = in[i + 1 + i % 2], c = in[i + 2 - i % 2];
        else // fan: {v_{i+1}, v_{i+2}, v_0}
            a = in[i + 1], b = in[i + 2], c = in[0];
        if (a == b || b == c || a == c) continue;
        out.insert(out.end(), {a, b, c});
    }
    return out;
}

Result<void> readIndices(const Context& ctx, const tinygltf::Primitive& p, const std::string& where, Mesh& mesh) {
    const size_t n = mesh.positions.size();
    std::vector<uint32_t> idx;
    if (p.indices >= 0) {
        auto view = viewAccessor(ctx, p.indices, kIndices);
        if (!view) return view.error();
        idx.resize(view->count);
        for (size_t i = 0; i < idx.size(); ++i) {
            idx[i] = readIndex(*view, i);
            if (idx[i] >= n)
                return ctx.fail(where + ": index " + std::to_string(idx[i]) + " at position " + std::to_string(i) +
                                " is out of range (" + std::to_string(n) + " vertices)");
        }
    } else {
        idx.resize(n);
        for (size_t i = 0; i < n; ++i)
            idx[i] = uint32_t(i);
    }
    if (p.mode == TINYGLTF_MODE_TRIANGLES && idx.size() % 3)
        return ctx.fail(where + ": " + std::to_string(idx.size()) + " indices are not a multiple of 3");
    mesh.indices = toTriangleList(idx, p.mode);
    if (mesh.indices.empty()) return ctx.fail(where + ": has no triangles");
    return {};
}

Result<void> readAttributes(const Context& ctx, const tinygltf::Primitive& p, const std::string& where, Mesh& mesh) {
    if (!p.attributes.count("POSITION")) return ctx.fail(where + ": has no POSITION attribute");
    auto pos = attribute(ctx, p, "POSITION", kPosition, where, 0);
    if (!pos) return pos.error();
    const size_t n = pos->count;
    if (n > size_t(UINT32_MAX)) return ctx.fail(where + ": " + std::to_string(n) + " vertices exceed 2^32-1");
    mesh.positions.resize(n);
    for (size_t i = 0; i < n; ++i) {
        mesh.positions[i] = glm::vec3(readFloat4(*pos, i));
        // A NaN or infinite corner would poison the BVH's boxes and every ray near it.
        const glm::vec3& q = mesh.positions[i];
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
            return ctx.fail(where + ": POSITION " + std::to_string(i) + " is not finite");
    }
    auto nrm = attribute(ctx, p, "NORMAL", kNormal, where, n);
    auto tan = attribute(ctx, p, "TANGENT", kTangent, where, n);
    auto uv0 = attribute(ctx, p, "TEXCOORD_0", kTexcoord, where, n);
    auto uv1 = attribute(ctx, p, "TEXCOORD_1", kTexcoord, where, n);
    auto col = attribute(ctx, p, "COLOR_0", kColor, where, n);
    for (const auto* r : {&nrm, &tan, &uv0, &uv1, &col})
        if (!*r) return r->error();
    for (size_t i = 0; nrm->count && i < n; ++i)
        mesh.normals.push_back(glm::vec3(readFloat4(*nrm, i)));
    for (size_t i = 0; tan->count && i < n; ++i)
        mesh.tangents.push_back(readFloat4(*tan, i));
    // Texture coordinates that are not finite sample nothing: they become 0.
    auto finite2 = [](glm::vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y) ? v : glm::vec2(0.0f); };
    for (size_t i = 0; uv0->count && i < n; ++i)
        mesh.uv0.push_back(finite2(glm::vec2(readFloat4(*uv0, i))));
    for (size_t i = 0; uv1->count && i < n; ++i)
        mesh.uv1.push_back(finite2(glm::vec2(readFloat4(*uv1, i))));
    for (size_t i = 0; col->count && i < n; ++i) {
        glm::vec4 c = readFloat4(*col, i);
        if (col->components == 3) c.a = 1.0f; // VEC3 colours are opaque
        mesh.colors.push_back(c);
    }
    return {};
}

// Unit normals and tangents; a zero or non-finite vector gets a valid stand-in.
void normalizeFrames(Mesh& mesh) {
    for (glm::vec3& n : mesh.normals) {
        const float len = glm::length(n);
        n = (len > 1e-20f && std::isfinite(len)) ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    for (glm::vec4& t : mesh.tangents) {
        glm::vec3 xyz(t);
        const float len = glm::length(xyz);
        xyz = (len > 1e-20f && std::isfinite(len)) ? xyz / len : glm::vec3(1.0f, 0.0f, 0.0f);
        t = glm::vec4(xyz, t.w < 0.0f ? -1.0f : 1.0f);
    }
}

uint32_t defaultMaterial(Scene& scene, int32_t& index) {
    if (index < 0) {
        // glTF 3.9: "a material with no properties specified": every glTF default.
        Material m;
        m.name = "default";
        m.baseColorFactor = glm::vec4(1.0f);
        m.metallicFactor = 1.0f;
        scene.materials.push_back(m);
        index = int32_t(scene.materials.size() - 1);
    }
    return uint32_t(index);
}

Result<void> loadPrimitive(const Context& ctx, Scene& scene, const tinygltf::Primitive& p, const std::string& where,
                           Mesh& mesh, int32_t& defaultIndex) {
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        p.mode != TINYGLTF_MODE_TRIANGLE_FAN)
        return ctx.fail(where + ": " + modeName(p.mode) + " is not supported; only triangles are rendered");
    if (p.material >= int(ctx.model.materials.size()))
        return ctx.fail(where + ": material " + std::to_string(p.material) + " does not exist");
    mesh.material = p.material >= 0 ? uint32_t(p.material) : defaultMaterial(scene, defaultIndex);
    PENUMBRA_TRY(readAttributes(ctx, p, where, mesh));
    PENUMBRA_TRY(readIndices(ctx, p, where, mesh));
    if (mesh.normals.empty()) generateNormals(mesh);
    normalizeFrames(mesh);
    // Tangents only matter for normal mapping; generate them from that texture's UV set
    // (MikkTSpace, glTF 3.7.2.1; this may add vertices).
    const TextureRef& nt = scene.materials[mesh.material].normalTexture;
    const auto& uv = nt.texCoord == 1 ? mesh.uv1 : mesh.uv0;
    if (mesh.tangents.empty() && nt.present() && !uv.empty()) generateTangents(mesh, nt.texCoord == 1 ? 1 : 0);
    return {};
}

} // namespace

Result<void> loadMeshes(const Context& ctx, Scene& scene, std::vector<uint32_t>& firstMesh) {
    int32_t defaultIndex = -1;
    for (size_t m = 0; m < ctx.model.meshes.size(); ++m) {
        const tinygltf::Mesh& src = ctx.model.meshes[m];
        firstMesh.push_back(uint32_t(scene.meshes.size()));
        const std::string name = src.name.empty() ? "mesh " + std::to_string(m) : src.name;
        for (size_t k = 0; k < src.primitives.size(); ++k) {
            Mesh mesh;
            mesh.name = src.primitives.size() > 1 ? name + " primitive " + std::to_string(k) : name;
            const std::string where = "mesh " + std::to_string(m) + " '" + name + "' primitive " + std::to_string(k);
            PENUMBRA_TRY(loadPrimitive(ctx, scene, src.primitives[k], where, mesh, defaultIndex));
            scene.meshes.push_back(std::move(mesh));
        }
    }
    firstMesh.push_back(uint32_t(scene.meshes.size())); // end of the last mesh's primitives
    return {};
}

} // namespace penumbra::gltf
