// Importance sampling of a lat-long environment map (docs/techniques.md, section 3.3): texels are
// chosen in proportion to luminance x sin(polar angle) through an alias table (Walker and
// Vose: O(1) per sample, no search), then a point uniform in the texel's (s, t) rectangle.
// That density is piecewise constant in (s, t), so in solid angle it is
//   pdf(direction) = p_texel W H / (2 pi^2 sin theta),
// which integrates to 1 over the sphere; at the poles, where sin theta = 0, it is defined
// as 0 (the sin weighting gives those directions no mass, and no sample lands exactly there
// with a finite weight). Directions are in map space: the caller applies the environment's
// rotation (rotateAboutY in shared/latlong.h), which leaves the pdf unchanged.
// The table is built on the CPU by engine/src/precompute/env_distribution.h.
#ifndef PENUMBRA_SHARED_ENV_SAMPLING_H
#define PENUMBRA_SHARED_ENV_SAMPLING_H
#include "shared/alias_table.h"
#include "shared/compat.h"
#include "shared/latlong.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

// A direction uniform in the (s, t) rectangle of texel `texel` (row-major, width w) of a
// w x h map, from u in [0, 1)^2.
PENUMBRA_FN vec3 envTexelDirection(uint texel, uint w, uint h, vec2 u) {
    uint row = texel / w, column = texel - row * w;
    vec2 st = vec2((float(column) + u.x) / float(w), (float(row) + u.y) / float(h));
    return latLongDirectionFromImage(st);
}

// The texel a map-space direction falls in (row-major), and the sine of its polar angle.
PENUMBRA_FN uint envTexelOf(vec3 d, uint w, uint h, PENUMBRA_OUT(float) sinTheta) {
    vec2 st = latLongImageFromDirection(d);
    uint column = min(uint(st.x * float(w)), w - 1u);
    uint row = min(uint(st.y * float(h)), h - 1u);
    sinTheta = sin(kPi * st.y);
    return row * w + column;
}

// The solid-angle pdf of sampling direction d, given p_texel of the texel it falls in and
// sin(theta) from envTexelOf: 0 at the poles.
PENUMBRA_FN float envSolidAnglePdf(float texelPdf, uint w, uint h, float sinTheta) {
    return sinTheta > 0.0f ? texelPdf * float(w) * float(h) / (2.0f * kPi * kPi * sinTheta) : 0.0f;
}

PENUMBRA_GPU_END
#endif
