// Material texture sampling over the size-class arrays of set kTextureSet.
// lavapipe cannot index sampler arrays dynamically, so each class is its own binding and the
// shader picks one with a constant index. lavapipe also runs both sides of every branch, so
// every class a slot could read costs a sample; hence:
//  - the slot kind fixes the view: base colour and emission read the _SRGB views (decoded to
//    linear by the sampler, before filtering), normal and metallic-roughness the _UNORM ones;
//  - the classes the scene's materials use, per slot kind, are specialisation constants
//    (kBaseColorClasses, kEmissiveClasses, kNormalClasses, kMetallicRoughnessClasses: bit c
//    for class c), so absent classes cost nothing, and a slot kind no material uses costs
//    nothing at all;
//  - nearest filtering is the linear sampler at a texel centre of one chosen level, so no
//    second sampler doubles the samples: the level a nearest-mipmap sampler would pick
//    (log2 of the footprint, rounded), the coordinate moved to the centre of its texel
//    there, and gradients of exactly that level's texel size, where trilinear filtering
//    weighs that one texel by 1.
// Sampling uses explicit gradients (textureGrad), computed by the caller in uniform control
// flow, because implicit derivatives are undefined inside the divergent branches this
// selection creates. Wrap modes are applied here on the coordinate (the sampler repeats):
// clamp-to-edge clamps to the centre of the edge texels of level 0, mirrored repeat mirrors;
// filtering across a mirror seam or at coarse mips near a clamped edge reads the opposite
// edge, an approximation kept for the fixed binding count.
// Its specialisation constants are kSpecBaseColorClasses .. kSpecMetallicRoughnessClasses
// (shared/spec_constants.h).
#ifndef PENUMBRA_LIB_TEXTURES_GLSL
#define PENUMBRA_LIB_TEXTURES_GLSL
#include "shared/spec_constants.h"
#include "shared/textures.h"

layout(constant_id = kSpecBaseColorClasses) const uint kBaseColorClasses = 0x3Fu;
layout(constant_id = kSpecEmissiveClasses) const uint kEmissiveClasses = 0x3Fu;
layout(constant_id = kSpecNormalClasses) const uint kNormalClasses = 0x3Fu;
layout(constant_id = kSpecMetallicRoughnessClasses) const uint kMetallicRoughnessClasses = 0x3Fu;

layout(set = kTextureSet, binding = kBindTexturesSrgb + 0) uniform texture2DArray texSrgb0;
layout(set = kTextureSet, binding = kBindTexturesSrgb + 1) uniform texture2DArray texSrgb1;
layout(set = kTextureSet, binding = kBindTexturesSrgb + 2) uniform texture2DArray texSrgb2;
layout(set = kTextureSet, binding = kBindTexturesSrgb + 3) uniform texture2DArray texSrgb3;
layout(set = kTextureSet, binding = kBindTexturesSrgb + 4) uniform texture2DArray texSrgb4;
layout(set = kTextureSet, binding = kBindTexturesSrgb + 5) uniform texture2DArray texSrgb5;
layout(set = kTextureSet, binding = kBindTexturesLinear + 0) uniform texture2DArray texLinear0;
layout(set = kTextureSet, binding = kBindTexturesLinear + 1) uniform texture2DArray texLinear1;
layout(set = kTextureSet, binding = kBindTexturesLinear + 2) uniform texture2DArray texLinear2;
layout(set = kTextureSet, binding = kBindTexturesLinear + 3) uniform texture2DArray texLinear3;
layout(set = kTextureSet, binding = kBindTexturesLinear + 4) uniform texture2DArray texLinear4;
layout(set = kTextureSet, binding = kBindTexturesLinear + 5) uniform texture2DArray texLinear5;
layout(set = kTextureSet, binding = kBindSamplerLinear) uniform sampler samplerLinear;

// Texture-space derivatives of both UV sets, taken where control flow is uniform.
struct UvGradients {
    vec2 dx0, dy0, dx1, dy1;
};

