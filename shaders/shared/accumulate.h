// The accumulation pass: folds one sample image into a running mean and M2 (Welford),
// from which the per-pixel sample variance follows as M2 / (n - 1). Mean and M2 live in
// storage buffers (one vec4 per pixel, row-major): on lavapipe a buffer access costs a
// fraction of a storage-image access, and the path tracer will accumulate here too.
#ifndef PENUMBRA_SHARED_ACCUMULATE_H
#define PENUMBRA_SHARED_ACCUMULATE_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kBindAccumulateSample = 0; // storage image rgba32f, read: this sample's radiance
const uint kBindAccumulateMean = 1;   // storage buffer vec4[], read-write: running mean
const uint kBindAccumulateM2 = 2;     // storage buffer vec4[], read-write: sum of squared deviations
const uint kAccumulateTile = 8;       // 8x8 threads per workgroup

// 16 bytes.
struct AccumulateParams {
    uvec2 size;       // image size, pixels
    uint sampleIndex; // 0 for the first sample
    uint pad0;
};
PENUMBRA_GPU_SIZE(AccumulateParams, 16);

PENUMBRA_GPU_END
#endif
