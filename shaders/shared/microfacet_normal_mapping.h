// Microfacet-based normal mapping (Schuessler et al. 2017), the `--normal-strategy
// microfacet` of shared/normal_mapping.h: the shaded point is a microsurface of two facets
// over the geometric normal ng, the perturbed facet wp (the mapped normal, with the material's
// BRDF) and the tangent facet wt (a wall perpendicular to the surface, facing away from wp's
// tilt, a perfect mirror), sized so that together they project onto the surface exactly. Light
// reaches the facets, scatters and leaves with the probabilities of that geometry, so nothing
// leaves below the surface and nothing is created: the fringes and the bright rims that
// shading normals give cannot happen.
//   lambdaP(w) = <w, wp>+ / (<w, wp>+ + <w, wt>+ sin(wp))   the chance that a ray from w meets wp
//   G1(w)      = min(1, <w, ng>+ <wp, ng> / (<w, wp>+ + <w, wt>+ sin(wp)))   it leaves unmasked
//   H(w)       = w - 2 <w, wt> wt                                     the tangent facet's mirror
// A ray entering meets wp (lambdaP) or wt; a ray leaving wp that is masked meets wt (facets of
// one kind are parallel), and one leaving wt meets wp; so a path alternates between them until
// it leaves. The sampler walks the whole path (up to kMicrofacetMaxVisits visits of wp). The
// paths that visit wp once (wp; wp wt; wt wp; wt wp wt) have a closed form, which evaluation
// sums for light samples:
//   f <l, ng> = lambdaP(v) f_p(v, l) <l, wp> G1(l)
//             + lambdaP(v) f_p(v, H(l)) <H(l), wp> (1 - G1(H(l))) G1(l)
//             + (1 - lambdaP(v)) f_p(H(v), l) <l, wp> G1(l)
//             + (1 - lambdaP(v)) f_p(H(v), H(l)) <H(l), wp> (1 - G1(H(l))) G1(l)
// (the H(l) terms where l can leave wt, <l, wt> > 0). Paths that visit wp twice or more have
// no closed form: the sampler marks them `delta` (no light sample covers them), so they count
// in full when they find light, and MIS weighs only the once-visiting paths, whose density
// microfacetNormalPdf approximates by the lobes' densities over the four paths (any density the
// light and material samples share keeps MIS unbiased). In deep grooves (80-degree tilts seen
// at grazing angles) most light needs several visits: a white metal stays white there.
// Shared by the path tracer and the tests.
#ifndef PENUMBRA_SHARED_MICROFACET_NORMAL_MAPPING_H
#define PENUMBRA_SHARED_MICROFACET_NORMAL_MAPPING_H
#include "shared/brdf_sampling.h"
#include "shared/compat.h"
#include "shared/random.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

// The two facets over ng (unit, on the viewer's side) for the mapped normal ns (unit).
struct MicrofacetNormalFrame {
    vec3 wp;    // the perturbed facet: ns, or ng where ns is below the surface
    float cosP; // <wp, ng>
    vec3 wt;    // the tangent facet, perpendicular to ng; unused when sinP is 0
    float sinP; // sin of the angle between wp and ng; 0: one flat facet
};

PENUMBRA_FN MicrofacetNormalFrame microfacetNormalFrame(vec3 ns, vec3 ng) {
    MicrofacetNormalFrame f;
    f.wp = ns;
    f.cosP = dot(ns, ng);
    // A mapped normal at or below the surface has no two-facet surface to stand for.
    if (!(f.cosP > 1e-4f)) {
        f.wp = ng;
        f.cosP = 1.0f;
    }
    vec3 tangential = f.cosP * ng - f.wp; // ng's side of wp, along the surface
    float tl = length(tangential);
    f.sinP = tl > 1e-6f ? min(tl, 1.0f) : 0.0f;
    f.wt = f.sinP > 0.0f ? tangential / tl : ng;
    return f;
}

PENUMBRA_FN float microfacetLambdaP(MicrofacetNormalFrame f, vec3 w) {
    float p = max(dot(w, f.wp), 0.0f);
    float t = max(dot(w, f.wt), 0.0f) * f.sinP;
    return p + t > 0.0f ? p / (p + t) : 1.0f;
}

PENUMBRA_FN float microfacetG1(MicrofacetNormalFrame f, vec3 ng, vec3 w) {
    float g = max(dot(w, ng), 0.0f);
    float p = max(dot(w, f.wp), 0.0f);
    float t = max(dot(w, f.wt), 0.0f) * f.sinP;
    return p + t > 0.0f ? min(1.0f, g * f.cosP / (p + t)) : 0.0f;
}

PENUMBRA_FN vec3 microfacetMirror(MicrofacetNormalFrame f, vec3 w) {
    return w - 2.0f * dot(w, f.wt) * f.wt;
}

// f_p(a, b) <b, wp>: the material on the perturbed facet, with its cosine.
PENUMBRA_FN vec3 perturbedFacetCos(BrdfSurface s, MicrofacetNormalFrame f, vec3 a, vec3 b) {
    float c = dot(b, f.wp);
    return c > 0.0f ? materialBrdf(s, f.wp, a, b) * c : vec3(0.0f);
}

// At most this many visits of the perturbed facet per walk; a path still inside is dropped.
const uint kMicrofacetMaxVisits = 64u;

