#include "penumbra/materials.h"

#include <algorithm>
#include <cmath>

#include "shared/brdf.h"

namespace penumbra {

namespace {

struct NamedMetal {
    MetalPreset metal;
    std::string_view name;
    glm::vec3 ks;
};

constexpr NamedMetal kMetals[] = {{MetalPreset::Iron, "iron", {0.56f, 0.57f, 0.58f}},
                                  {MetalPreset::Copper, "copper", {0.95f, 0.64f, 0.54f}},
                                  {MetalPreset::Gold, "gold", {1.00f, 0.71f, 0.29f}},
                                  {MetalPreset::Aluminum, "aluminum", {0.91f, 0.92f, 0.92f}},
                                  {MetalPreset::Silver, "silver", {0.95f, 0.93f, 0.88f}}};

const NamedMetal& find(MetalPreset m) {
    return *std::find_if(std::begin(kMetals), std::end(kMetals), [&](const NamedMetal& n) { return n.metal == m; });
}

} // namespace

std::string_view toString(MetalPreset m) {
    return find(m).name;
}

std::optional<MetalPreset> parseMetalPreset(std::string_view s) {
    for (const NamedMetal& n : kMetals)
        if (n.name == s) return n.metal;
    return std::nullopt;
}

glm::vec3 metalReflectance(MetalPreset m) {
    return find(m).ks;
}

Material metalMaterial(MetalPreset m, float roughness) {
    Material mat;
    mat.name = std::string(toString(m));
    mat.baseColorFactor = glm::vec4(metalReflectance(m), 1.0f);
    mat.metallicFactor = 1.0f;
    mat.roughnessFactor = roughness;
    return mat;
}

float blinnPhongExponent(float roughness) {
    return gpu::blinnPhongExponent(gpu::brdfAlpha(roughness));
}

float roughnessForBlinnPhongExponent(float exponent) {
    if (!(exponent > 0.0f)) return 1.0f;
    return std::min(1.0f, std::pow(2.0f / (exponent + 2.0f), 0.25f)); // alpha = sqrt(2 / (e + 2)), r = sqrt(alpha)
}

} // namespace penumbra
