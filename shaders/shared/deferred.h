// The deferred pass (passes/deferred.comp): shades each pixel from the G-buffer
// (shared/gbuffer.h), or shows one of its channels, draws the skybox where nothing was hit,
// and folds the result into the running mean and M2 (lib/accumulate.glsl).
#ifndef PENUMBRA_SHARED_DEFERRED_H
#define PENUMBRA_SHARED_DEFERRED_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// Bindings 0..3 are the G-buffer attachments, as storage images, in shared/gbuffer.h's order.
const uint kBindDeferredGBuffer = 0;
const uint kBindDeferredMean = 4;         // storage buffer vec4[], written: running mean
const uint kBindDeferredM2 = 5;           // storage buffer vec4[], written: sum of squared deviations
const uint kBindDeferredMaterials = 6;    // uniform texel buffer R32G32B32A32_UINT, MaterialGpu[]
const uint kBindDeferredScene = 7;        // storage buffer, SceneUniforms
const uint kBindDeferredLights = 8;       // uniform texel buffer R32G32B32A32_UINT, LightGpu[SceneUniforms::lightCount]
const uint kBindDeferredIrradiance = 9;   // uniform texel buffer R32G32B32A32_SFLOAT, IrradianceGpu's nine coefficients
const uint kBindDeferredPrefiltered = 10; // combined image sampler: the prefiltered environment cube
const uint kBindDeferredDfg = 11;         // uniform texel buffer R32G32_SFLOAT: the split sum's table (shared/env_lighting.h)
const uint kBindDeferredSkybox = 12;      // combined image sampler: the environment cube at display size
const uint kBindDeferredTiles = 13;       // storage buffer uint[]: the tile lists (below), read
const uint kBindDeferredMeanTexels = 14;  // uniform texel buffer R32G32B32A32_SFLOAT over the mean: read
const uint kBindDeferredM2Texels = 15;    // uniform texel buffer R32G32B32A32_SFLOAT over M2: read
const uint kDeferredTile = 8;             // 8x8 threads per workgroup
const uint kClassifyTilesPerGroup = 8;    // the classification: one thread per tile, a row of 8 tiles per workgroup

// Tile lists (passes/deferred_classify.comp): the code an 8x8 tile's pixels need. The
// deferred pipeline's kTiles (kSpecDeferredTiles) says which list it shades, or the whole image.
const uint kDeferredTilesAll = 0;     // no list: every tile of the image, with all the code
const uint kDeferredTilesSky = 1;     // only pixels without a hit: the background
const uint kDeferredTilesSurface = 2; // only hits: shading
const uint kDeferredTilesMixed = 3;   // both
const uint kDeferredTileLists = 3;    // list l (1..3) is entry l - 1 of the heads and of the tiles
// The classification's bindings.
const uint kBindClassifySurface = 0; // storage image rgba32ui, read: the G-buffer's kGBufferSurface
const uint kBindClassifyHeads = 1;   // storage buffer DeferredTileListGpu[kDeferredTileLists], read-write
const uint kBindClassifyTiles = 2;   // storage buffer uint[kDeferredTileLists x tiles], written

// A list's length as the dispatch it launches (VkDispatchIndirectCommand, one workgroup a
// tile), zero-filled before the classification. 16 bytes.
struct DeferredTileListGpu {
    uint groupsX; // the tiles in the list
    uint groupsY; // 1 once the list has a tile, else 0: an empty list dispatches nothing
    uint groupsZ;
    uint pad0;
};
PENUMBRA_GPU_SIZE(DeferredTileListGpu, 16);

// 16 bytes.
struct DeferredClassifyParams {
    uvec2 size;        // image size, pixels
    uint tileCapacity; // the image's tiles: each list's room in the tiles buffer
    uint pad0;
};
PENUMBRA_GPU_SIZE(DeferredClassifyParams, 16);

// The tiles across and down an image.
PENUMBRA_FN uvec2 deferredTileGrid(uvec2 size) {
    return (size + kDeferredTile - 1u) / kDeferredTile;
}

// The tiles of an image (and each list's room).
PENUMBRA_FN uint deferredTileCount(uvec2 size) {
    uvec2 grid = deferredTileGrid(size);
    return grid.x * grid.y;
}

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
