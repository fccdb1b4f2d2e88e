// One case of the microfacet lobes' chi-square test (tests/vk/brdf_chi_square_test.cpp): a
// surface and frame from which brdf_lobe_samples.comp draws kBrdfLobeSamplesPerCase directions
// with shared/brdf_sampling.h's sampleMaterial, u from shared/random.h's hash of the case's
// seed and the sample's index. Shared by the kernel and the test.
#ifndef PENUMBRA_TESTS_BRDF_LOBE_SAMPLES_H
#define PENUMBRA_TESTS_BRDF_LOBE_SAMPLES_H
#include "shared/brdf_sampling.h"
#include "shared/random.h"

PENUMBRA_GPU_BEGIN

// The samples of one case: invocation i draws sample i % this of case i / this.
const uint kBrdfLobeSamplesPerCase = 1000000u;

// 72 bytes. The kernel writes one vec4 per sample: l, then its pdf.
struct BrdfLobeSamplesCase {
    BrdfSurface surface;
    vec3 n;
    vec3 v;
    uint seed;
};
PENUMBRA_GPU_SIZE(BrdfLobeSamplesCase, 72);

PENUMBRA_GPU_END
#endif
