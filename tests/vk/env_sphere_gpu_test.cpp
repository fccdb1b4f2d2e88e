// shared/env_sphere.h compiled as GLSL (tests/shaders/env_sphere_check.comp) against the same
// header compiled as C++ (precompute::EnvironmentSphere): within float rounding, the same sampled
// directions and pdfs, and the same triangle and pdf for probe directions (random ones, the
// axes, triangle vertices and edge midpoints).
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/env_sphere_check.h"
#include "compute_device.h"
#include "env_sphere_check.comp.spv.h"
#include "precompute/env_sphere.h"
#include "test_util.h"

using namespace penumbra;

namespace {

std::vector<glm::vec3> probes(uint32_t n, test::TestRng& rng) {
    std::vector<glm::vec3> out = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (uint32_t t = 0; t < gpu::envSphereTriangleCount(n); t += 7) {
        glm::vec3 a, b, c;
        gpu::envSphereTriangle(t, n, a, b, c);
        out.push_back(a);
        out.push_back(glm::normalize(a + b));
    }
    while (out.size() < 4096)
        out.push_back(rng.direction());
    return out;
}

} // namespace

TEST(EnvSphereGpu, GlslAgreesWithCpp) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    ImageF map(24, 12);
    test::TestRng rng{23};
    for (size_t i = 0; i < map.pixels.size(); ++i)
        map.pixels[i] = i % 4 == 3 ? 1.0f : 10.0f * rng.uniform() * rng.uniform() * rng.uniform();
    for (uint32_t n : {5u, precompute::kEnvSphereSubdivisions}) {
        const precompute::EnvironmentSphere sphere = precompute::buildEnvironmentSphere(map, n);
        std::vector<gpu::EnvSphereCase> cases;
        for (glm::vec3 probe : probes(n, rng))
            cases.push_back({{rng.uniform(), rng.uniform(), rng.uniform()}, n, probe, 0u, {}, 0.0f, 0.0f});
        cases[0].u = {0.0f, 0.0f, 0.0f}; // the ends of the unit interval
        cases[1].u = {0.99999994f, 0.99999994f, 0.99999994f};
        auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_env_sphere_check_comp), cases, &sphere.table);
        ASSERT_TRUE(ran) << ran.error().message;
        double worstDirection = 0, worstPdf = 0, worstProbePdf = 0;
        uint32_t otherTriangle = 0, notFinite = 0;
        for (const gpu::EnvSphereCase& c : cases) {
            float pdf = 0.0f;
            const glm::vec3 dir = sphere.sample(c.u, pdf);
            worstDirection = std::max(worstDirection, double(glm::length(c.direction - dir)));
            worstPdf = std::max(worstPdf, std::fabs(double(c.pdf) - pdf) / pdf);
            notFinite += !std::isfinite(c.pdf) || !std::isfinite(c.probePdf) || !(c.pdf > 0.0f);
            if (c.probeTriangle != gpu::envSphereLocate(c.probe, n)) {
                ++otherTriangle; // rounding put an edge or vertex probe in a neighbour
                continue;
            }
            const float probePdf = sphere.pdf(c.probe);
            worstProbePdf = std::max(worstProbePdf, std::fabs(double(c.probePdf) - probePdf) / probePdf);
        }
        std::printf("N = %u, %zu cases: worst direction difference %.2e, worst relative pdf difference %.2e "
                    "(sampled) %.2e (probes), %u probes located in another triangle\n",
                    n, cases.size(), worstDirection, worstPdf, worstProbePdf, otherTriangle);
        EXPECT_LT(worstDirection, 1e-5);
        EXPECT_LT(worstPdf, 1e-3);
        EXPECT_LT(worstProbePdf, 1e-3);
        EXPECT_EQ(notFinite, 0u);
        EXPECT_LE(otherTriangle, 4u); // only probes exactly on an edge may differ
    }
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}
