// Microfacet BRDFs, f = F G D / (4 (N.L)(N.V)) (docs/techniques.md, section 5), in the models
// `--brdf` selects, and glTF's metallic-roughness material built on them (glTF 2.0
// Appendix B, with KHR_materials_specular). Shared by the raster shading, the path tracer
// and the CPU tests that check both against the formulas.
//   kBrdfGgx:        GGX (Trowbridge-Reitz) D with alpha = roughness^2, the separable
//                    Smith G for GGX (the form glTF's Appendix B writes), Schlick F.
//   kBrdfBlinnPhong: the lecture's Blinn-Phong D, (e + 2) / (2 pi) (N.H)^e, with the
//                    exponent matched to the same roughness, e = 2 / alpha^2 - 2 (Walter
//                    et al. 2007's Phong-Beckmann relation: the peak (e + 2) / (2 pi) is
//                    GGX's and Beckmann's 1 / (pi alpha^2)), the Cook-Torrance G, Schlick F.
//   kBrdfBeckmann:   Beckmann D, exp(-tan^2 / alpha^2) / (pi alpha^2 cos^4), with Smith's
//                    separable G for Beckmann (Walter et al.'s rational fit), Schlick F.
//   kBrdfGgxCorrelated: GGX D with the height-correlated Smith G, 1 / (1 + Lambda(v) +
//                    Lambda(l)) (Heitz 2014): the separable form counts the masking of v and
//                    the shadowing of l as independent, and so darkens rough lobes twice.
// All cosines are clamped from below, so grazing and back-facing arguments give 0 or a
// finite value, never NaN or infinity.
#ifndef PENUMBRA_SHARED_BRDF_H
#define PENUMBRA_SHARED_BRDF_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

const uint kBrdfGgx = 0u;
const uint kBrdfBlinnPhong = 1u;
const uint kBrdfBeckmann = 2u;
const uint kBrdfGgxCorrelated = 3u;
// The other pairings of a D with a G (the lecture's Cook-Torrance V-cavity, Smith separable,
// Smith height-correlated), for comparing the terms one at a time. Blinn-Phong has no Smith
// pairing: its Smith term is known only through Beckmann's at the same alpha (Walter et al.
// 2007), which at low exponents (e = 0 at roughness 1 is a uniform distribution of normals,
// nothing like Beckmann's) overestimates G so far that a white metal seen at grazing angles
// reflected up to 1.56 of what arrives (BrdfHardCases.AWhiteMetalReflectsAtMostWhatArrives).
const uint kBrdfGgxCookTorrance = 4u;
const uint kBrdfBeckmannCookTorrance = 5u;
const uint kBrdfBeckmannCorrelated = 6u;
const uint kBrdfModelCount = 7u;

// A model's normal distribution and geometry term.
const uint kBrdfDistributionGgx = 0u;
const uint kBrdfDistributionBeckmann = 1u;
const uint kBrdfDistributionBlinnPhong = 2u;
const uint kBrdfGeometryCookTorrance = 0u;
const uint kBrdfGeometrySmith = 1u;
const uint kBrdfGeometrySmithCorrelated = 2u;

PENUMBRA_FN uint brdfDistribution(uint model) {
    if (model == kBrdfBlinnPhong) return kBrdfDistributionBlinnPhong;
    if (model == kBrdfBeckmann || model == kBrdfBeckmannCookTorrance || model == kBrdfBeckmannCorrelated)
        return kBrdfDistributionBeckmann;
    return kBrdfDistributionGgx;
}

PENUMBRA_FN uint brdfGeometry(uint model) {
    if (model == kBrdfBlinnPhong || model == kBrdfGgxCookTorrance || model == kBrdfBeckmannCookTorrance)
        return kBrdfGeometryCookTorrance;
    if (model == kBrdfGgxCorrelated || model == kBrdfBeckmannCorrelated) return kBrdfGeometrySmithCorrelated;
    return kBrdfGeometrySmith;
}

