// The raster pass: push constants and binding slots.
#ifndef PENUMBRA_SHARED_RASTER_H
#define PENUMBRA_SHARED_RASTER_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kBindRasterVertices = 0;    // storage buffer, VertexGpu[]
const uint kBindRasterMaterials = 1;   // storage buffer, MaterialGpu[]
const uint kBindRasterScene = 2;       // uniform buffer, SceneUniforms
const uint kBindRasterLights = 3;      // storage buffer, LightGpu[SceneUniforms::lightCount]
const uint kBindRasterIrradiance = 4;  // uniform buffer, IrradianceGpu
const uint kBindRasterPrefiltered = 5; // combined image sampler: the prefiltered environment cube
const uint kBindRasterDfg = 6;         // storage buffer, vec2[]: the split sum's table (shared/env_lighting.h)

// 92 bytes (within the 128 bytes every Vulkan device offers).
struct RasterParams {
    mat4 clipFromWorld;
    vec2 jitterNdc;      // sub-pixel offset of this sample, in normalized device coordinates
    vec3 eye;            // the camera's position (world), where view vectors point
    uint brdf;           // kBrdf* (shared/brdf.h)
    uint normalStrategy; // kNormalStrategy* (shared/normal_mapping.h)
};
PENUMBRA_GPU_SIZE(RasterParams, 92);

PENUMBRA_GPU_END
#endif
