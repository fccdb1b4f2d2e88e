// Tone mapping: linear radiance (after exposure) to [0, 1] display-referred linear values,
// before the output encoding. Shared by the encode pass and the CPU tests.
//   none:     clamp to [0, 1] (what an 8-bit target does anyway)
//   reinhard: x / (1 + x) per channel (Reinhard et al. 2002, the simple global operator)
//   aces:     Narkowicz's 2015 fit of the ACES filmic curve,
//             x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), clamped to [0, 1]
#ifndef PENUMBRA_SHARED_TONEMAP_H
#define PENUMBRA_SHARED_TONEMAP_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// Matching penumbra::Tonemap.
const uint kTonemapNone = 0u;
const uint kTonemapReinhard = 1u;
const uint kTonemapAces = 2u;

PENUMBRA_FN vec3 tonemap(uint op, vec3 c) {
    vec3 x = max(c, vec3(0.0f));
    if (op == kTonemapReinhard) return x / (vec3(1.0f) + x);
    if (op == kTonemapAces)
        return clamp(x * (2.51f * x + vec3(0.03f)) / (x * (2.43f * x + vec3(0.59f)) + vec3(0.14f)), vec3(0.0f),
                     vec3(1.0f));
    return clamp(x, vec3(0.0f), vec3(1.0f));
}

PENUMBRA_GPU_END
#endif