const float kBrdfPi = 3.14159265358979f;
// The smallest alpha (roughness^2) the models evaluate: at 0 the distribution is a delta
// that no point light or texel can resolve. 1e-3 keeps D below 1 / (pi 1e-6) = 3.2e5.
const float kBrdfMinAlpha = 1e-3f;
// Below this alpha (roughness below 0.0316) the specular lobe is an exact mirror: a delta
// that materialBrdf leaves out (no finite direction set has it) and that the sampler
// returns with its weight, for the integrator to follow as a delta (shared/brdf_sampling.h).
// The raster's split sum reads its tables at this roughness, where the lobe of alpha 1e-3 is
// already within 0.1 degree of the mirror.
const float kBrdfMirrorAlpha = 1e-3f;
// Cosines below this count as this: a light exactly at the horizon contributes nothing
// (N.L is a factor of the rendering equation) without a division by zero in the BRDF.
const float kBrdfMinCosine = 1e-6f;

PENUMBRA_FN float brdfAlpha(float roughness) {
    float r = clamp(roughness, 0.0f, 1.0f);
    return max(r * r, kBrdfMinAlpha);
}

// Whether the specular lobe at this roughness is the exact mirror (kBrdfMirrorAlpha).
PENUMBRA_FN bool brdfIsMirror(float roughness) {
    float r = clamp(roughness, 0.0f, 1.0f);
    return r * r < kBrdfMirrorAlpha;
}

// GGX normal distribution: alpha^2 / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2), written as
// alpha^2 / (pi ((N.H)^2 alpha^2 + sin^2)^2) with sin^2 = |N x H|^2 from the caller: near
// the peak of a smooth lobe 1 - (N.H)^2 would cancel to a few ulps of rounding noise.
PENUMBRA_FN float ggxD(float nh, float sin2, float alpha) {
    float a2 = alpha * alpha;
    float c = clamp(nh, 0.0f, 1.0f);
    float d = c * c * a2 + max(sin2, 0.0f);
    return nh > 0.0f ? a2 / (kBrdfPi * d * d) : 0.0f;
}

// Smith masking for GGX along one direction with cosine nx to the normal:
// 2 nx / (nx + sqrt(alpha^2 + (1 - alpha^2) nx^2)).
PENUMBRA_FN float ggxSmithG1(float nx, float alpha) {
    float a2 = alpha * alpha;
    float c = max(nx, kBrdfMinCosine);
    return 2.0f * c / (c + sqrt(a2 + (1.0f - a2) * c * c));
}

// The height-correlated Smith term from the one-direction terms g1v, g1l of any D: with
// G1 = 1 / (1 + Lambda), 1 / (1 + Lambda(v) + Lambda(l)) = 1 / (1 / G1(v) + 1 / G1(l) - 1).
PENUMBRA_FN float smithCorrelated(float g1v, float g1l) {
    return 1.0f / (1.0f / g1v + 1.0f / g1l - 1.0f);
}

// Beckmann's distribution, exp(-tan^2 / alpha^2) / (pi alpha^2 cos^4), from N.H and
// sin2 = |N x H|^2; 0 where the exponential underflows (far from the peak, or N.H <= 0),
// before cos^4 could.
PENUMBRA_FN float beckmannD(float nh, float sin2, float alpha) {
    if (nh <= 0.0f) return 0.0f;
    float c2 = nh * nh;
    float a2 = alpha * alpha;
    float x = max(sin2, 0.0f) / (c2 * a2); // tan^2 / alpha^2
    return x < 80.0f ? exp(-x) / (kBrdfPi * a2 * c2 * c2) : 0.0f;
}

// Smith masking for Beckmann along one direction with cosine nx (Walter et al. 2007's
// rational fit of the exact erf form, within 0.35%): a = nx / (alpha sin).
PENUMBRA_FN float beckmannSmithG1(float nx, float alpha) {
    float c = clamp(nx, kBrdfMinCosine, 1.0f);
    float s = sqrt(max(1.0f - c * c, 0.0f));
    if (s * 1.6f * alpha <= c) return 1.0f; // a >= 1.6 (including s = 0)
    float a = c / (alpha * s);
    return (3.535f * a + 2.181f * a * a) / (1.0f + 2.276f * a + 2.577f * a * a);
}

