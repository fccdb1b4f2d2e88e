// The path tracer's shared sampling headers compiled as GLSL against C++. First
// shared/lens.h compiled as GLSL (tests/shaders/lens_check.comp) against the same header
// compiled as C++: primary rays for discs, n-gons and the pinhole, random image points and
// lens samples, within float rounding. (Aperture 0 giving the pinhole's rays to the bit is
// tests/unit/lens_test.cpp's, within one compilation; across the two, fused multiply-adds
// may round differently, so pinhole rays that differ are only counted.)
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/lens_check.h"
#include "../shaders/random_check.h"
#include "compute_device.h"
#include "lens_check.comp.spv.h"
#include "random_check.comp.spv.h"
#include "test_util.h"

using namespace penumbra;

TEST(LensGpu, GlslAgreesWithCpp) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    test::TestRng rng{42};
    std::vector<gpu::LensCheckCase> cases;
    for (uint32_t blades : {0u, 5u, 6u})
        for (float aperture : {0.0f, 0.02f, 0.5f})
            for (int i = 0; i < 200; ++i) {
                gpu::LensCheckCase c{};
                c.camera.position = {rng.uniform() * 200 - 100, rng.uniform() * 20, rng.uniform() * 200 - 100};
                c.camera.forward = rng.direction();
                c.camera.right = glm::normalize(glm::cross(c.camera.forward, glm::vec3(0, 1, 0)));
                c.camera.up = glm::cross(c.camera.right, c.camera.forward);
                c.camera.apertureRadius = aperture;
                c.camera.focusDistance = 0.5f + 20.0f * rng.uniform();
                c.camera.tanHalfFovY = 0.2f + rng.uniform();
                c.camera.aspect = 1.5f;
                c.camera.blades = blades;
                c.camera.bladeRotation = rng.uniform();
                c.ndc = {rng.uniform() * 2 - 1, rng.uniform() * 2 - 1};
                c.u = {rng.uniform(), rng.uniform()};
                cases.push_back(c);
            }
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_lens_check_comp), cases);
    ASSERT_TRUE(ran) << ran.error().message;
    double worstOrigin = 0, worstDirection = 0;
    size_t pinholeMismatches = 0;
    for (const gpu::LensCheckCase& c : cases) {
        glm::vec3 o, dir;
        gpu::lensRay(c.camera, c.ndc, c.u, o, dir);
        worstOrigin = std::max(worstOrigin, double(glm::length(c.origin - o)));
        worstDirection = std::max(worstDirection, double(glm::length(c.direction - dir)));
        if (c.camera.apertureRadius == 0.0f) pinholeMismatches += c.origin != o || c.direction != dir;
    }
    std::printf("%zu rays: worst origin difference %.2e m, direction %.2e; pinhole rays differing: %zu\n", cases.size(),
                worstOrigin, worstDirection, pinholeMismatches);
    EXPECT_LT(worstOrigin, 1e-4);    // a few ulps of coordinates up to 100 m
    EXPECT_LT(worstDirection, 1e-5); // sin, cos and sqrt are not correctly rounded on either side
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}

// shared/random.h on the device (random4 and sobol4Owen) gives the C++ numbers to the bit (integer arithmetic only),
// so a render's random choices do not depend on where they are made; shared/mis.h agrees
// within rounding.
TEST(RandomGpu, BitIdenticalToCpp) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    std::vector<gpu::RandomCheckCase> cases;
    for (uint32_t i = 0; i < 4096; ++i)
        cases.push_back({gpu::foldSeed(0xC0FFEEull * i), {i % 61, i / 61}, i * 7, i % 5, {}, 0.0f, {}});
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_random_check_comp), cases);
    ASSERT_TRUE(ran) << ran.error().message;
    size_t differing = 0;
    double worstWeight = 0.0;
    for (const gpu::RandomCheckCase& c : cases) {
        const glm::vec4 r = gpu::random4(c.seed, c.pixel, c.sampleIndex, c.group);
        differing += r != c.r;
        differing += gpu::sobol4Owen(c.seed, c.pixel, c.sampleIndex, c.group) != c.sobol;
        worstWeight = std::max(worstWeight, std::fabs(double(gpu::powerHeuristic(r.x, r.y)) - c.weight));
    }
    std::printf("%zu draws: %zu differ from C++; worst MIS weight difference %.2e\n", cases.size(), differing,
                worstWeight);
    EXPECT_EQ(differing, 0u);
    EXPECT_LT(worstWeight, 1e-6);
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}
