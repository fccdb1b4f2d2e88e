// Tangent-space normal mapping (glTF 2.0 3.9.3: +X right, +Y up in the image, +Z out of the
// surface; the bitangent is cross(normal, tangent) * tangent.w) and the shading-normal
// strategies `--normal-strategy` selects (docs/techniques.md, section 4). Shared by the raster pass,
// the path tracer and the CPU tests.
#ifndef PENUMBRA_SHARED_NORMAL_MAPPING_H
#define PENUMBRA_SHARED_NORMAL_MAPPING_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

const uint kNormalStrategyNone = 0u;   // the mapped normal as it is, even facing away from the viewer
const uint kNormalStrategyFlip = 1u;   // a mapped normal facing away from the viewer is mirrored to face it
const uint kNormalStrategyKeller = 2u; // bent so the mirror direction stays above the surface (Keller et al. 2017)
const uint kNormalStrategySwitch = 3u; // where the mapped normal fails, a Lambert lobe about the geometric normal
// Microfacet-based normal mapping (shared/microfacet_normal_mapping.h) in the path tracer;
// the raster, whose split sum has no two-facet form, shades it as the Keller bend.
const uint kNormalStrategyMicrofacet = 4u;

// The smallest elevation (cosine to the geometric normal) the Keller bend leaves the
// reflected view direction at.
const float kNormalKellerMinCosine = 0.01f;

// A texel of a normal texture (linear, [0, 1]) as a unit tangent-space normal, x and y
// scaled by normalTexture.scale (glTF: normalize((2 t - 1) * (scale, scale, 1))).
PENUMBRA_FN vec3 tangentSpaceNormal(vec3 texel, float scale) {
    vec3 t = texel * 2.0f - vec3(1.0f);
    vec3 n = vec3(t.x * scale, t.y * scale, t.z);
    float len = length(n);
    return len > 1e-20f ? n / len : vec3(0.0f, 0.0f, 1.0f);
}

// The tangent-space normal ts in the frame of the unit normal n and tangent (xyz, w =
// handedness). A tangent parallel to n (or zero) leaves n unchanged.
PENUMBRA_FN vec3 applyTangentSpace(vec3 n, vec4 tangent, vec3 ts) {
    vec3 t = vec3(tangent) - n * dot(n, vec3(tangent)); // Gram-Schmidt: interpolation tilts it
    float tl = length(t);
    if (!(tl > 1e-20f)) return n;
    t = t / tl;
    vec3 b = cross(n, t) * (tangent.w < 0.0f ? -1.0f : 1.0f);
    vec3 m = t * ts.x + b * ts.y + n * ts.z;
    float ml = length(m);
    return ml > 1e-20f ? m / ml : n;
}

// Switch: whether the mapped normal ns fails for view v over ng, so that the surface is
// shaded as Lambert about ng instead: v below ns, or v's mirror direction about ns below the
// geometric surface (where a specular lobe about ns would reflect into the surface).
PENUMBRA_FN bool normalMapSwitchesToDiffuse(vec3 ns, vec3 ng, vec3 v) {
    float c = dot(ns, v);
    return c <= 0.0f || dot(ng, 2.0f * c * ns - v) < 0.0f;
}

// The shading normal for view direction v (unit, toward the viewer) over geometric normal
// ng (unit, on the viewer's side), from the mapped normal ns.
//   Flip: if ns faces away from v, mirror it in the plane perpendicular to v.
//   Keller: if the mirror direction of v about ns falls below the surface (or grazes it),
//   lift it to a cosine of 2 alpha above it (the reflected lobe's half-width for the lobe's
//   alpha, at least kNormalKellerMinCosine, at most 0.5) and take the half vector of v and
//   it: a glossy lobe about the bent normal then stays mostly above the surface too. (Lifting
//   only to the minimum left the issue-6 hard case, roughness 0.3, with pixels at 0.32; 2
//   alpha raises its darkest to 0.78, tests/render/normal_strategy_test.cpp.)
//   Switch: where the mapped normal fails (below), the geometric normal, and the caller shades
//   Lambert.
PENUMBRA_FN vec3 shadingNormal(uint strategy, vec3 ns, vec3 ng, vec3 v, float alpha) {
    if (strategy == kNormalStrategySwitch) return normalMapSwitchesToDiffuse(ns, ng, v) ? ng : ns;
    if (strategy == kNormalStrategyFlip) {
        float c = dot(ns, v);
        return c < 0.0f ? normalize(ns - 2.0f * c * v) : ns;
    }
    if (strategy == kNormalStrategyKeller || strategy == kNormalStrategyMicrofacet) {
        vec3 r = 2.0f * dot(ns, v) * ns - v; // v mirrored about ns
        float a = dot(ng, r);
        float floorCos = min(clamp(2.0f * alpha, kNormalKellerMinCosine, 0.5f), max(dot(ng, v), 0.0f));
        if (a >= floorCos) return ns;
        vec3 lifted = normalize(r + (floorCos - a) * ng);
        vec3 h = v + lifted;
        float hl = length(h);
        return hl > 1e-20f ? h / hl : ng;
    }
    return ns;
}

PENUMBRA_GPU_END
#endif
