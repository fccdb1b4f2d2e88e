// The wavefront path tracer (passes/wavefront_*.comp, engine/src/render/passes/wavefront.h):
// path state in structure-of-arrays buffers, one path per pixel of a stripe of the image, and
// the queues that hand each kernel only the paths it has work for. Its scene bindings are the
// path tracer's (shared/path_trace.h, kBindPath*); the state follows them.
#ifndef PENUMBRA_SHARED_WAVEFRONT_H
#define PENUMBRA_SHARED_WAVEFRONT_H
#include "shared/compat.h"
#include "shared/lens.h"

PENUMBRA_GPU_BEGIN

// Path state, one entry per path of the launch. A launch is either a stripe of the image at
// one sample (path p is pixel pathBase + p, row-major) or, for small images, several samples
// of the whole image at once (path p is pixel p % stripePixels of sample sampleIndex +
// p / stripePixels), so that each dispatch has enough paths to pay for itself.
// The path state, written as storage buffers (uvec4 words, floats as their bits) and read
// through R32G32B32A32_UINT texel views of the same buffers (lib/wavefront.glsl): on
// lavapipe a storage-buffer load at per-lane addresses costs many times a texel fetch
// (docs/techniques.md 5.12). A kernel reads only what earlier dispatches wrote.
const uint kBindWfPathA = 18;        // uvec4[k * capacity + p], k: kWfRayOrigin, kWfRayDir, kWfHit
const uint kBindWfPathB = 19;        // uvec4[k * capacity + p], k: kWfThroughput, kWfRadiance, kWfPathCounts
const uint kBindWfShadow = 20;       // uvec4[(2 slot + k) * capacity + p], k: kWfShadowRay, kWfShadowLight
const uint kBindWfHeadsA = 21;       // QueueHeadGpu[2]: kWfQueueExtend, kWfQueueShadow
const uint kBindWfHeadsB = 22;       // QueueHeadGpu[1 + shade keys]: kWfQueueEscape, then one per shade key
const uint kBindWfQueues = 23;       // uint[queue * capacity + i]: the paths in each queue (kWfEntry*)
const uint kBindWfStats = 24;        // KernelStatsGpu[kWfKernel* + shade keys]
const uint kBindWfPathATexels = 25;  // the texel views of kBindWfPathA, kBindWfPathB, kBindWfShadow (RGBA32UI)
const uint kBindWfPathBTexels = 26;  //   and kBindWfQueues (R32UI), in that order
const uint kBindWfShadowTexels = 27;
const uint kBindWfQueueTexels = 28;

const uint kWfRayOrigin = 0;   // in A: xyz the ray's origin (after shading: the offset surface point)
const uint kWfRayDir = 1;      // in A: xyz the ray's unit direction
const uint kWfHit = 2;         // in A: triangle (kBvhNoHit), t, barycentrics
const uint kWfThroughput = 0;  // in B: xyz throughput, w the pdf of the sample that made the ray
const uint kWfRadiance = 1;    // in B: xyz the radiance gathered so far
const uint kWfPathCounts = 2;  // in B: rays, node visits, interactions, kWfFlag* | shadow rays << 8
const uint kWfStateWords = 3;  // words a path has in A and in B
const uint kWfShadowRay = 0;   // in a shadow slot: xyz unit direction, w the distance it may go
const uint kWfShadowLight = 1; // in a shadow slot: xyz what arrives if nothing is in the way
const uint kWfShadowWords = 2; // words a path has in each shadow slot

const uint kWfGroup = 64; // threads per workgroup of every wavefront kernel (x only)

// Queues by their head: heads A hold the extend and shadow queues, heads B the escape queue and
// then one shade queue per key. The entries' places in kBindWfQueues: kWfEntry* * capacity.
const uint kWfQueueExtend = 0; // in heads A: paths with a ray to trace for their closest hit
const uint kWfQueueShadow = 1; // in heads A: paths with shadow rays
const uint kWfQueueEscape = 0; // in heads B: paths whose ray left the scene
const uint kWfQueueShade = 1;  // in heads B: + key, paths whose ray hit a material of that shade key
const uint kWfEntryExtend = 0;
const uint kWfEntryShadow = 1;
const uint kWfEntryEscape = 2;
const uint kWfEntryShade = 3; // + key

