// One case of shared/env_sphere.h for its GPU test (env_sphere_check.comp): the test fills u,
// the subdivisions and a probe direction; the kernel writes the sampled direction and its pdf,
// and the triangle and pdf of the probe, reading the alias table from binding 1. Shared by the
// kernel and tests/vk/env_sphere_gpu_test.cpp.
#ifndef PENUMBRA_TESTS_ENV_SPHERE_CHECK_H
#define PENUMBRA_TESTS_ENV_SPHERE_CHECK_H
#include "shared/env_sphere.h"

PENUMBRA_GPU_BEGIN

// 52 bytes.
struct EnvSphereCase {
    vec3 u;
    uint subdivisions;
    vec3 probe;         // unit, map space
    uint probeTriangle; // written by the kernel
    vec3 direction;     // written by the kernel
    float pdf;          // written by the kernel
    float probePdf;     // written by the kernel
};
PENUMBRA_GPU_SIZE(EnvSphereCase, 52);

PENUMBRA_GPU_END
#endif
