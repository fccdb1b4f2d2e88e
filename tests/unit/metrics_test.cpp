// Image metrics against values worked out by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "penumbra/image_io.h"

using namespace penumbra;

namespace {
ImageF filled(uint32_t w, uint32_t h, float v) {
    ImageF img(w, h);
    for (auto& p : img.pixels)
        p = v;
    return img;
}
} // namespace

TEST(Metrics, KnownValues) {
    ImageF ref = filled(2, 1, 0.5f), test = filled(2, 1, 0.5f);
    // One channel of one pixel off by 0.3, the rest exact; alpha is ignored.
    test.pixels[0] = 0.8f;
    test.pixels[3] = 100.0f;
    auto m = computeMetrics(test, ref, {0.01, 50.0});
    ASSERT_TRUE(m);
    const double d2 = 0.3 * 0.3;
    EXPECT_NEAR(m->mse, d2 / 6.0, 1e-7);
    EXPECT_NEAR(m->rmse, std::sqrt(d2 / 6.0), 1e-7);
    EXPECT_NEAR(m->relMse, d2 / (0.25 + 0.01) / 6.0, 1e-6);
    EXPECT_NEAR(m->maxAbs, 0.3, 1e-6);
    EXPECT_EQ(m->percentileAbs, 0.0) << "the median of five zeros and one 0.3";
    auto p100 = computeMetrics(test, ref, {0.01, 100.0});
    EXPECT_NEAR(p100->percentileAbs, 0.3, 1e-6);
}

TEST(Metrics, NanShowsAndSizesMustMatch) {
    ImageF ref = filled(4, 4, 0.0f), test = filled(4, 4, 0.0f);
    test.pixels[5] = NAN;
    auto m = computeMetrics(test, ref);
    ASSERT_TRUE(m);
    EXPECT_TRUE(std::isinf(m->maxAbs)) << "a NaN must not vanish from the maximum";
    EXPECT_FALSE(computeMetrics(filled(4, 4, 0), filled(4, 3, 0)));
}
