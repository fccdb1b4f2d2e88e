// Environment importance sampling (shared/env_sampling.h, precompute/env_distribution.h): the
// solid-angle pdf integrates to 1, sampled directions follow it (chi-square on the texel
// quarters, whose probabilities are exact), the poles give no Inf or NaN, and the test
// rejects a sampler that forgets the sin(theta) factor.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "chi_square.h"
#include "env_test_maps.h"
#include "penumbra/environment.h"
#include "precompute/alias_table.h"
#include "precompute/env_distribution.h"
#include "test_util.h"

using namespace penumbra;
using precompute::EnvironmentDistribution;

namespace {

using test::constantMap;
using test::NamedMap;
using test::oneBrightTexel;
using test::randomMap;

std::vector<NamedMap> maps() {
    return test::testMaps({{"black 8x4", test::constantMap(8, 4, 0.0f)}});
}

// Integral of the pdf over the sphere: midpoints of a lat-long grid k times finer than the
// map (pdf x sin(theta) is constant within a texel, so this is exact up to rounding).
double integral(const EnvironmentDistribution& d, uint32_t k) {
    const uint32_t gw = d.width * k, gh = d.height * k;
    double sum = 0.0;
    for (uint32_t y = 0; y < gh; ++y) {
        const double theta = M_PI * (y + 0.5) / gh;
        for (uint32_t x = 0; x < gw; ++x) {
            const glm::vec2 st(float((x + 0.5) / gw), float((y + 0.5) / gh));
            sum += double(d.pdf(gpu::latLongDirectionFromImage(st))) * std::sin(theta);
        }
    }
    return sum * (2.0 * M_PI / gw) * (M_PI / gh);
}

// Chi-square of n samples over the quarters of each texel, against `texelShare` (the
// probability the test expects for each texel, a quarter of it for each quarter).
test::ChiSquareResult quarterChiSquare(const EnvironmentDistribution& d, const std::vector<double>& texelShare,
                                       uint32_t n, uint64_t seed) {
    const uint32_t gw = 2 * d.width, gh = 2 * d.height;
    std::vector<double> observed(size_t(gw) * gh, 0.0), expected(size_t(gw) * gh, 0.0);
    for (uint32_t y = 0; y < gh; ++y)
        for (uint32_t x = 0; x < gw; ++x)
            expected[size_t(y) * gw + x] = 0.25 * texelShare[size_t(y / 2) * d.width + x / 2] * n;
    test::TestRng rng{seed};
    for (uint32_t i = 0; i < n; ++i) {
        float pdf = 0.0f;
        const glm::vec3 dir = d.sample({rng.uniform(), rng.uniform(), rng.uniform()}, pdf);
        const glm::vec2 st = gpu::latLongImageFromDirection(dir);
        const uint32_t x = std::min(uint32_t(st.x * float(gw)), gw - 1);
        const uint32_t y = std::min(uint32_t(st.y * float(gh)), gh - 1);
        observed[size_t(y) * gw + x] += 1.0;
    }
    return test::chiSquare(observed, expected);
}

std::vector<double> tableShares(const EnvironmentDistribution& d) {
    std::vector<double> share;
    for (const gpu::AliasEntry& e : d.table)
        share.push_back(e.pdf);
    return share;
}

} // namespace

TEST(EnvSampling, ThePdfIntegratesToOne) {
    for (const NamedMap& m : maps()) {
        const EnvironmentDistribution d = precompute::buildEnvironmentDistribution(m.map);
        const uint32_t k = std::max(1u, 1024u / m.map.width);
        const double total = integral(d, k);
        std::printf("%s: integral of the pdf %.6f\n", m.name, total);
        EXPECT_NEAR(total, 1.0, 1e-3) << m.name;
    }
}

TEST(EnvSampling, TexelSharesFollowLuminanceTimesSine) {
    // The alias table's own probabilities (each slot's kept share plus what it lends) must
    // reproduce the texel shares; a bright texel's share is its luminance x sin(theta) share.
    // The pdfs are the ones the 2^24 uniforms realise (precompute::realiseAliasPdfs): each slot's
    // split is rounded to its 2^24 / n fractions, so they are within n / 2^24 of the ideal.
    const ImageF map = oneBrightTexel(16, 8, 5, 3);
    const EnvironmentDistribution d = precompute::buildEnvironmentDistribution(map);
    const double quantum = double(d.table.size()) / 16777216.0;
    std::vector<double> fromAlias(d.table.size(), 0.0);
    for (size_t i = 0; i < d.table.size(); ++i) {
        fromAlias[i] += d.table[i].threshold / double(d.table.size());
        fromAlias[d.table[i].alias] += (1.0 - d.table[i].threshold) / double(d.table.size());
    }
    double worst = 0.0, sum = 0.0;
    for (size_t i = 0; i < d.table.size(); ++i) {
        worst = std::max(worst, std::fabs(fromAlias[i] - d.table[i].pdf));
        sum += d.table[i].pdf;
    }
    std::printf("alias shares against realised pdfs: worst %.2e (bound %.2e)\n", worst, quantum);
    EXPECT_LE(worst, quantum);
    EXPECT_NEAR(sum, 1.0, 1e-6);
    const double sin3 = std::sin(M_PI * 3.5 / 8.0), weightBright = 1000.0 * sin3;
    double weightAll = 0.0;
    for (uint32_t y = 0; y < 8; ++y)
        weightAll += 16 * 0.01 * std::sin(M_PI * (y + 0.5) / 8.0);
    weightAll += (1000.0 - 0.01) * sin3;
    EXPECT_NEAR(d.table[3 * 16 + 5].pdf, weightBright / weightAll, quantum);
}

