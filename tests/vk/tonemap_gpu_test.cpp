// shared/tonemap.h compiled as GLSL (tests/shaders/tonemap_check.comp, the encode pass's
// code) against the same header compiled as C++ (which tests/unit/tonemap_test.cpp holds to
// the published formulas): every tone mapper over colours from 1e-4 to 1e3.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/tonemap_check.h"
#include "compute_device.h"
#include "test_util.h"
#include "tonemap_check.comp.spv.h"

using namespace penumbra;

TEST(TonemapGpu, GlslAgreesWithCpp) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    test::TestRng rng{11};
    std::vector<gpu::TonemapCheckCase> cases;
    for (uint32_t op :
         {gpu::kTonemapNone, gpu::kTonemapReinhard, gpu::kTonemapAces, gpu::kTonemapPbrNeutral, gpu::kTonemapAgx})
        for (int i = 0; i < 1000; ++i) {
            glm::vec3 c;
            for (int k = 0; k < 3; ++k)
                c[k] = rng.uniform() < 0.1f ? 0.0f : std::exp2(rng.uniform() * 23.0f - 13.0f);
            if (i % 10 == 0) c = glm::vec3(c.x);
            cases.push_back({c, op, glm::vec3(-1.0f)});
        }
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_tonemap_check_comp), cases);
    ASSERT_TRUE(ran) << ran.error().message;
    double worst[5] = {};
    for (const gpu::TonemapCheckCase& c : cases) {
        const glm::vec3 cpu = gpu::tonemap(c.op, c.color);
        for (int k = 0; k < 3; ++k)
            worst[c.op] = std::max(worst[c.op], std::fabs(double(cpu[k]) - double(c.mapped[k])));
    }
    std::printf("worst GLSL - C++ difference: none %.2e, reinhard %.2e, aces %.2e, pbr-neutral %.2e, agx %.2e\n",
                worst[0], worst[1], worst[2], worst[3], worst[4]);
    // Division, log2 and pow are not correctly rounded on either side, and the device may fuse
    // multiply-adds: AgX's polynomial, whose terms reach 40 and cancel, differs most (2.0e-5
    // measured on lavapipe, 1/200 of an 8-bit level).
    for (uint32_t op = 0; op < gpu::kTonemapAgx; ++op)
        EXPECT_LT(worst[op], 1e-6) << "op " << op;
    EXPECT_LT(worst[gpu::kTonemapAgx], 5e-5);
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}
