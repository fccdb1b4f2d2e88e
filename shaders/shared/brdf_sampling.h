// Sampling routines matched to shared/brdf.h's materialBrdf, with their pdfs, for the path
// tracer: every lobe has a sampler and the pdf of exactly that sampler (docs/techniques.md,
// section 5.6).
//   diffuse:      cosine-weighted hemisphere about n, pdf cos / pi;
//   GGX:          the distribution of visible normals (Heitz 2018), pdf D G1(v) / (4 N.V);
//   Blinn-Phong:  half vectors with pdf D (N.H), cos theta_h = (1 - u)^(1 / (e + 2)),
//                 pdf D (N.H) / (4 V.H).
// The material samples one lobe, chosen by an estimate of its share of the reflected light,
// and reports the mixture pdf (the one-sample estimator f cos / pdf needs it; so does MIS).
// A specular sample can fall below the surface (a lobe's tail, or a Blinn-Phong half vector
// facing away from v): there the BRDF is 0 and the pdf is defined as 0, so the caller drops
// the sample. Above the surface the pdf is the sampler's density, which therefore integrates
// to 1 minus the chance of falling below. (Below, the density would have to be evaluated from
// v + l, which cancels near l = -v where it is infinite.) n, v unit, v toward the viewer; the
// frame is built from n alone.
#ifndef PENUMBRA_SHARED_BRDF_SAMPLING_H
#define PENUMBRA_SHARED_BRDF_SAMPLING_H
#include "shared/brdf.h"
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

