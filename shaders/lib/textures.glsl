// Material texture sampling over the size-class arrays of set kTextureSet.
// lavapipe cannot index sampler arrays dynamically, so each class is its own binding and a
// switch picks it with a constant index; sampling uses explicit gradients (textureGrad),
// computed by the caller in uniform control flow, because implicit derivatives are
// undefined inside the divergent branches this selection creates.
// Wrap modes are applied here on the coordinate (the samplers repeat): clamp-to-edge
// clamps to the centre of the edge texels of level 0, mirrored repeat mirrors; filtering
// across a mirror seam or at coarse mips near a clamped edge reads the opposite edge,
// an approximation kept for the fixed binding count.
#ifndef PENUMBRA_LIB_TEXTURES_GLSL
#define PENUMBRA_LIB_TEXTURES_GLSL
#include "shared/textures.h"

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
layout(set = kTextureSet, binding = kBindSamplerNearest) uniform sampler samplerNearest;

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

#define PENUMBRA_FETCH(T)                                                                                              \
    (nearest ? textureGrad(sampler2DArray(T, samplerNearest), p, dx, dy)                                               \
             : textureGrad(sampler2DArray(T, samplerLinear), p, dx, dy))

vec4 fetchClass(uint c, bool srgb, bool nearest, vec3 p, vec2 dx, vec2 dy) {
    if (srgb) {
        switch (c) {
        case 0u: return PENUMBRA_FETCH(texSrgb0);
        case 1u: return PENUMBRA_FETCH(texSrgb1);
        case 2u: return PENUMBRA_FETCH(texSrgb2);
        case 3u: return PENUMBRA_FETCH(texSrgb3);
        case 4u: return PENUMBRA_FETCH(texSrgb4);
        default: return PENUMBRA_FETCH(texSrgb5);
        }
    }
    switch (c) {
    case 0u: return PENUMBRA_FETCH(texLinear0);
    case 1u: return PENUMBRA_FETCH(texLinear1);
    case 2u: return PENUMBRA_FETCH(texLinear2);
    case 3u: return PENUMBRA_FETCH(texLinear3);
    case 4u: return PENUMBRA_FETCH(texLinear4);
    default: return PENUMBRA_FETCH(texLinear5);
    }
}
#undef PENUMBRA_FETCH

// The texel a material slot sees at (uv0, uv1); `fallback` when the slot has no texture.
// sRGB-flagged slots come back decoded to linear by the _SRGB view: decoded exactly once.
vec4 sampleSlot(TextureSlotGpu slot, vec2 uv0, vec2 uv1, UvGradients g, vec4 fallback) {
    if (slot.location == kNoTexture) return fallback;
    bool second = (slot.flags & kTexUv1) != 0u;
    vec3 uv = vec3(second ? uv1 : uv0, 1.0);
    vec2 dx = second ? g.dx1 : g.dx0, dy = second ? g.dy1 : g.dy0;
    vec2 t = vec2(dot(slot.transformRow0, uv), dot(slot.transformRow1, uv));
    // The transform's linear part scales the gradients too.
    mat2 m = mat2(slot.transformRow0.x, slot.transformRow1.x, slot.transformRow0.y, slot.transformRow1.y);
    dx = m * dx;
    dy = m * dy;
    if ((slot.flags & kTexNoMips) != 0u) dx = dy = vec2(0.0); // zero footprint: level 0
    uint c = slot.location >> 16;
    float halfTexel = 0.5 / float(128u << c);
    t.x = wrapCoordinate(t.x, (slot.flags >> kTexWrapShiftU) & 3u, halfTexel);
    t.y = wrapCoordinate(t.y, (slot.flags >> kTexWrapShiftV) & 3u, halfTexel);
    vec3 p = vec3(t, float(slot.location & 0xFFFFu));
    return fetchClass(c, (slot.flags & kTexSrgb) != 0u, (slot.flags & kTexNearest) != 0u, p, dx, dy);
}

#endif
