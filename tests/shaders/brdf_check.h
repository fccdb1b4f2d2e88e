// One evaluation of materialBrdf for the BRDF GPU test (brdf_check.comp): the test fills
// the inputs, the kernel writes f. Shared by the kernel and tests/vk/brdf_gpu_test.cpp.
#ifndef PENUMBRA_TESTS_BRDF_CHECK_H
#define PENUMBRA_TESTS_BRDF_CHECK_H
#include "shared/brdf.h"

PENUMBRA_GPU_BEGIN

// 92 bytes.
struct BrdfCheckCase {
    BrdfSurface surface;
    vec3 n;
    vec3 v;
    vec3 l;
    vec3 f; // written by the kernel
};
PENUMBRA_GPU_SIZE(BrdfCheckCase, 92);

PENUMBRA_GPU_END
#endif