// An orthonormal basis (t, b, n) for unit n, continuous except where n.z = -1 flips sign
// (Duff et al. 2017).
PENUMBRA_FN void orthonormalBasis(vec3 n, PENUMBRA_OUT(vec3) t, PENUMBRA_OUT(vec3) b) {
    float s = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (s + n.z);
    float c = n.x * n.y * a;
    t = vec3(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
    b = vec3(c, s + n.y * n.y * a, -n.y);
}

// A cosine-weighted direction about +z from u in [0, 1)^2.
PENUMBRA_FN vec3 cosineHemisphere(vec2 u) {
    float r = sqrt(u.x);
    float phi = 2.0f * kBrdfPi * u.y;
    return vec3(r * cos(phi), r * sin(phi), sqrt(max(1.0f - u.x, 0.0f)));
}

// A GGX visible normal for the local view direction v (v.z > 0) and alpha, from u in [0, 1)^2.
PENUMBRA_FN vec3 ggxVisibleNormal(vec3 v, float alpha, vec2 u) {
    vec3 vh = normalize(vec3(alpha * v.x, alpha * v.y, v.z));
    float lensq = vh.x * vh.x + vh.y * vh.y;
    vec3 t1 = lensq > 0.0f ? vec3(-vh.y, vh.x, 0.0f) * (1.0f / sqrt(lensq)) : vec3(1.0f, 0.0f, 0.0f);
    vec3 t2 = cross(vh, t1);
    float r = sqrt(u.x);
    float phi = 2.0f * kBrdfPi * u.y;
    float p1 = r * cos(phi);
    float p2 = r * sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * sqrt(max(1.0f - p1 * p1, 0.0f)) + s * p2;
    vec3 nh = p1 * t1 + p2 * t2 + sqrt(max(1.0f - p1 * p1 - p2 * p2, 0.0f)) * vh;
    return normalize(vec3(alpha * nh.x, alpha * nh.y, max(nh.z, 0.0f)));
}

// A Blinn-Phong half vector about +z for exponent e, pdf D (N.H), from u in [0, 1)^2. The
// cosine is exp(a), a = ln(1 - u.x) / (e + 2), and the sine from 1 - exp(2a) by its series
// where a is small: e reaches 2e6, where 1 - cos^2 would be rounding noise.
PENUMBRA_FN vec3 blinnPhongHalfVector(float e, vec2 u) {
    float a = log(max(1.0f - u.x, 1e-30f)) / (e + 2.0f);
    float cosH = exp(a);
    float sin2 = a > -1e-3f ? -2.0f * a * (1.0f + a + (2.0f / 3.0f) * a * a) : 1.0f - exp(2.0f * a);
    float sinH = sqrt(clamp(sin2, 0.0f, 1.0f));
    float phi = 2.0f * kBrdfPi * u.y;
    return vec3(sinH * cos(phi), sinH * sin(phi), cosH);
}

// A Beckmann half vector about +z, pdf D (N.H), from u in [0, 1)^2: tan^2 = -alpha^2 ln(1 - u.x)
// (Walter et al. 2007), its cosine and sine without cancellation.
PENUMBRA_FN vec3 beckmannHalfVector(float alpha, vec2 u) {
    float tan2 = -alpha * alpha * log(max(1.0f - u.x, 1e-30f));
    float cosH = 1.0f / sqrt(1.0f + tan2);
    float sinH = sqrt(tan2) * cosH;
    float phi = 2.0f * kBrdfPi * u.y;
    return vec3(sinH * cos(phi), sinH * sin(phi), cosH);
}

// The probability with which sampleMaterial picks the specular lobe: the lobe's estimated
// share (at normal incidence) of what the surface reflects.
PENUMBRA_FN float specularLobeProbability(BrdfSurface s) {
    vec3 f0 = min(vec3(0.04f) * s.specularColor, vec3(1.0f)) * s.specularWeight;
    float f0Max = max(f0.x, max(f0.y, f0.z));
    float m = clamp(s.metallic, 0.0f, 1.0f);
    float specular = mix(0.2126f * f0.x + 0.7152f * f0.y + 0.0722f * f0.z, 1.0f, m);
    vec3 base = s.baseColor;
    float diffuse = (1.0f - m) * (1.0f - f0Max) * (0.2126f * base.x + 0.7152f * base.y + 0.0722f * base.z);
    float total = specular + diffuse;
    return total > 0.0f ? specular / total : 0.5f;
}

// The specular lobe's pdf of l above the surface, from the half vector h of v and l: its
// cosines with n and v (V.H > 0 there) and sin2 = |N x H|^2.
PENUMBRA_FN float specularLobePdf(uint model, float alpha, float nh, float sin2, float nv, float vh) {
    if (nh <= 0.0f || nv <= 0.0f || vh <= 0.0f) return 0.0f;
    uint distribution = brdfDistribution(model); // the sampler is the D's, whatever the G
    if (distribution == kBrdfDistributionBlinnPhong)
        return blinnPhongD(nh, sin2, blinnPhongExponent(alpha)) * nh / (4.0f * vh);
    if (distribution == kBrdfDistributionBeckmann) return beckmannD(nh, sin2, alpha) * nh / (4.0f * vh);
    return ggxD(nh, sin2, alpha) * ggxSmithG1(nv, alpha) / (4.0f * nv); // visible normals
}

// The pdf with which sampleMaterial returns l (solid angle), for l above the surface; 0 below.
PENUMBRA_FN float materialPdf(BrdfSurface s, vec3 n, vec3 v, vec3 l) {
    float nv = dot(n, v);
    float nl = dot(n, l);
    if (nv <= 0.0f || nl <= 0.0f) return 0.0f;
    float pSpecular = specularLobeProbability(s);
    float diffuse = nl / kBrdfPi;
    vec3 hs = v + l;
    float hl = length(hs);
    float specular = 0.0f;
    if (hl > 0.0f) {
        vec3 h = hs / hl;
        vec3 nxh = cross(n, h);
        if (!brdfIsMirror(s.roughness)) // a mirror's delta has no density
            specular = specularLobePdf(s.model, brdfAlpha(s.roughness), dot(n, h), dot(nxh, nxh), nv, dot(v, h));
    }
    return (1.0f - pSpecular) * diffuse + pSpecular * specular;
}

// materialPdf of a Lambert surface with some base colour (specularLobeProbability 0), to the bit.
PENUMBRA_FN float lambertPdf(vec3 n, vec3 v, vec3 l) {
    float nl = dot(n, l);
    if (dot(n, v) <= 0.0f || nl <= 0.0f) return 0.0f;
    return nl / kBrdfPi;
}

// A direction from the material's lobes and what it carries: the estimator's factor
// f cos / pdf for a lobe with a density, the reflectance over the choice's probability for
// the mirror's delta (delta true, pdf that probability: a discrete choice, not a density,
// so MIS and light samples leave it alone).
struct MaterialSample {
    vec3 l;
    float pdf; // materialPdf's, or the mirror's probability when delta; 0: no sample
    vec3 weight;
    bool delta;
};

// A sample for view v from u in [0, 1)^3 (u.x picks the lobe): l falls below the surface
// with pdf 0 (and weight 0); v below the surface gives l = n, pdf 0.
PENUMBRA_FN MaterialSample sampleMaterialWeighted(BrdfSurface s, vec3 n, vec3 v, vec3 u) {
    MaterialSample r;
    r.l = n;
    r.pdf = 0.0f;
    r.weight = vec3(0.0f);
    r.delta = false;
    // v should be unit length; one that is zero, denormal or a little long still gives a
    // finite answer (a denormal v would otherwise reach the visible-normal frame as 0 / 0).
    // One that is unit within rounding is used as it is, so that the weight is the very f cos /
    // pdf an evaluation of the same v and l gives (at grazing angles a smooth lobe's D moves by
    // 1e-3 when v moves by an ulp).
    float vv = dot(v, v);
    if (!(vv > 1e-30f)) return r;
    if (abs(vv - 1.0f) > 1e-6f) v = v * (1.0f / sqrt(vv));
    float nv = dot(n, v);
    if (nv <= 0.0f) return r;
    float pSpecular = specularLobeProbability(s);
    vec3 l;
    if (u.x < pSpecular && brdfIsMirror(s.roughness)) {
        r.l = normalize(2.0f * nv * n - v);
        r.pdf = pSpecular;
        r.weight = mirrorReflectance(s, nv) / pSpecular;
        r.delta = true;
        return r;
    }
    vec3 t, b;
    orthonormalBasis(n, t, b);
    if (u.x < pSpecular) {
        float alpha = brdfAlpha(s.roughness);
        vec3 vLocal = vec3(dot(v, t), dot(v, b), nv);
        uint distribution = brdfDistribution(s.model);
        vec3 h = distribution == kBrdfDistributionBlinnPhong
                     ? blinnPhongHalfVector(blinnPhongExponent(alpha), vec2(u.y, u.z))
                 : distribution == kBrdfDistributionBeckmann ? beckmannHalfVector(alpha, vec2(u.y, u.z))
                                                             : ggxVisibleNormal(vLocal, alpha, vec2(u.y, u.z));
        vec3 hw = h.x * t + h.y * b + h.z * n;
        l = 2.0f * dot(v, hw) * hw - v;
    } else {
        vec3 c = cosineHemisphere(vec2(u.y, u.z));
        l = c.x * t + c.y * b + c.z * n;
    }
    r.l = normalize(l);
    r.pdf = materialPdf(s, n, v, r.l);
    if (r.pdf > 0.0f) r.weight = materialBrdf(s, n, v, r.l) * dot(n, r.l) / r.pdf;
    return r;
}

// sampleMaterialWeighted of a Lambert surface with some base colour (specularLobeProbability
// 0: a black one's is 1/2, so the lobe choice differs there, with weight 0 either way), to the bit.
PENUMBRA_FN MaterialSample sampleLambertWeighted(BrdfSurface s, vec3 n, vec3 v, vec3 u) {
    MaterialSample r;
    r.l = n;
    r.pdf = 0.0f;
    r.weight = vec3(0.0f);
    r.delta = false;
    float vv = dot(v, v);
    if (!(vv > 1e-30f)) return r;
    if (abs(vv - 1.0f) > 1e-6f) v = v * (1.0f / sqrt(vv));
    float nv = dot(n, v);
    if (nv <= 0.0f) return r;
    vec3 t, b;
    orthonormalBasis(n, t, b);
    vec3 c = cosineHemisphere(vec2(u.y, u.z));
    r.l = normalize(c.x * t + c.y * b + c.z * n);
    r.pdf = lambertPdf(n, v, r.l);
    if (r.pdf > 0.0f) r.weight = lambertBrdf(s, n, v, r.l) * dot(n, r.l) / r.pdf;
    return r;
}

// The direction alone and its pdf: materialPdf's, or 0 when v or l is below the surface
// (l = n for v below) and for the mirror's delta, which has no density (its weight is
// sampleMaterialWeighted's).
PENUMBRA_FN vec3 sampleMaterial(BrdfSurface s, vec3 n, vec3 v, vec3 u, PENUMBRA_OUT(float) pdf) {
    MaterialSample m = sampleMaterialWeighted(s, n, v, u);
    pdf = m.delta ? 0.0f : m.pdf;
    return m.l;
}

PENUMBRA_GPU_END
#endif
