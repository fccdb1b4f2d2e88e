// The accumulation pass: folds one sample image into a running mean and M2 (Welford),
// from which the per-pixel sample variance follows as M2 / (n - 1).
#ifndef PENUMBRA_SHARED_ACCUMULATE_H
#define PENUMBRA_SHARED_ACCUMULATE_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kBindAccumulateSample = 0; // storage image rgba32f, read: this sample's radiance
const uint kBindAccumulateMean = 1;   // storage image rgba32f, read-write: running mean
const uint kBindAccumulateM2 = 2;     // storage image rgba32f, read-write: sum of squared deviations
const uint kAccumulateTile = 8;       // 8x8 threads per workgroup

// 16 bytes.
struct AccumulateParams {
    uvec2 size;        // image size, pixels
    uint sampleIndex;  // 0 for the first sample
    uint pad0;
};
PENUMBRA_GPU_SIZE(AccumulateParams, 16);

PENUMBRA_GPU_END
#endif