// The Blinn-Phong exponent whose distribution matches GGX's width at this alpha.
PENUMBRA_FN float blinnPhongExponent(float alpha) {
    return max(2.0f / (alpha * alpha) - 2.0f, 0.0f);
}

// The lecture's Blinn-Phong distribution (docs/techniques.md, section 5.2): (e + 2) / (2 pi)
// (N.H)^e; normalised so that D (N.H) integrates to 1 over the hemisphere of half vectors.
// (N.H)^e is evaluated as exp(e ln cos) with ln cos = log(1 - sin^2) / 2 from sin^2 =
// |N x H|^2 (its series where sin^2 is small): e reaches 2e6 for the smoothest surfaces,
// where pow(N.H, e) would multiply N.H's rounding error by e.
PENUMBRA_FN float blinnPhongD(float nh, float sin2, float e) {
    if (nh <= 0.0f) return 0.0f;
    float x = clamp(sin2, 0.0f, 1.0f);
    float lnCos = x < 1e-3f ? -0.5f * x - 0.25f * x * x : 0.5f * log(max(1.0f - x, 1e-30f));
    return (e + 2.0f) / (2.0f * kBrdfPi) * exp(e * lnCos);
}

// The Cook-Torrance geometry term: min(1, 2 (N.H)(N.V) / (V.H), 2 (N.H)(N.L) / (V.H)).
PENUMBRA_FN float cookTorranceG(float nh, float nv, float nl, float vh) {
    float k = 2.0f * max(nh, 0.0f) / max(vh, kBrdfMinCosine);
    return min(1.0f, min(k * max(nv, 0.0f), k * max(nl, 0.0f)));
}

// Schlick's Fresnel: f0 + (1 - f0) (1 - cos)^5, per channel.
PENUMBRA_FN vec3 schlickF(vec3 f0, float cosTheta) {
    float m = 1.0f - clamp(cosTheta, 0.0f, 1.0f);
    float m2 = m * m;
    return f0 + (vec3(1.0f) - f0) * (m2 * m2 * m);
}

// The specular lobe without its Fresnel factor: D G / (4 (N.L)(N.V)). 0 when L or V is
// below the surface. sin2 is |N x H|^2.
PENUMBRA_FN float microfacetLobe(uint model, float alpha, float nh, float sin2, float nv, float nl, float vh) {
    if (nl <= 0.0f || nv <= 0.0f) return 0.0f;
    uint distribution = brdfDistribution(model);
    float d = distribution == kBrdfDistributionBlinnPhong ? blinnPhongD(nh, sin2, blinnPhongExponent(alpha))
              : distribution == kBrdfDistributionBeckmann ? beckmannD(nh, sin2, alpha)
                                                          : ggxD(nh, sin2, alpha);
    uint geometry = brdfGeometry(model);
    float g;
    if (geometry == kBrdfGeometryCookTorrance) {
        g = cookTorranceG(nh, nv, nl, vh);
    } else {
        bool ggx = distribution == kBrdfDistributionGgx; // else Beckmann's
        float gv = ggx ? ggxSmithG1(nv, alpha) : beckmannSmithG1(nv, alpha);
        float gl = ggx ? ggxSmithG1(nl, alpha) : beckmannSmithG1(nl, alpha);
        g = geometry == kBrdfGeometrySmith ? gv * gl : smithCorrelated(gv, gl);
    }
    return d * g / (4.0f * max(nl, kBrdfMinCosine) * max(nv, kBrdfMinCosine));
}

// A surface as the BRDF sees it, after textures. 44 bytes.
struct BrdfSurface {
    vec3 baseColor; // linear
    float metallic;
    vec3 specularColor; // KHR_materials_specular colour (linear)
    float roughness;
    float specularWeight; // KHR_materials_specular factor: 0 leaves Lambert alone
    uint model;           // kBrdf*
    // Multiple-scattering compensation (off at 0): 1 / E - 1, with E the lobe's directional
    // albedo for a white surface at this point's N.V (the split sum's table, a + b). The lobe
    // is scaled by 1 + F0 (1 / E - 1) per channel (Fdez-Aguera 2019; Turquin 2019): the energy
    // that single scattering loses among the facets, given back in the lobe's own shape. It
    // depends on N.V only, so a compensated BRDF is not reciprocal.
    float energyBoost;
};
PENUMBRA_GPU_SIZE(BrdfSurface, 44);

