// The path tracer's random numbers (shared/random.h) and MIS weights (shared/mis.h): uniform
// per dimension, independent between dimensions, pixels and samples (chi-square), a pure
// function of its inputs; the power heuristic's limits and that the two weights sum to 1.
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "chi_square.h"
#include "shared/mis.h"
#include "shared/random.h"

using namespace penumbra;

namespace {

// Chi-square of n pairs (x, y) over a k x k grid.
template <typename F> test::ChiSquareResult pairChiSquare(int n, int k, F pair) {
    std::vector<double> observed(size_t(k) * k, 0.0), expected(size_t(k) * k, double(n) / (k * k));
    for (int i = 0; i < n; ++i) {
        const glm::vec2 p = pair(i);
        const int x = std::min(int(p.x * float(k)), k - 1), y = std::min(int(p.y * float(k)), k - 1);
        observed[size_t(y) * k + x] += 1.0;
    }
    return test::chiSquare(observed, expected);
}

} // namespace

TEST(Random, UniformAndIndependent) {
    const uint32_t seed = gpu::foldSeed(0x123456789ABCDEFull);
    struct Check {
        const char* what;
        std::function<glm::vec2(int)> pair;
    };
    const Check checks[] = {
        {"x and y of one group",
         [&](int i) {
             return glm::vec2(gpu::random4(seed, {uint32_t(i % 512), uint32_t(i / 512)}, 0, 0));
         }},
        {"z and w of one group",
         [&](int i) {
             const glm::vec4 r = gpu::random4(seed, {uint32_t(i % 512), uint32_t(i / 512)}, 3, 1);
             return glm::vec2(r.z, r.w);
         }},
        {"neighbouring pixels",
         [&](int i) {
             const glm::uvec2 p(uint32_t(i % 512), uint32_t(i / 512));
             return glm::vec2(gpu::random4(seed, p, 0, 0).x, gpu::random4(seed, p + glm::uvec2(1, 0), 0, 0).x);
         }},
        {"consecutive samples",
         [&](int i) {
             return glm::vec2(gpu::random4(seed, {7, 9}, uint32_t(i), 2).x,
                              gpu::random4(seed, {7, 9}, uint32_t(i + 1), 2).x);
         }},
        {"neighbouring groups",
         [&](int i) {
             return glm::vec2(gpu::random4(seed, {5, 5}, uint32_t(i), 3).y,
                              gpu::random4(seed, {5, 5}, uint32_t(i), 4).y);
         }},
        {"neighbouring seeds",
         [&](int i) {
             return glm::vec2(gpu::random4(seed, {uint32_t(i), 1}, 0, 0).x,
                              gpu::random4(seed + 1, {uint32_t(i), 1}, 0, 0).x);
         }},
    };
    for (const Check& c : checks) {
        const test::ChiSquareResult r = pairChiSquare(1 << 20, 32, c.pair);
        std::printf("%s: chi-square %.1f with %d degrees of freedom, p = %.3f\n", c.what, r.statistic,
                    r.degreesOfFreedom, r.pValue);
        EXPECT_GT(r.pValue, 1e-3) << c.what;
    }
}

TEST(Random, APureFunctionOfItsInputs) {
    EXPECT_EQ(gpu::random4(1, {2, 3}, 4, 5), gpu::random4(1, {2, 3}, 4, 5));
    EXPECT_NE(gpu::random4(1, {2, 3}, 4, 5), gpu::random4(2, {2, 3}, 4, 5));
    EXPECT_NE(gpu::foldSeed(1), gpu::foldSeed(1ull << 32 | 2));
    for (int i = 0; i < 1000; ++i) {
        const glm::vec4 r = gpu::random4(9, {uint32_t(i), 0}, 0, 0);
        for (int c = 0; c < 4; ++c)
            ASSERT_TRUE(r[c] >= 0.0f && r[c] < 1.0f);
    }
}

TEST(Mis, PowerHeuristic) {
    EXPECT_FLOAT_EQ(gpu::powerHeuristic(1.0f, 1.0f), 0.5f);
    EXPECT_FLOAT_EQ(gpu::powerHeuristic(3.0f, 1.0f), 0.9f);
    EXPECT_EQ(gpu::powerHeuristic(2.0f, 0.0f), 1.0f);
    EXPECT_EQ(gpu::powerHeuristic(0.0f, 2.0f), 0.0f);
    EXPECT_EQ(gpu::powerHeuristic(0.0f, 0.0f), 0.0f);
    const float big = std::numeric_limits<float>::max(), tiny = std::numeric_limits<float>::denorm_min();
    EXPECT_FLOAT_EQ(gpu::powerHeuristic(big, 1.0f), 1.0f);
    EXPECT_FLOAT_EQ(gpu::powerHeuristic(tiny, big), 0.0f);
    EXPECT_EQ(gpu::powerHeuristic(NAN, 1.0f), 0.0f);
    for (float a : {1e-20f, 0.3f, 7.0f, 1e20f})
        for (float b : {1e-20f, 0.3f, 7.0f, 1e20f}) {
            const float w = gpu::powerHeuristic(a, b) + gpu::powerHeuristic(b, a);
            EXPECT_NEAR(w, 1.0f, 1e-6f) << a << " " << b;
        }
}
