// Tone mapping: linear radiance (after exposure) to [0, 1] display-referred linear values,
// before the output encoding. Shared by the encode pass and the CPU tests
// (docs/techniques.md, section 1.3, has every formula and where it comes from).
//   none:        clamp to [0, 1] (what an 8-bit target does anyway)
//   reinhard:    x / (1 + x) per channel (Reinhard et al. 2002, the simple global operator)
//   aces:        Narkowicz's 2015 fit of the ACES filmic curve,
//                x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), clamped to [0, 1]
//   pbr-neutral: the Khronos PBR Neutral tone mapper (2024), made for glTF product shots:
//                base colours stay as they are up to a highlight compression that starts at
//                0.8 - 0.04, with a desaturation of 0.15 toward white
//   agx:         AgX's base look (Sobotka; as in Blender 4.0 and Filament): Rec. 2020, the
//                inset matrix, log2 over [-12.47393, 4.026069] EV, the sigmoid's polynomial
//                fit, the outset matrix, then back to linear Rec. 709
#ifndef PENUMBRA_SHARED_TONEMAP_H
#define PENUMBRA_SHARED_TONEMAP_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// Matching penumbra::Tonemap.
const uint kTonemapNone = 0u;
const uint kTonemapReinhard = 1u;
const uint kTonemapAces = 2u;
const uint kTonemapPbrNeutral = 3u;
const uint kTonemapAgx = 4u;

// Khronos PBR Neutral of a non-negative linear Rec. 709 colour. A toe offset f (x - 6.25 x^2
// below x = 0.08, then 0.04, x the smallest channel: glTF's F0 of 0.04 taken off) moves every
// colour down alike; where the largest channel p of the result stays below 0.76 that is all.
// Above it p is compressed to 1 - 0.24^2 / (p - 0.52), and the colour mixed toward that grey
// by 1 - 1 / (0.15 (p - p') + 1).
PENUMBRA_FN vec3 tonemapPbrNeutral(vec3 c) {
    const float kStartCompression = 0.8f - 0.04f;
    const float kDesaturation = 0.15f;
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    vec3 v = c - vec3(offset);
    float peak = max(v.r, max(v.g, v.b));
    if (peak < kStartCompression) return v;
    const float d = 1.0f - kStartCompression;
    float newPeak = 1.0f - d * d / (peak + d - kStartCompression);
    v *= newPeak / peak;
    float g = 1.0f - 1.0f / (kDesaturation * (peak - newPeak) + 1.0f);
    return mix(v, vec3(newPeak), g);
}

// AgX's log2 range around middle grey 0.18: 2^-10 and 2^6.5 times 0.18.
const float kAgxMinEv = -12.47393f;
const float kAgxMaxEv = 4.026069f;

// The polynomial fit of AgX's base sigmoid over the log-encoded [0, 1] (its display values).
PENUMBRA_FN vec3 agxContrast(vec3 x) {
    vec3 x2 = x * x;
    vec3 x4 = x2 * x2;
    return 15.5f * x4 * x2 - 40.14f * x4 * x + 31.96f * x4 - 6.868f * x2 * x + 0.4298f * x2 + 0.1191f * x -
           vec3(0.00232f);
}

// AgX, base look, of a non-negative linear Rec. 709 colour. The matrices are written by
// columns, as GLSL's and GLM's constructors take them.
PENUMBRA_FN vec3 tonemapAgx(vec3 c) {
    // Linear Rec. 709 to linear Rec. 2020 (both D65), and back.
    const mat3 rec2020FromRec709 =
        mat3(vec3(0.6274039f, 0.0690973f, 0.0163914f), vec3(0.3292830f, 0.9195404f, 0.0880133f),
             vec3(0.0433131f, 0.0113623f, 0.8955953f));
    const mat3 rec709FromRec2020 =
        mat3(vec3(1.6604910f, -0.1245505f, -0.0181508f), vec3(-0.5876411f, 1.1328999f, -0.1005789f),
             vec3(-0.0728499f, -0.0083494f, 1.1187297f));
    // AgX's inset (primaries pulled toward white) and outset, the inverse of its published
    // outset-inverse matrix; both keep greys grey.
    const mat3 inset = mat3(vec3(0.856627153315983f, 0.137318972929847f, 0.11189821299995f),
                            vec3(0.0951212405381588f, 0.761241990602591f, 0.0767994186031903f),
                            vec3(0.0482516061458583f, 0.101439036467562f, 0.811302368396859f));
    const mat3 outset = mat3(vec3(1.1271005818144368f, -0.1413297634984383f, -0.14132976349843826f),
                             vec3(-0.11060664309660323f, 1.157823702216272f, -0.11060664309660294f),
                             vec3(-0.016493938717834573f, -0.016493938717834257f, 1.2519364065950405f));
    vec3 v = inset * (rec2020FromRec709 * c);
    v = clamp((log2(max(v, vec3(1e-10f))) - vec3(kAgxMinEv)) / (kAgxMaxEv - kAgxMinEv), vec3(0.0f), vec3(1.0f));
    v = agxContrast(v);
    v = pow(max(outset * v, vec3(0.0f)), vec3(2.2f)); // the sigmoid's display values, linearised
    return clamp(rec709FromRec2020 * v, vec3(0.0f), vec3(1.0f));
}

PENUMBRA_FN vec3 tonemap(uint op, vec3 c) {
    vec3 x = max(c, vec3(0.0f));
    if (op == kTonemapReinhard) return x / (vec3(1.0f) + x);
    if (op == kTonemapAces)
        return clamp(x * (2.51f * x + vec3(0.03f)) / (x * (2.43f * x + vec3(0.59f)) + vec3(0.14f)), vec3(0.0f),
                     vec3(1.0f));
    if (op == kTonemapPbrNeutral) return tonemapPbrNeutral(x);
    if (op == kTonemapAgx) return tonemapAgx(x);
    return clamp(x, vec3(0.0f), vec3(1.0f));
}

PENUMBRA_GPU_END
#endif
