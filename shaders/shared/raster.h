// The G-buffer pass (passes/gbuffer.vert, .frag): push constants and binding slots. Its
// attachments are in shared/gbuffer.h.
#ifndef PENUMBRA_SHARED_RASTER_H
#define PENUMBRA_SHARED_RASTER_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kBindRasterVertices = 0;  // uniform texel buffer R32G32B32A32_UINT, VertexGpu[] (lib/vertices.glsl)
const uint kBindRasterIndices = 1;   // uniform texel buffer R32_UINT, 3 per triangle, world triangle order
const uint kBindRasterMaterials = 2; // uniform texel buffer R32G32B32A32_UINT, MaterialGpu[]

// 88 bytes (within the 128 bytes every Vulkan device offers).
struct RasterParams {
    mat4 clipFromWorld;
    vec2 jitterNdc;      // sub-pixel offset of this sample, in normalized device coordinates
    vec3 eye;            // the camera's position (world), where view vectors point
    uint normalStrategy; // kNormalStrategy* (shared/normal_mapping.h)
};
PENUMBRA_GPU_SIZE(RasterParams, 88);

PENUMBRA_GPU_END
#endif
