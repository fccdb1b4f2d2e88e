// Image comparisons for tests, both with explicit tolerances printed on failure:
//  - goldens: deterministic 8-bit images against tests/golden/<name>.png, per channel at
//    most `maxAbs` levels off, with at most `maxFractionOver` of the pixels beyond it;
//  - statistical: a noisy mean against a reference mean and per-sample variance
//    (tests/golden/<name>.mean.exr, .variance.exr), per-pixel Z-test with Sidak-corrected
//    alpha, passing when at least `minPassFraction` of pixels pass.
// Goldens belong to the driver that made them (recorded in <name>.txt); on another driver
// the comparison says so and uses the stated looser tolerance. On failure, actual,
// expected and an amplified diff image go to build/test-output/<name>/.
// PENUMBRA_UPDATE_GOLDENS=1 rewrites goldens and references instead of comparing.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "penumbra/image.h"

namespace penumbra::test {

struct GoldenTolerance {
    int maxAbs = 5;                 // levels of 255, per channel
    double maxFractionOver = 0.001; // fraction of pixels allowed beyond maxAbs
};

struct GoldenOptions {
    GoldenTolerance sameDriver;            // 5 levels on 0.1% of pixels: same driver, same bits but for
                                           // a few rounding-order differences at edges
    GoldenTolerance otherDriver{16, 0.01}; // stated looser bound for other drivers/versions
};

struct ZTestOptions {
    double alpha = 0.01; // family-wise, Sidak-corrected over all pixel channels
    double minPassFraction = 0.9975;
    std::string otherDriverNote; // printed when the reference comes from another driver
};

bool updatingGoldens();
std::string currentDriver(); // set by the test main from the renderer's device
void setCurrentDriver(std::string driver);

::testing::AssertionResult matchesGolden(const std::string& name, const Image8& actual,
                                         const GoldenOptions& options = {});

::testing::AssertionResult matchesReference(const std::string& name, const ImageF& mean, uint32_t spp,
                                            const ZTestOptions& options = {});

// The Z-test itself, on images in memory (also used to show the test can fail).
struct ZTestResult {
    double passFraction = 0;
    size_t failedPixels = 0;
    double perTestAlpha = 0;
    double worstZ = 0;
};
ZTestResult zTest(const ImageF& mean, uint32_t spp, const ImageF& refMean, const ImageF& refVariance, uint32_t refSpp,
                  double alpha);

// Writes a reference (mean, variance, spp) for matchesReference; used when updating.
void writeReference(const std::string& name, const ImageF& mean, const ImageF& variance, uint32_t spp);

} // namespace penumbra::test
