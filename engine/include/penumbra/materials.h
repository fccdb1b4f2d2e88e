// The lecture's named materials (docs/techniques.md, sections 5.8 and 5.9): its metal table as
// presets, and its Blinn-Phong exponents with the conversion to and from the roughness every
// material uses.
#pragma once

#include <optional>
#include <string_view>

#include <glm/glm.hpp>

#include "penumbra/scene.h"

namespace penumbra {

// The lecture's metals (docs/techniques.md, section 5.8), by their Schlick k_s (linear RGB, the
// reflectance at normal incidence).
enum class MetalPreset { Iron, Copper, Gold, Aluminum, Silver };

std::string_view toString(MetalPreset m);
std::optional<MetalPreset> parseMetalPreset(std::string_view s); // "iron", "copper", ...

// k_s: iron 0.56, 0.57, 0.58; copper 0.95, 0.64, 0.54; gold 1.00, 0.71, 0.29; aluminum 0.91,
// 0.92, 0.92; silver 0.95, 0.93, 0.88.
glm::vec3 metalReflectance(MetalPreset m);

// A glTF metallic-roughness material of that metal: base colour k_s, metallic 1.
Material metalMaterial(MetalPreset m, float roughness);

// The Blinn-Phong exponents the lecture shows, from rough to near mirror (docs/techniques.md,
// section 5.9).
inline constexpr float kLectureBlinnPhongExponents[] = {1.0f, 10.0f, 50.0f, 500.0f};

// `--brdf blinn-phong` gives a material of roughness r the exponent e = 2 / alpha^2 - 2 with
// alpha = r^2 (Walter et al. 2007's Phong-Beckmann relation: the lobe's peak equals GGX's of that alpha);
// these convert both ways. Exponents 1, 10, 50 and 500 are roughness 0.904, 0.639, 0.443 and
// 0.251. An exponent at or below 0 is roughness 1 (e = 0 is reached at roughness 1).
float blinnPhongExponent(float roughness);
float roughnessForBlinnPhongExponent(float exponent);

} // namespace penumbra