// The switch normal strategy's surface: Lambert of the base colour (a metal's is its F0).
PENUMBRA_FN BrdfSurface lambertOf(BrdfSurface s) {
    s.metallic = 0.0f;
    s.specularWeight = 0.0f;
    return s;
}

// The compensation's 1 / E - 1 from E; E under 1e-3 (a grazing view of a rough lobe) counts
// as 1e-3, where the boost of 999 is already beyond what any table resolves.
PENUMBRA_FN float brdfEnergyBoost(float directionalAlbedo) {
    return 1.0f / clamp(directionalAlbedo, 1e-3f, 1.0f) - 1.0f;
}

// glTF's metallic-roughness BRDF (Appendix B.3, dielectric IOR 1.5 so f0 = 0.04):
//   dielectric = (1 - w max(F_d)) baseColor / pi + w F_d lobe,  F_d = Schlick(min(0.04 specularColor, 1))
//   metal      = Schlick(baseColor) lobe
//   f          = mix(dielectric, metal, metallic)
// n, v, l unit length; v and l point away from the surface.
PENUMBRA_FN vec3 materialBrdf(BrdfSurface s, vec3 n, vec3 v, vec3 l) {
    float nl = dot(n, l);
    float nv = dot(n, v);
    if (nl <= 0.0f || nv <= 0.0f) return vec3(0.0f);
    vec3 hs = v + l;
    float hl = length(hs);
    vec3 h = hl > 0.0f ? hs / hl : n; // v = -l cannot happen with both above the surface
    float nh = dot(n, h);
    vec3 nxh = cross(n, h);
    // V.H and L.H are equal but round differently (and a fused multiply-add reorders them):
    // their mean is the same number whichever way round v and l come, so f is reciprocal to
    // the bit.
    float vh = 0.5f * (dot(v, h) + dot(l, h));
    float lobe = brdfIsMirror(s.roughness)
                     ? 0.0f // a delta: sampled, never evaluated
                     : microfacetLobe(s.model, brdfAlpha(s.roughness), nh, dot(nxh, nxh), nv, nl, vh);
    vec3 f0d = min(vec3(0.04f) * s.specularColor, vec3(1.0f));
    vec3 fd = schlickF(f0d, vh) * s.specularWeight;
    float fdMax = max(fd.x, max(fd.y, fd.z));
    // (1 + F0 x 0 is exactly 1: compensation off changes no bit.)
    vec3 dielectric =
        (1.0f - fdMax) * s.baseColor / kBrdfPi + fd * lobe * (vec3(1.0f) + f0d * s.specularWeight * s.energyBoost);
    vec3 metal = schlickF(s.baseColor, vh) * lobe * (vec3(1.0f) + s.baseColor * s.energyBoost);
    return mix(dielectric, metal, clamp(s.metallic, 0.0f, 1.0f));
}

// materialBrdf of a Lambert surface (metallic 0, specularWeight 0), to the bit: what a
// kernel that knows its surfaces are Lambert runs instead (the specular lobe's code costs
// every lane on lavapipe, taken or not).
PENUMBRA_FN vec3 lambertBrdf(BrdfSurface s, vec3 n, vec3 v, vec3 l) {
    if (dot(n, l) <= 0.0f || dot(n, v) <= 0.0f) return vec3(0.0f);
    return s.baseColor / kBrdfPi;
}

// What the mirror lobe reflects of the light from the mirror direction, at N.V = nv (the
// half vector is n): the weight of a mirror sample, the delta's integral over directions.
PENUMBRA_FN vec3 mirrorReflectance(BrdfSurface s, float nv) {
    vec3 fd = schlickF(min(vec3(0.04f) * s.specularColor, vec3(1.0f)), nv) * s.specularWeight;
    return mix(fd, schlickF(s.baseColor, nv), clamp(s.metallic, 0.0f, 1.0f));
}

PENUMBRA_GPU_END
#endif
