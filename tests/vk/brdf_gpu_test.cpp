// shared/brdf.h compiled as GLSL (tests/shaders/brdf_check.comp) against the same header
// compiled as C++: materialBrdf over a grid of view and light angles, roughnesses, both
// models, metals and dielectrics, within 1e-4 relative (and 1e-6 absolute near zero).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/brdf_check.h"
#include "../shaders/brdf_sampling_check.h"
#include "brdf_check.comp.spv.h"
#include "brdf_sampling_check.comp.spv.h"
#include "compute_device.h"
#include "test_util.h"

using namespace penumbra;
using glm::vec3;

namespace {

std::vector<gpu::BrdfCheckCase> gridCases() {
    std::vector<gpu::BrdfCheckCase> cases;
    const vec3 n(0, 0, 1);
    const vec3 colors[] = {{0.95f, 0.64f, 0.54f}, {0.56f, 0.57f, 0.58f}, {0.8f, 0.2f, 0.1f}};
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (float roughness : {0.0f, 0.05f, 0.15f, 0.3f, 0.55f, 0.8f, 1.0f})
            for (float metallic : {0.0f, 1.0f})
                for (int tv = 0; tv < 8; ++tv)
                    for (int tl = 0; tl < 8; ++tl)
                        for (int p = 0; p < 4; ++p) {
                            const float thetaV = 1.55f * float(tv) / 7.0f, thetaL = 1.55f * float(tl) / 7.0f;
                            const float phi = 3.14159f * float(p) / 4.0f;
                            gpu::BrdfCheckCase c{};
                            c.surface = {colors[(tv + tl + p) % 3], metallic, vec3(1.0f), roughness, 1.0f, model};
                            c.n = n;
                            c.v = {std::sin(thetaV), 0.0f, std::cos(thetaV)};
                            c.l = {std::sin(thetaL) * std::cos(phi), std::sin(thetaL) * std::sin(phi),
                                   std::cos(thetaL)};
                            cases.push_back(c);
                        }
    return cases;
}

} // namespace

TEST(BrdfGpu, GlslAgreesWithCpp) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    std::vector<gpu::BrdfCheckCase> cases = gridCases();
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_check_comp), cases);
    ASSERT_TRUE(ran) << ran.error().message;
    double worst = 0.0;
    size_t nonZero = 0;
    for (const gpu::BrdfCheckCase& c : cases) {
        const vec3 cpu = gpu::materialBrdf(c.surface, c.n, c.v, c.l);
        for (int k = 0; k < 3; ++k) {
            const double diff = std::abs(double(c.f[k]) - double(cpu[k]));
            const double rel = diff / std::max(std::abs(double(cpu[k])), 1e-2);
            worst = std::max(worst, rel);
            nonZero += cpu[k] > 0.0f;
            ASSERT_TRUE(diff <= 1e-6 || rel <= 1e-4) << "model " << c.surface.model << " roughness "
                                                     << c.surface.roughness << ": GPU " << c.f[k] << ", CPU " << cpu[k];
        }
    }
    std::printf("%zu cases (%zu non-zero channels): worst relative difference %.2e\n", cases.size(), nonZero, worst);
    EXPECT_GT(nonZero, cases.size()) << "the grid must exercise the lobes, not only zeros";
    EXPECT_TRUE(test::noValidationMessagesSince(d->ctx->validationLog(), before));
}

// shared/brdf_sampling.h on the device against C++: the same directions and pdfs, within
// float rounding (pdfs of peaked lobes relative, the rest absolute).
TEST(BrdfGpu, SamplingAgreesWithCpp) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    test::TestRng rng{8};
    std::vector<gpu::BrdfSamplingCase> cases;
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (float roughness : {0.05f, 0.3f, 0.7f, 1.0f})
            for (float metallic : {0.0f, 1.0f})
                for (int i = 0; i < 128; ++i) {
                    gpu::BrdfSamplingCase c{};
                    c.surface = {vec3(0.7f, 0.5f, 0.2f), metallic, vec3(1.0f), roughness, 1.0f, model};
                    c.n = rng.direction();
                    const vec3 w = rng.direction();
                    c.v = glm::normalize(w + (glm::dot(w, c.n) < 0.0f ? -1.5f : 1.5f) * glm::dot(w, c.n) * c.n);
                    if (glm::dot(c.v, c.n) < 0.0f) c.v = -c.v;
                    c.u = {rng.uniform(), rng.uniform(), rng.uniform()};
                    cases.push_back(c);
                }
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_sampling_check_comp), cases);
    ASSERT_TRUE(ran) << ran.error().message;
    double worstL = 0.0, worstPdf = 0.0;
    for (const gpu::BrdfSamplingCase& c : cases) {
        float pdf = 0.0f;
        const vec3 l = gpu::sampleMaterial(c.surface, c.n, c.v, c.u, pdf);
        worstL = std::max(worstL, double(glm::length(c.l - l)));
        // The pdf at the device's own direction: the directions differ by rounding, which a
        // grazing smooth lobe's pdf of 1e6 would amplify beyond any tolerance.
        const double atDeviceL = gpu::materialPdf(c.surface, c.n, c.v, c.l);
        worstPdf = std::max(worstPdf, std::abs(double(c.pdf) - atDeviceL) / std::max(atDeviceL, 1.0));
    }
    std::printf("%zu samples: worst direction difference %.2e, worst pdf difference %.2e (relative above 1)\n",
                cases.size(), worstL, worstPdf);
    EXPECT_LT(worstL, 1e-4);
    EXPECT_LT(worstPdf, 1e-3);
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}