TEST(EnvSampling, SamplesFollowThePdf) {
    // One random stream per map (the same stream would make the maps' outcomes correlated).
    uint64_t seed = 100;
    for (const NamedMap& m : maps()) {
        if (m.map.pixelCount() > 4096) continue; // the chi-square needs several samples per cell
        const EnvironmentDistribution d = precompute::buildEnvironmentDistribution(m.map);
        const test::ChiSquareResult r = quarterChiSquare(d, tableShares(d), 1000000, ++seed);
        std::printf("%s: chi-square %.1f with %d degrees of freedom, p = %.3f\n", m.name, r.statistic,
                    r.degreesOfFreedom, r.pValue);
        EXPECT_GT(r.pValue, 1e-3) << m.name;
    }
}

TEST(EnvSampling, ChiSquareRejectsASamplerWithoutTheSine) {
    // Expectations from luminance alone (no sin(theta)): the sampler must fail against them.
    const ImageF map = randomMap(16, 8, 4);
    const EnvironmentDistribution d = precompute::buildEnvironmentDistribution(map);
    std::vector<double> luminanceOnly;
    double total = 0.0;
    for (size_t i = 0; i < map.pixelCount(); ++i) {
        const float* p = &map.pixels[i * 4];
        luminanceOnly.push_back(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]);
        total += luminanceOnly.back();
    }
    for (double& s : luminanceOnly)
        s /= total;
    EXPECT_LT(quarterChiSquare(d, luminanceOnly, 400000, 22).pValue, 1e-6);
}

TEST(EnvSampling, ThePolesGiveNoInfOrNan) {
    const EnvironmentDistribution d = precompute::buildEnvironmentDistribution(oneBrightTexel(16, 8, 11, 0));
    EXPECT_EQ(d.pdf({0.0f, 1.0f, 0.0f}), 0.0f) << "the north pole has no mass";
    EXPECT_EQ(d.pdf({0.0f, -1.0f, 0.0f}), 0.0f) << "the south pole has no mass";
    // Samples at the very edges of the top and bottom rows, and in the bright top-row texel.
    size_t zero = 0;
    for (float ux : {0.0f, 0.3f, 0.7071f, 0.99999994f})
        for (float uy : {0.0f, 0.5f, 0.99999994f})
            for (float uz : {0.0f, 1e-7f, 0.5f, 0.99999994f}) {
                float pdf = -1.0f;
                const glm::vec3 dir = d.sample({ux, uy, uz}, pdf);
                ASSERT_TRUE(std::isfinite(dir.x) && std::isfinite(dir.y) && std::isfinite(dir.z));
                ASSERT_TRUE(std::isfinite(pdf) && pdf >= 0.0f) << ux << " " << uy << " " << uz;
                if (pdf > 0.0f) {
                    EXPECT_TRUE(std::isfinite(1.0f / pdf));
                } else {
                    EXPECT_GT(std::fabs(dir.y), 0.9999f) << "only the poles may have pdf 0";
                    ++zero;
                }
            }
    std::printf("%zu of 48 edge samples landed on a pole (pdf 0: the caller drops them)\n", zero);
}

TEST(AliasTable, RealisedPdfsAreWhatTheUniformsPick) {
    // A power-of-two table takes the O(n) count; it must give what counting every one of the
    // 2^24 uniforms through the shared functions gives, and so must any other size.
    test::TestRng rng{5};
    for (uint32_t n : {1024u, 1000u}) {
        std::vector<double> weights(n);
        for (double& w : weights)
            w = rng.uniform() < 0.2 ? 1e-7 * rng.uniform() : rng.uniform() * rng.uniform();
        std::vector<gpu::AliasEntry> table = precompute::buildAliasTable(weights);
        precompute::realiseAliasPdfs(table);
        std::vector<uint32_t> count(n, 0);
        for (uint32_t k = 0; k < (1u << 24); ++k)
            ++count[precompute::sampleAlias(table, float(k) * (1.0f / 16777216.0f))];
        double worst = 0.0, sum = 0.0;
        for (uint32_t i = 0; i < n; ++i) {
            const double expected = count[i] / 16777216.0;
            worst = std::max(worst, std::fabs(double(table[i].pdf) - expected) / std::max(expected, 1.0 / 16777216.0));
            sum += table[i].pdf;
        }
        std::printf("%u slots: realised pdfs sum to %.7f, worst relative difference from the count %.2e\n", n, sum,
                    worst);
        EXPECT_LT(worst, 1e-6) << n;
        EXPECT_NEAR(sum, 1.0, 1e-5);
    }
}
