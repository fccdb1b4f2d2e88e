// Texture binding (set 1): one 2D array per size class, viewed as _SRGB and as _UNORM,
// and one sampler. See engine/src/precompute/texture_prep.h for why arrays per size class.
#ifndef PENUMBRA_SHARED_TEXTURES_H
#define PENUMBRA_SHARED_TEXTURES_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kTextureSet = 1;
const uint kTextureClasses = 6;     // matches render::kTextureClassCount
const uint kBindTexturesSrgb = 0;   // bindings 0..5: texture2DArray, _SRGB views
const uint kBindTexturesLinear = 6; // bindings 6..11: texture2DArray, _UNORM views
const uint kBindSamplerLinear = 12; // trilinear, repeat (nearest filtering is done with it: lib/textures.glsl)

const uint kNoTexture = 0xFFFFFFFFu;

// TextureSlotGpu::flags
const uint kTexWrapShiftU = 0; // 2 bits: 0 repeat, 1 clamp to edge, 2 mirrored repeat
const uint kTexWrapShiftV = 2;
const uint kTexNearest = 16; // nearest filtering
const uint kTexUv1 = 32;     // reads TEXCOORD_1
const uint kTexNoMips = 128; // glTF minFilter NEAREST or LINEAR: level 0 only

// One material texture reference. 32 bytes.
struct TextureSlotGpu {
    uint location;      // (size class << 16) | layer, or kNoTexture
    uint flags;         // kTex*
    vec3 transformRow0; // uv' = (dot(row0, (uv, 1)), dot(row1, (uv, 1))): KHR_texture_transform
    vec3 transformRow1;
};
PENUMBRA_GPU_SIZE(TextureSlotGpu, 32);
PENUMBRA_GPU_OFFSET(TextureSlotGpu, location, 0); // read as two texels: (location, flags, row0.xy), (row0.z, row1)
PENUMBRA_GPU_OFFSET(TextureSlotGpu, flags, 4);
PENUMBRA_GPU_OFFSET(TextureSlotGpu, transformRow0, 8);
PENUMBRA_GPU_OFFSET(TextureSlotGpu, transformRow1, 20);

PENUMBRA_GPU_END
#endif
