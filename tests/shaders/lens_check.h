// One primary ray of shared/lens.h for the lens GPU test (lens_check.comp): the test fills
// the camera and samples, the kernel writes the ray. Shared by the kernel and
// tests/vk/lens_gpu_test.cpp.
#ifndef PENUMBRA_TESTS_LENS_CHECK_H
#define PENUMBRA_TESTS_LENS_CHECK_H
#include "shared/lens.h"

PENUMBRA_GPU_BEGIN

// 120 bytes.
struct LensCheckCase {
    LensCameraGpu camera;
    vec2 ndc;
    vec2 u;
    vec3 origin;    // written by the kernel
    vec3 direction; // written by the kernel
};
PENUMBRA_GPU_SIZE(LensCheckCase, 120);

PENUMBRA_GPU_END
#endif