// Kernels as the statistics count them; shade key k is kWfKernelShade + k.
const uint kWfKernelStart = 0;
const uint kWfKernelExtend = 1;
const uint kWfKernelEscape = 2;
const uint kWfKernelShadow = 3;
const uint kWfKernelFinish = 4;
const uint kWfKernelShade = 5;

// kBindWfPathCounters' w.
const uint kWfFlagDelta = 1u;   // the sample that made the ray was a mirror's delta
const uint kWfShadowShift = 8u; // shadow rays waiting, from bit 8

// Shade keys: what of a material decides the shade kernel's code (bits of
// MaterialGpu::shadeKey's class, engine/src/render/gpu_scene.cpp).
const uint kShadeEmissive = 1u;  // it emits: emission and the emitter MIS weight
const uint kShadeNormalMap = 2u; // a normal texture
const uint kShadeAlphaMask = 4u; // alphaMode MASK: the path may go on through
const uint kShadePattern = 8u;   // a procedural pattern
const uint kShadeMirror = 16u;   // a metal mirror by its factors: no light sample can find its delta
const uint kShadeLambert = 32u;  // metallic 0 and specular factor 0: Lambert alone, no specular lobe

// An indirect dispatch's arguments and the queue's length: VkDispatchIndirectCommand first.
struct QueueHeadGpu {
    uint groupsX; // ceil(count / kWfGroup)
    uint groupsY; // 1 once something was queued (all 0 after the reset: no work)
    uint groupsZ;
    uint count;
};
PENUMBRA_GPU_SIZE(QueueHeadGpu, 16);

// What a kernel did over a render: its dispatches, the paths it worked on, and the lanes it
// launched (groups x kWfGroup), each a 64-bit count as two words.
struct KernelStatsGpu {
    uint dispatches;
    uint itemsLow;
    uint itemsHigh;
    uint lanesLow;
    uint lanesHigh;
    uint pad0;
    uint pad1;
    uint pad2;
};
PENUMBRA_GPU_SIZE(KernelStatsGpu, 32);

// 96 bytes: the camera only the start kernel reads; the rest every kernel.
struct WavefrontParams {
    uvec2 size;          // image size, pixels
    uint sampleIndex;    // 0 for the first sample
    uint seed;           // foldSeed(RenderSettings::seed) (shared/random.h)
    uint maxDepth;       // surface interactions per path at most
    uint rouletteDepth;  // Russian roulette from this interaction on
    vec2 jitterNdc;      // hybrid: this sample's G-buffer jitter
    uvec2 envTableSize;  // the lighting texel table's map size; 0 x 0: no environment to sample
    float radianceClamp; // > 0: a path's radiance is scaled down to this largest component (bias)
    uint emitterCount;   // emissive triangles; 0: none to sample
    uint depth;          // the bounce this dispatch works on: interaction `depth` of every path
    uint pathBase;       // the stripe's first pixel
    uint pathCount;      // paths in the launch
    uint capacity;       // paths the state holds (the queues' length)
    uint shadowSlots;    // shadow rays a path may wait on (the slots of kBindWfShadowRays)
    uint kernel;         // kWfKernel* (+ key): where the statistics go
    uint stripePixels;   // pixels in the stripe: paths of one sample
    uint batch;          // samples in the launch: pathCount = stripePixels * batch
    uint pad0;
    uint pad1;
    uint pad2;
    uint pad3;
};
PENUMBRA_GPU_SIZE(WavefrontParams, 96);

// The start kernel's: the camera as well.
struct WavefrontStartParams {
    LensCameraGpu camera;
    uvec2 size;
    uint sampleIndex;
    uint seed;
    vec2 jitterNdc;
    uint pathBase;
    uint pathCount;
    uint maxDepth;
    uint capacity;
    uint stripePixels;
    uint batch;
};
PENUMBRA_GPU_SIZE(WavefrontStartParams, 128);

PENUMBRA_GPU_END
#endif
