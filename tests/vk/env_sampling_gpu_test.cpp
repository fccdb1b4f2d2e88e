// shared/env_sampling.h compiled as GLSL (tests/shaders/env_sampling_check.comp) against the
// same header compiled as C++ (precompute::EnvironmentDistribution::sample): within float
// rounding, the same directions and pdfs.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/env_sampling_check.h"
#include "compute_device.h"
#include "env_sampling_check.comp.spv.h"
#include "precompute/env_distribution.h"
#include "test_util.h"

using namespace penumbra;

TEST(EnvSamplingGpu, GlslAgreesWithCpp) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    ImageF map(24, 12);
    test::TestRng rng{17};
    for (size_t i = 0; i < map.pixels.size(); ++i)
        map.pixels[i] = i % 4 == 3 ? 1.0f : 10.0f * rng.uniform() * rng.uniform() * rng.uniform();
    const precompute::EnvironmentDistribution dist = precompute::buildEnvironmentDistribution(map);
    std::vector<gpu::EnvSamplingCase> cases;
    for (int i = 0; i < 4096; ++i)
        cases.push_back({{rng.uniform(), rng.uniform(), rng.uniform()}, map.width, map.height, {}, 0.0f});
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_env_sampling_check_comp), cases, &dist.table);
    ASSERT_TRUE(ran) << ran.error().message;
    double worstDirection = 0, worstPdf = 0;
    for (const gpu::EnvSamplingCase& c : cases) {
        float pdf = 0.0f;
        const glm::vec3 dir = dist.sample(c.u, pdf);
        worstDirection = std::max(worstDirection, double(glm::length(c.direction - dir)));
        worstPdf = std::max(worstPdf, std::fabs(double(c.pdf) - pdf) / std::max(double(pdf), 1e-3));
    }
    std::printf("%zu samples: worst direction difference %.2e, worst relative pdf difference %.2e\n", cases.size(),
                worstDirection, worstPdf);
    EXPECT_LT(worstDirection, 1e-5);
    EXPECT_LT(worstPdf, 1e-3); // 1 / sin(theta) magnifies the last bits of sin and atan near the poles
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}
