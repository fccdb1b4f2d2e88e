// One weighted material sample of shared/brdf_sampling.h for its GPU tests
// (material_sample_check.comp): the test fills the surface, frame and u; the kernel writes
// what sampleMaterialWeighted returns, the direction, pdf, weight and whether it is the
// mirror's delta.
#ifndef PENUMBRA_TESTS_MATERIAL_SAMPLE_CHECK_H
#define PENUMBRA_TESTS_MATERIAL_SAMPLE_CHECK_H
#include "shared/brdf_sampling.h"

PENUMBRA_GPU_BEGIN

// 112 bytes.
struct MaterialSampleCase {
    BrdfSurface surface;
    vec3 n;
    vec3 v;
    vec3 u;
    vec3 l;      // written by the kernel
    float pdf;   // written by the kernel
    vec3 weight; // written by the kernel
    uint delta;  // written by the kernel: 1 for the mirror's delta
};
PENUMBRA_GPU_SIZE(MaterialSampleCase, 112);

PENUMBRA_GPU_END
#endif
