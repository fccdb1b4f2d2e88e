// The statistical comparison itself, on synthetic images with known truth: unbiased
// estimates pass, biased ones fail. A test that cannot fail is no test.
#include <random>

#include <gtest/gtest.h>

#include "image_compare.h"

using namespace penumbra;

namespace {

struct Synthetic {
    ImageF refMean, refVar, test;
};

// Reference of per-sample variance `var` at `refSpp`; a test mean of `spp` samples drawn
// around the truth plus `bias` standard deviations in the first `biasedFraction` of pixels.
Synthetic make(uint32_t spp, uint32_t refSpp, double bias, double biasedFraction, uint32_t seed) {
    const uint32_t w = 128, h = 128;
    Synthetic s{ImageF(w, h), ImageF(w, h), ImageF(w, h)};
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (size_t p = 0; p < s.test.pixelCount(); ++p) {
        const bool biased = double(p) < biasedFraction * double(s.test.pixelCount());
        for (size_t c = 0; c < 4; ++c) {
            const size_t i = p * 4 + c;
            const double truth = 0.2 + 0.6 * double(p % w) / double(w), var = (p % 7 == 0) ? 0.0 : 0.01 * double(1 + c);
            const double sdTest = std::sqrt(var / spp), sdRef = std::sqrt(var / refSpp);
            s.refMean.pixels[i] = float(truth + sdRef * normal(rng));
            s.refVar.pixels[i] = float(var);
            const double sdDiff = std::sqrt(var * (1.0 / spp + 1.0 / refSpp));
            s.test.pixels[i] = float(s.refMean.pixels[i] + (truth - s.refMean.pixels[i]) + sdTest * normal(rng) +
                                     (biased ? bias * std::max(sdDiff, 1e-3) : 0.0));
        }
    }
    return s;
}

} // namespace

TEST(ZTest, UnbiasedEstimatePasses) {
    for (uint32_t seed : {1u, 2u, 3u}) {
        auto s = make(16, 1024, 0.0, 0.0, seed);
        auto r = test::zTest(s.test, 16, s.refMean, s.refVar, 1024, 0.01);
        std::printf("seed %u: %.4f%% pass, worst |z| %.2f, per-test alpha %.3g\n", seed, 100 * r.passFraction, r.worstZ,
                    r.perTestAlpha);
        EXPECT_GE(r.passFraction, 0.9975);
    }
}

TEST(ZTest, BiasInOnePercentOfPixelsFails) {
    auto s = make(16, 1024, 8.0, 0.01, 4);
    auto r = test::zTest(s.test, 16, s.refMean, s.refVar, 1024, 0.01);
    std::printf("8-sigma bias in 1%% of pixels: %.4f%% pass\n", 100 * r.passFraction);
    EXPECT_LT(r.passFraction, 0.9975);
}

TEST(ZTest, DeterministicPixelsMustAgree) {
    auto s = make(16, 1024, 0.0, 0.0, 5);
    // Pixels with zero variance (every 7th) shifted by 1e-3: must fail there.
    for (size_t p = 0; p < s.test.pixelCount(); p += 7)
        s.test.pixels[p * 4] += 1e-3f;
    auto r = test::zTest(s.test, 16, s.refMean, s.refVar, 1024, 0.01);
    EXPECT_NEAR(double(r.failedPixels), std::ceil(double(s.test.pixelCount()) / 7.0), 1.0);
}
