// The path-tracing pass (passes/path_trace.comp): push constants and binding slots.
#ifndef PENUMBRA_SHARED_PATH_TRACE_H
#define PENUMBRA_SHARED_PATH_TRACE_H
#include "shared/compat.h"
#include "shared/lens.h"

PENUMBRA_GPU_BEGIN

const uint kBindPathBvh = 0;            // first of kBvhBindingCount BVH texel buffers (lib/bvh.glsl)
const uint kBindPathVertices = 2;       // storage buffer, VertexGpu[]
const uint kBindPathIndices = 3;        // storage buffer, uint[3 per triangle], world triangle order
const uint kBindPathMaterials = 4;      // uniform texel buffer R32G32B32A32_UINT, MaterialGpu[]
const uint kBindPathLights = 5;         // uniform texel buffer R32G32B32A32_UINT, LightGpu[]
const uint kBindPathScene = 6;          // uniform buffer, SceneUniforms
const uint kBindPathEnvironment = 7;    // uniform buffer, EnvironmentGpu: what camera rays see
const uint kBindPathLighting = 8;       // uniform buffer, EnvironmentGpu: the environment as a light
const uint kBindPathEnvironmentMap = 9; // combined image sampler: the lat-long map
const uint kBindPathMean = 10;          // storage buffer vec4[], read-write: running mean
const uint kBindPathM2 = 11;            // storage buffer vec4[], read-write: sum of squared deviations
const uint kPathTile = 8;               // 8x8 threads per workgroup

// 112 bytes (within the 128 bytes every Vulkan device offers).
struct PathTraceParams {
    LensCameraGpu camera;
    uvec2 size;          // image size, pixels
    uint sampleIndex;    // 0 for the first sample
    uint seed;           // foldSeed(RenderSettings::seed) (shared/random.h)
    uint maxDepth;       // surface interactions per path at most
    uint rouletteDepth;  // Russian roulette from this interaction on
    uint brdf;           // kBrdf* (shared/brdf.h)
    uint normalStrategy; // kNormalStrategy* (shared/normal_mapping.h)
};
PENUMBRA_GPU_SIZE(PathTraceParams, 112);

PENUMBRA_GPU_END
#endif
