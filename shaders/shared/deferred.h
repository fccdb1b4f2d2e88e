// The deferred pass (passes/deferred.comp): shades each pixel from the G-buffer
// (shared/gbuffer.h), or shows one of its channels, draws the skybox where nothing was hit,
// and folds the result into the running mean and M2 (lib/accumulate.glsl).
#ifndef PENUMBRA_SHARED_DEFERRED_H
#define PENUMBRA_SHARED_DEFERRED_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// Bindings 0..3 are the G-buffer attachments, as storage images, in shared/gbuffer.h's order.
const uint kBindDeferredGBuffer = 0;
const uint kBindDeferredMean = 4;         // storage buffer vec4[], read-write: running mean
const uint kBindDeferredM2 = 5;           // storage buffer vec4[], read-write: sum of squared deviations
const uint kBindDeferredMaterials = 6;    // uniform texel buffer R32G32B32A32_UINT, MaterialGpu[]
const uint kBindDeferredScene = 7;        // storage buffer, SceneUniforms
const uint kBindDeferredLights = 8;       // uniform texel buffer R32G32B32A32_UINT, LightGpu[SceneUniforms::lightCount]
const uint kBindDeferredIrradiance = 9;   // storage buffer, IrradianceGpu
const uint kBindDeferredPrefiltered = 10; // combined image sampler: the prefiltered environment cube
const uint kBindDeferredDfg = 11;         // storage buffer, vec2[]: the split sum's table (shared/env_lighting.h)
const uint kBindDeferredSkybox = 12;      // combined image sampler: the environment cube at display size
const uint kDeferredTile = 8;             // 8x8 threads per workgroup

// 116 bytes (within the 128 bytes every Vulkan device offers).
struct DeferredParams {
    mat4 worldFromClip;  // inverse of clipFromWorld without the camera's translation: clip -> direction
    vec3 eye;            // the camera's position (world)
    uint brdf;           // kBrdf* (shared/brdf.h)
    vec2 jitterNdc;      // this sample's sub-pixel offset, as in RasterParams
    vec2 invSize;        // 1 / image size, pixels
    uvec2 size;          // image size, pixels
    uint sampleIndex;    // 0 for the first sample
    uint view;           // kView* (shared/gbuffer.h)
    float focusDistance; // kViewDepth's scale: the camera's distance to its target
};
PENUMBRA_GPU_SIZE(DeferredParams, 116);

PENUMBRA_GPU_END
#endif
