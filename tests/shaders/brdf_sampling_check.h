// One material sample of shared/brdf_sampling.h for its GPU test (brdf_sampling_check.comp):
// the test fills the surface, frame and u, the kernel writes l and its pdf. Shared by the
// kernel and tests/vk/brdf_gpu_test.cpp.
#ifndef PENUMBRA_TESTS_BRDF_SAMPLING_CHECK_H
#define PENUMBRA_TESTS_BRDF_SAMPLING_CHECK_H
#include "shared/brdf_sampling.h"

PENUMBRA_GPU_BEGIN

// 96 bytes.
struct BrdfSamplingCase {
    BrdfSurface surface;
    vec3 n;
    vec3 v;
    vec3 u;
    vec3 l;    // written by the kernel
    float pdf; // written by the kernel
};
PENUMBRA_GPU_SIZE(BrdfSamplingCase, 96);

PENUMBRA_GPU_END
#endif
