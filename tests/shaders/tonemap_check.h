// One colour through one tone mapper of shared/tonemap.h for its GPU test (tonemap_check.comp).
// Shared by the kernel and tests/vk/tonemap_gpu_test.cpp.
#ifndef PENUMBRA_TESTS_TONEMAP_CHECK_H
#define PENUMBRA_TESTS_TONEMAP_CHECK_H
#include "shared/tonemap.h"

PENUMBRA_GPU_BEGIN

// 28 bytes.
struct TonemapCheckCase {
    vec3 color;  // linear radiance after exposure
    uint op;     // kTonemap*
    vec3 mapped; // written by the kernel: tonemap(op, color)
};
PENUMBRA_GPU_SIZE(TonemapCheckCase, 28);

PENUMBRA_GPU_END
#endif
