// glTF materials and samplers -> Penumbra (glTF 2.0 sections 3.8, 3.9, 5.26): metallic-
// roughness PBR with KHR_materials_emissive_strength, KHR_materials_specular and
// KHR_texture_transform on every texture reference. Scene::samplers[0] is the default
// sampler; glTF sampler i becomes Scene sampler i + 1.
#include <cmath>

#include "scene/gltf_internal.h"

namespace penumbra::gltf {

namespace {

using tinygltf::Value;

const Value* member(const Value& obj, const char* key) {
    return obj.IsObject() && obj.Has(key) ? &obj.Get(key) : nullptr;
}

const Value* extension(const tinygltf::ExtensionMap& map, const char* name) {
    const auto it = map.find(name);
    return it != map.end() && it->second.IsObject() ? &it->second : nullptr;
}

float number(const Value* obj, const char* key, float fallback) {
    const Value* v = obj ? member(*obj, key) : nullptr;
    return v && v->IsNumber() ? float(v->GetNumberAsDouble()) : fallback;
}

template <int N> glm::vec<N, float> numbers(const Value* obj, const char* key, glm::vec<N, float> fallback) {
    const Value* v = obj ? member(*obj, key) : nullptr;
    if (!v || !v->IsArray() || v->ArrayLen() != N) return fallback;
    for (int i = 0; i < N; ++i)
        if (v->Get(i).IsNumber()) fallback[i] = float(v->Get(i).GetNumberAsDouble());
    return fallback;
}

Result<WrapMode> wrapMode(const Context& ctx, int mode, const std::string& where) {
    switch (mode) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return WrapMode::Repeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return WrapMode::ClampToEdge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return WrapMode::MirroredRepeat;
    default: return ctx.fail(where + ": wrap mode " + std::to_string(mode) + " is not a glTF wrap mode");
    }
}

// minFilter: NEAREST/LINEAR sample the base level only; the *_MIPMAP_* modes name the
// filter within a level first and between levels second (glTF 5.26, OpenGL's names).
Result<void> minFilter(const Context& ctx, int f, Sampler& s, const std::string& where) {
    using F = FilterMode;
    switch (f) {
    case -1: return {}; // undefined: the default (trilinear)
    case TINYGLTF_TEXTURE_FILTER_NEAREST: s.minFilter = F::Nearest, s.mipmaps = false; return {};
    case TINYGLTF_TEXTURE_FILTER_LINEAR: s.minFilter = F::Linear, s.mipmaps = false; return {};
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: s.minFilter = F::Nearest, s.mipFilter = F::Nearest; return {};
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: s.minFilter = F::Linear, s.mipFilter = F::Nearest; return {};
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: s.minFilter = F::Nearest, s.mipFilter = F::Linear; return {};
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR: s.minFilter = F::Linear, s.mipFilter = F::Linear; return {};
    default: return ctx.fail(where + ": minFilter " + std::to_string(f) + " is not a glTF filter");
    }
}

// KHR_texture_transform; its texCoord overrides the reference's own.
void textureTransform(const Value* ext, TextureRef& ref, int& texCoord) {
    if (!ext) return;
    ref.transform.offset = numbers<2>(ext, "offset", glm::vec2(0.0f));
    ref.transform.rotation = number(ext, "rotation", 0.0f);
    ref.transform.scale = numbers<2>(ext, "scale", glm::vec2(1.0f));
    const Value* tc = member(*ext, "texCoord");
    if (tc && tc->IsInt()) texCoord = tc->GetNumberAsInt();
}

Result<TextureRef> textureRef(const Context& ctx, int index, int texCoord, const Value* transform,
                              const std::string& where) {
    TextureRef ref;
    if (index < 0) return ref;
    const auto& m = ctx.model;
    if (size_t(index) >= m.textures.size())
        return ctx.fail(where + ": texture " + std::to_string(index) + " does not exist");
    const tinygltf::Texture& tex = m.textures[size_t(index)];
    if (tex.source < 0) {
        ctx.warn(where + ": texture " + std::to_string(index) + " has no image source; ignored");
        return ref;
    }
    if (size_t(tex.source) >= m.images.size())
        return ctx.fail("texture " + std::to_string(index) + ": image " + std::to_string(tex.source) +
                        " does not exist");
    if (tex.sampler >= int(m.samplers.size()))
        return ctx.fail("texture " + std::to_string(index) + ": sampler " + std::to_string(tex.sampler) +
                        " does not exist");
    textureTransform(transform, ref, texCoord);
    if (texCoord < 0 || texCoord > 1)
        return ctx.fail(where + ": texCoord " + std::to_string(texCoord) + " (only TEXCOORD_0 and _1 are read)");
    ref.image = tex.source;
    ref.sampler = uint32_t(tex.sampler + 1);
    ref.texCoord = uint32_t(texCoord);
    return ref;
}

// A texture reference inside an extension object (a textureInfo as JSON).
Result<TextureRef> textureRef(const Context& ctx, const Value* ext, const char* key, const std::string& where) {
    const Value* info = ext ? member(*ext, key) : nullptr;
    if (!info || !info->IsObject()) return TextureRef{};
    const Value* idx = member(*info, "index");
    const Value* tc = member(*info, "texCoord");
    const Value* exts = member(*info, "extensions");
    const Value* tt = exts ? member(*exts, "KHR_texture_transform") : nullptr;
    return textureRef(ctx, idx && idx->IsInt() ? idx->GetNumberAsInt() : -1,
                      tc && tc->IsInt() ? tc->GetNumberAsInt() : 0, tt, where + " " + key);
}

#define PENUMBRA_TEXTURE(dst, expr)                                                                                    \
    do {                                                                                                               \
        auto t_ = (expr);                                                                                              \
        if (!t_) return t_.error();                                                                                    \
        dst = t_.value();                                                                                              \
    } while (0)

Result<void> pbr(const Context& ctx, const tinygltf::Material& src, const std::string& where, Material& dst) {
    const auto& p = src.pbrMetallicRoughness;
    if (p.baseColorFactor.size() != 4) return ctx.fail(where + ": baseColorFactor needs 4 numbers");
    if (src.emissiveFactor.size() != 3) return ctx.fail(where + ": emissiveFactor needs 3 numbers");
    for (int i = 0; i < 4; ++i)
        dst.baseColorFactor[i] = float(p.baseColorFactor[size_t(i)]);
    for (int i = 0; i < 3; ++i)
        dst.emissiveFactor[i] = float(src.emissiveFactor[size_t(i)]);
    dst.metallicFactor = float(p.metallicFactor);
    dst.roughnessFactor = float(p.roughnessFactor);
    const auto tt = [](const tinygltf::ExtensionMap& e) { return extension(e, "KHR_texture_transform"); };
    const auto& bc = p.baseColorTexture;
    const auto& mr = p.metallicRoughnessTexture;
    const auto& nt = src.normalTexture;
    const auto& ot = src.occlusionTexture;
    const auto& et = src.emissiveTexture;
    PENUMBRA_TEXTURE(dst.baseColorTexture, textureRef(ctx, bc.index, bc.texCoord, tt(bc.extensions), where));
    PENUMBRA_TEXTURE(dst.metallicRoughnessTexture, textureRef(ctx, mr.index, mr.texCoord, tt(mr.extensions), where));
    PENUMBRA_TEXTURE(dst.normalTexture, textureRef(ctx, nt.index, nt.texCoord, tt(nt.extensions), where));
    PENUMBRA_TEXTURE(dst.occlusionTexture, textureRef(ctx, ot.index, ot.texCoord, tt(ot.extensions), where));
    PENUMBRA_TEXTURE(dst.emissiveTexture, textureRef(ctx, et.index, et.texCoord, tt(et.extensions), where));
    dst.normalScale = float(nt.scale);
    dst.occlusionStrength = float(ot.strength);
    return {};
}

Result<Material> material(const Context& ctx, const tinygltf::Material& src, size_t index) {
    Material dst;
    dst.name = src.name.empty() ? "material " + std::to_string(index) : src.name;
    const std::string where = "material " + std::to_string(index);
    PENUMBRA_TRY(pbr(ctx, src, where, dst));
    dst.emissiveStrength =
        number(extension(src.extensions, "KHR_materials_emissive_strength"), "emissiveStrength", 1.0f);
    const Value* spec = extension(src.extensions, "KHR_materials_specular");
    dst.specularFactor = number(spec, "specularFactor", 1.0f);
    dst.specularColorFactor = numbers<3>(spec, "specularColorFactor", glm::vec3(1.0f));
    PENUMBRA_TEXTURE(dst.specularTexture, textureRef(ctx, spec, "specularTexture", where));
    PENUMBRA_TEXTURE(dst.specularColorTexture, textureRef(ctx, spec, "specularColorTexture", where));
    if (src.alphaMode == "OPAQUE")
        dst.alphaMode = AlphaMode::Opaque;
    else if (src.alphaMode == "MASK")
        dst.alphaMode = AlphaMode::Mask;
    else if (src.alphaMode == "BLEND")
        dst.alphaMode = AlphaMode::Blend;
    else
        return ctx.fail(where + ": alphaMode '" + src.alphaMode + "' is not OPAQUE, MASK or BLEND");
    dst.alphaCutoff = float(src.alphaCutoff);
    dst.doubleSided = src.doubleSided;
    return dst;
}

} // namespace

