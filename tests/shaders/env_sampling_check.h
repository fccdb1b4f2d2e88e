// One environment sample of shared/env_sampling.h for its GPU test (env_sampling_check.comp):
// the test fills u and the map's size, the kernel writes the direction and pdf, reading the
// alias table from binding 1. Shared by the kernel and tests/vk/env_sampling_gpu_test.cpp.
#ifndef PENUMBRA_TESTS_ENV_SAMPLING_CHECK_H
#define PENUMBRA_TESTS_ENV_SAMPLING_CHECK_H
#include "shared/env_sampling.h"

PENUMBRA_GPU_BEGIN

// 36 bytes.
struct EnvSamplingCase {
    vec3 u;
    uint width;
    uint height;
    vec3 direction; // written by the kernel
    float pdf;      // written by the kernel
};
PENUMBRA_GPU_SIZE(EnvSamplingCase, 36);

PENUMBRA_GPU_END
#endif
