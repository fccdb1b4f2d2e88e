// One draw of shared/random.h and one MIS weight of shared/mis.h for their GPU test
// (random_check.comp). Shared by the kernel and tests/vk/lens_gpu_test.cpp.
#ifndef PENUMBRA_TESTS_RANDOM_CHECK_H
#define PENUMBRA_TESTS_RANDOM_CHECK_H
#include "shared/mis.h"
#include "shared/random.h"

PENUMBRA_GPU_BEGIN

// 56 bytes.
struct RandomCheckCase {
    uint seed;
    uvec2 pixel;
    uint sampleIndex;
    uint group;
    vec4 r;       // written by the kernel: random4
    float weight; // written by the kernel: powerHeuristic(r.x, r.y)
    vec4 sobol;   // written by the kernel: sobol4Owen
};
PENUMBRA_GPU_SIZE(RandomCheckCase, 56);

PENUMBRA_GPU_END
#endif