Result<void> loadSamplers(const Context& ctx, Scene& scene) {
    scene.samplers.assign(1, Sampler{}); // the default: repeat, trilinear (glTF 5.26 leaves it to us)
    for (size_t i = 0; i < ctx.model.samplers.size(); ++i) {
        const tinygltf::Sampler& src = ctx.model.samplers[i];
        const std::string where = "sampler " + std::to_string(i);
        Sampler s;
        auto u = wrapMode(ctx, src.wrapS, where);
        auto v = wrapMode(ctx, src.wrapT, where);
        if (!u) return u.error();
        if (!v) return v.error();
        s.wrapU = u.value();
        s.wrapV = v.value();
        if (src.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST)
            s.magFilter = FilterMode::Nearest;
        else if (src.magFilter != -1 && src.magFilter != TINYGLTF_TEXTURE_FILTER_LINEAR)
            return ctx.fail(where + ": magFilter " + std::to_string(src.magFilter) + " is not NEAREST or LINEAR");
        PENUMBRA_TRY(minFilter(ctx, src.minFilter, s, where));
        scene.samplers.push_back(s);
    }
    return {};
}

Result<void> loadMaterials(const Context& ctx, Scene& scene) {
    for (size_t i = 0; i < ctx.model.materials.size(); ++i) {
        auto m = material(ctx, ctx.model.materials[i], i);
        if (!m) return m.error();
        scene.materials.push_back(std::move(m.value()));
    }
    return {};
}

} // namespace penumbra::gltf
