// The path-tracing pass (passes/path_trace.comp): push constants and binding slots.
#ifndef PENUMBRA_SHARED_PATH_TRACE_H
#define PENUMBRA_SHARED_PATH_TRACE_H
#include "shared/compat.h"
#include "shared/lens.h"

PENUMBRA_GPU_BEGIN

const uint kBindPathBvh = 0;            // first of kBvhBindingCount BVH texel buffers (lib/bvh.glsl)
const uint kBindPathVertices = 2;       // uniform texel buffer R32G32B32A32_UINT, VertexGpu[] (lib/vertices.glsl)
const uint kBindPathIndices = 3;        // uniform texel buffer R32_UINT, 3 per triangle, world triangle order
const uint kBindPathMaterials = 4;      // uniform texel buffer R32G32B32A32_UINT, MaterialGpu[]
const uint kBindPathLights = 5;         // uniform texel buffer R32G32B32A32_UINT, LightGpu[]
const uint kBindPathScene = 6;          // uniform texel buffer R32G32B32A32_UINT, SceneUniforms
const uint kBindPathEnvironment = 7;    // uniform texel buffer R32G32B32A32_UINT, EnvironmentGpu: what camera rays see
const uint kBindPathLighting = 8;       // uniform texel buffer R32G32B32A32_UINT, EnvironmentGpu: the environment as a light
const uint kBindPathEnvironmentMap = 9; // combined image sampler: the lat-long map
const uint kBindPathMean = 10;          // storage buffer vec4[], read-write: running mean
const uint kBindPathM2 = 11;            // storage buffer vec4[], read-write: sum of squared deviations
const uint kBindPathLightingTable = 12; // uniform texel buffer R32G32B32A32_UINT: the lighting environment's
                                        // AliasEntry[]: by texel (shared/env_sampling.h), envTableSize
                                        // texels; or by sphere triangle (shared/env_sphere.h)
const uint kBindPathEmitters = 13;      // uniform texel buffer R32G32B32A32_UINT: AliasEntry[emitterCount] by power,
                                        // pad0 the emitter's world triangle (precompute/emitters.h)
const uint kBindPathEmitterProbability = 14; // uniform texel buffer R32_SFLOAT: per world triangle, its
                                             // probability of being chosen (0: does not emit)
const uint kBindPathGBufferHit = 15;         // storage image rgba32ui: the G-buffer's hit channel (hybrid)
const uint kBindPathCounters = 16;           // storage buffer PathCountersGpu[], one per pixel, accumulated
const uint kBindPathDfg = 17;                // uniform texel buffer R32G32_SFLOAT: the split sum's table (energy compensation)
// 18..28: the wavefront's state (shared/wavefront.h)
const uint kBindPathMeanTexels = 30;    // uniform texel buffer R32G32B32A32_SFLOAT over kBindPathMean: its reads
const uint kBindPathM2Texels = 31;      // uniform texel buffer R32G32B32A32_SFLOAT over kBindPathM2: its reads
const uint kBindPathCounterTexels = 32; // uniform texel buffer R32G32B32A32_UINT over kBindPathCounters: its reads
const uint kPathTile = 8;                    // 8x8 threads per workgroup

// How paths find the environment and emissive triangles (specialisation constant 11);
// punctual lights are always sampled, since no direction from the material can hit them.
const uint kSamplingMis = 0;  // light samples and material samples, weighted by the power heuristic
const uint kSamplingBrdf = 1; // material samples only: a path finds a light by hitting it
const uint kSamplingNee = 2;  // light samples only: light that material samples hit is not counted

// How light samples find the environment (specialisation constant 9; 10 is the sphere's
// subdivision count).
const uint kEnvSamplingTable = 0;   // texels by luminance x sin(theta), through an alias table
const uint kEnvSamplingSphere = 1;  // triangles of a tessellated sphere by their luminance integral
const uint kEnvSamplingUniform = 2; // directions uniform on the sphere: a uniform environment's own distribution
const uint kEnvSamplingNone = 3;    // no light samples toward the environment (none, or material samples only)

// 128 bytes (the most every Vulkan device offers).
struct PathTraceParams {
    LensCameraGpu camera;
    uvec2 size;          // image size, pixels
    uint sampleIndex;    // 0 for the first sample
    uint seed;           // foldSeed(RenderSettings::seed) (shared/random.h)
    uint maxDepth;       // surface interactions per path at most
    uint rouletteDepth;  // Russian roulette from this interaction on
    vec2 jitterNdc;      // hybrid: this sample's G-buffer jitter, for the rays of pixels it missed
    uvec2 envTableSize;  // the lighting texel table's map size; 0 x 0: no environment to sample
    float radianceClamp; // > 0: a path's radiance is scaled down to this largest component (bias)
    uint emitterCount;   // emissive triangles; 0: none to sample
};
PENUMBRA_GPU_SIZE(PathTraceParams, 128);

// What a pixel's paths cost, summed over its samples (each pixel's own invocation adds to it,
// so no atomics). 16 bytes.
struct PathCountersGpu {
    uint rays;         // traced: camera, continuation and shadow rays
    uint nodeVisits;   // BVH nodes read
    uint interactions; // surface interactions (path vertices after the camera)
    uint rejected;     // samples whose radiance was not finite, counted and dropped
};
PENUMBRA_GPU_SIZE(PathCountersGpu, 16);

PENUMBRA_GPU_END
#endif