float wrapCoordinate(float x, uint mode, float halfTexel) {
    if (mode == 1u) return clamp(x, halfTexel, 1.0 - halfTexel); // clamp to edge
    if (mode == 2u) {                                              // mirrored repeat
        float m = mod(x, 2.0);
        return m > 1.0 ? 2.0 - m : m;
    }
    return x; // repeat: the sampler wraps
}

// vec4 NAME(classes, c, p, dx, dy): the sample of size class c from the arrays PREFIX0..5,
// with code only for the classes in the constant `classes`.
#define PENUMBRA_FETCH(C, T)                                                                                           \
    if ((classes & (1u << C)) != 0u && c == C) r = textureGrad(sampler2DArray(T, samplerLinear), p, dx, dy)
#define PENUMBRA_FETCH_FUNCTION(NAME, PREFIX)                                                                          \
    vec4 NAME(uint classes, uint c, vec3 p, vec2 dx, vec2 dy) {                                                        \
        vec4 r = vec4(1.0);                                                                                            \
        PENUMBRA_FETCH(0u, PREFIX##0);                                                                                 \
        PENUMBRA_FETCH(1u, PREFIX##1);                                                                                 \
        PENUMBRA_FETCH(2u, PREFIX##2);                                                                                 \
        PENUMBRA_FETCH(3u, PREFIX##3);                                                                                 \
        PENUMBRA_FETCH(4u, PREFIX##4);                                                                                 \
        PENUMBRA_FETCH(5u, PREFIX##5);                                                                                 \
        return r;                                                                                                      \
    }
PENUMBRA_FETCH_FUNCTION(fetchSrgb, texSrgb)
PENUMBRA_FETCH_FUNCTION(fetchLinear, texLinear)
#undef PENUMBRA_FETCH_FUNCTION
#undef PENUMBRA_FETCH

// The texel a material slot sees at (uv0, uv1); `fallback` when the slot has no texture.
// `classes` is the slot kind's constant; `srgb` (base colour, emission) reads through the
// _SRGB views: decoded exactly once.
vec4 sampleSlot(TextureSlotGpu slot, vec2 uv0, vec2 uv1, UvGradients g, vec4 fallback, uint classes, bool srgb) {
    if (classes == 0u || slot.location == kNoTexture) return fallback;
    bool second = (slot.flags & kTexUv1) != 0u;
    vec3 uv = vec3(second ? uv1 : uv0, 1.0);
    vec2 dx = second ? g.dx1 : g.dx0, dy = second ? g.dy1 : g.dy0;
    vec2 t = vec2(dot(slot.transformRow0, uv), dot(slot.transformRow1, uv));
    // The transform's linear part scales the gradients too.
    mat2 m = mat2(slot.transformRow0.x, slot.transformRow1.x, slot.transformRow0.y, slot.transformRow1.y);
    dx = m * dx;
    dy = m * dy;
    bool mips = (slot.flags & kTexNoMips) == 0u;
    if (!mips) dx = dy = vec2(0.0); // zero footprint: level 0
    uint c = slot.location >> 16;
    float side = float(128u << c);
    float halfTexel = 0.5 / side;
    t.x = wrapCoordinate(t.x, (slot.flags >> kTexWrapShiftU) & 3u, halfTexel);
    t.y = wrapCoordinate(t.y, (slot.flags >> kTexWrapShiftV) & 3u, halfTexel);
    if ((slot.flags & kTexNearest) != 0u) {
        float rho = max(length(dx), length(dy)) * side; // texels per pixel at level 0
        float level = mips ? clamp(round(log2(max(rho, 1e-30))), 0.0, log2(side)) : 0.0;
        float texel = exp2(level) / side; // one texel of that level, in uv
        t = (floor(t / texel) + 0.5) * texel;
        dx = vec2(mips ? texel : 0.0, 0.0);
        dy = vec2(0.0, mips ? texel : 0.0);
    }
    vec3 p = vec3(t, float(slot.location & 0xFFFFu));
    return srgb ? fetchSrgb(classes, c, p, dx, dy) : fetchLinear(classes, c, p, dx, dy);
}

#endif