// f <l, ng> over the paths that visit wp once (0 for l or v below ng).
PENUMBRA_FN vec3 microfacetNormalBrdfCos(BrdfSurface s, MicrofacetNormalFrame f, vec3 ng, vec3 v, vec3 l) {
    if (dot(l, ng) <= 0.0f || dot(v, ng) <= 0.0f) return vec3(0.0f);
    float g = microfacetG1(f, ng, l);
    float lp = microfacetLambdaP(f, v);
    vec3 sum = lp * perturbedFacetCos(s, f, v, l);
    if (f.sinP > 0.0f) {
        vec3 vm = microfacetMirror(f, v);
        if (lp < 1.0f) sum += (1.0f - lp) * perturbedFacetCos(s, f, vm, l);
        if (dot(l, f.wt) > 0.0f) { // l can leave the tangent facet, reached from wp
            vec3 lm = microfacetMirror(f, l);
            vec3 viaTangent = lp * perturbedFacetCos(s, f, v, lm);
            if (lp < 1.0f) viaTangent += (1.0f - lp) * perturbedFacetCos(s, f, vm, lm);
            sum += viaTangent * (1.0f - microfacetG1(f, ng, lm));
        }
    }
    return sum * g;
}

// The density MIS uses for the once-visiting paths: the lobes' densities over the four.
PENUMBRA_FN float microfacetNormalPdf(BrdfSurface s, MicrofacetNormalFrame f, vec3 ng, vec3 v, vec3 l) {
    if (dot(l, ng) <= 0.0f || dot(v, ng) <= 0.0f) return 0.0f;
    float lp = microfacetLambdaP(f, v);
    vec3 vm = microfacetMirror(f, v);
    float pdf = lp * materialPdf(s, f.wp, v, l);
    if (f.sinP > 0.0f) {
        if (lp < 1.0f) pdf += (1.0f - lp) * materialPdf(s, f.wp, vm, l);
        if (dot(l, f.wt) > 0.0f) {
            vec3 lm = microfacetMirror(f, l);
            pdf += lp * materialPdf(s, f.wp, v, lm);
            if (lp < 1.0f) pdf += (1.0f - lp) * materialPdf(s, f.wp, vm, lm);
        }
    }
    return pdf;
}

// One walk over the microsurface for view v (above ng): the direction that leaves, its weight
// (the walk's throughput: an unbiased estimate of f <l, ng> / pdf over all paths) and, for a
// path that visited wp once, microfacetNormalPdf's density; a longer path, or one whose
// material sample was the mirror's delta, is `delta` (pdf then positive but not a density).
// u in [0, 1)^3 is the first material sample's; the walk's other numbers come from random4
// groups group0, group0 + 1, ... of this pixel and sample. pdf 0: nothing leaves.
PENUMBRA_FN MaterialSample sampleMicrofacetNormal(BrdfSurface s, MicrofacetNormalFrame f, vec3 ng, vec3 v, vec3 u,
                                                  uint seed, uvec2 pixel, uint sampleIndex, uint group0) {
    MaterialSample r;
    r.l = ng;
    r.pdf = 0.0f;
    r.weight = vec3(0.0f);
    r.delta = false;
    vec4 w = random4(seed, pixel, sampleIndex, group0);
    bool tangentFirst = f.sinP > 0.0f && w.x >= microfacetLambdaP(f, v);
    vec3 from = tangentFirst ? microfacetMirror(f, v) : v; // toward where the light goes, seen from wp
    vec3 throughput = vec3(1.0f);
    bool delta = false;
    for (uint visit = 0u; visit < kMicrofacetMaxVisits; ++visit) {
        vec3 uv = u;
        if (visit > 0u) {
            vec4 x = random4(seed, pixel, sampleIndex, group0 + 2u * visit);
            uv = vec3(x);
            vec4 y = random4(seed, pixel, sampleIndex, group0 + 2u * visit + 1u);
            w = vec4(w.x, x.w, y.x, y.y);
        }
        MaterialSample m = sampleMaterialWeighted(s, f.wp, from, uv);
        if (!(m.pdf > 0.0f)) return r;
        throughput *= m.weight;
        delta = delta || m.delta || visit > 0u;
        vec3 leaving = m.l;
        if (w.y < microfacetG1(f, ng, leaving)) { // leaves from wp
            r.l = leaving;
        } else if (f.sinP > 0.0f) { // meets wt, mirrors, and leaves or meets wp again
            leaving = microfacetMirror(f, leaving);
            if (!(w.z < microfacetG1(f, ng, leaving))) {
                from = -leaving; // seen from wp, back along the ray
                continue;
            }
            r.l = leaving;
        } else {
            return r; // one flat facet: a masked ray has nowhere to go
        }
        if (dot(r.l, ng) <= 0.0f || !(max(throughput.x, max(throughput.y, throughput.z)) > 0.0f)) return r;
        r.weight = throughput;
        r.delta = delta;
        r.pdf = delta ? 1.0f : microfacetNormalPdf(s, f, ng, v, r.l);
        if (!(r.pdf > 0.0f)) { // a once-visiting path the approximate density misses: count it in full
            r.pdf = 1.0f;
            r.delta = true;
        }
        return r;
    }
    return r;
}

PENUMBRA_GPU_END
#endif
