// The path tracer's random numbers (shared/random.h) and MIS weights (shared/mis.h): uniform
// per dimension, independent between dimensions, pixels and samples (chi-square), a pure
// function of its inputs; the power heuristic's limits and that the two weights sum to 1;
// the G-buffer's Sobol jitter (precompute::jitter): stratified, and paired with the path
// tracer's per-pixel groups as their own pixel offsets are.
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "chi_square.h"
#include "precompute/view.h"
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

// The first points of Sobol's dimensions 0..3 (Joe and Kuo's numbers), before scrambling.
TEST(Sobol, TheFirstPointsAreSobols) {
    const double expected[8][4] = {{0, 0, 0, 0},
                                   {0.5, 0.5, 0.5, 0.5},
                                   {0.25, 0.75, 0.75, 0.75},
                                   {0.75, 0.25, 0.25, 0.25},
                                   {0.125, 0.625, 0.375, 0.125},
                                   {0.625, 0.125, 0.875, 0.625},
                                   {0.375, 0.375, 0.625, 0.875},
                                   {0.875, 0.875, 0.125, 0.375}};
    for (uint32_t i = 0; i < 8; ++i) {
        const glm::uvec4 x = gpu::sobol4(i);
        for (int d = 0; d < 4; ++d)
            EXPECT_EQ(double(x[d]) / 4294967296.0, expected[i][d]) << "point " << i << ", dimension " << d;
    }
    // Dimension 3's last direction number (index bit 31), from the recurrence.
    EXPECT_EQ(gpu::sobol4(0x80000000u).w, 0x50050093u);
    EXPECT_EQ(gpu::sobol4(0x80000000u).z, 0xC5005555u);
}

// sobol4's straight-line form (dimensions 0 and 1 by bit tricks, 2 and 3 from the table)
// equals the recurrences it stands for, read bit by bit: at every index below 2^17, at the
// single bits, and at 2^18 hashed ones.
TEST(Sobol, TheStraightLineFormIsTheRecurrence) {
    const auto recurrence = [](uint32_t index) {
        glm::uvec4 x(0u);
        uint32_t v0 = 0x80000000u, v1 = 0x80000000u;
        uint32_t v2a = 0x80000000u, v2b = 0xC0000000u;
        uint32_t v3a = 0x80000000u, v3b = 0xC0000000u, v3c = 0x20000000u;
        for (; index != 0u; index >>= 1u) {
            if ((index & 1u) != 0u) x ^= glm::uvec4(v0, v1, v2a, v3a);
            v0 >>= 1u;
            v1 ^= v1 >> 1u;
            const uint32_t n2 = v2a ^ (v2a >> 2u) ^ v2b;
            v2a = v2b;
            v2b = n2;
            const uint32_t n3 = v3a ^ (v3a >> 3u) ^ v3b;
            v3a = v3b;
            v3b = v3c;
            v3c = n3;
        }
        return x;
    };
    std::vector<uint32_t> indices;
    for (uint32_t i = 0; i < (1u << 17); ++i)
        indices.push_back(i);
    for (uint32_t k = 0; k < 32; ++k)
        indices.push_back(1u << k);
    indices.push_back(0xFFFFFFFFu);
    for (uint32_t i = 0; i < (1u << 18); ++i)
        indices.push_back(gpu::pcg4d(glm::uvec4(i, 7u, 11u, 13u)).x);
    uint32_t wrong = 0;
    for (uint32_t i : indices)
        wrong += gpu::sobol4(i) != recurrence(i) ? 1u : 0u;
    EXPECT_EQ(wrong, 0u);
}

// Owen scrambling keeps Sobol's stratification: every power-of-two prefix of one pixel's
// samples puts exactly one point in each of n intervals of every dimension and in each cell
// of every n = 4^k grid of dimensions (0, 1) (a (0, 2)-sequence: the pixel position, and the
// material sample's first two numbers); and over pixels each number is uniform and the
// groups are independent. (Dimensions 2 and 3 are not a (0, 2)-sequence together.)
TEST(Sobol, ScrambledPrefixesStayStratified) {
    for (uint32_t pixel = 0; pixel < 64; ++pixel)
        for (uint32_t group = 0; group < 6; ++group)
            for (uint32_t n : {4u, 16u, 64u, 256u}) {
                std::vector<int> cells1(4 * n, 0), cellsA(n, 0);
                const uint32_t side = uint32_t(std::lround(std::sqrt(double(n))));
                for (uint32_t i = 0; i < n; ++i) {
                    const glm::vec4 u = gpu::sobol4Owen(12345u, {pixel, 7u}, i, group);
                    for (int d = 0; d < 4; ++d) {
                        ASSERT_GE(u[d], 0.0f);
                        ASSERT_LT(u[d], 1.0f);
                        ++cells1[size_t(d) * n + uint32_t(u[d] * float(n))];
                    }
                    ++cellsA[uint32_t(u.x * float(side)) * side + uint32_t(u.y * float(side))];
                }
                for (int c : cells1)
                    ASSERT_EQ(c, 1) << "pixel " << pixel << " group " << group << " n " << n;
                for (int c : cellsA)
                    ASSERT_EQ(c, 1) << "pixel " << pixel << " group " << group << " n " << n;
            }
    // Across pixels: the mean of each number, and the correlation between groups' first numbers.
    double sum = 0, cross = 0;
    const int pixels = 20000;
    for (int p = 0; p < pixels; ++p) {
        const glm::vec4 a = gpu::sobol4Owen(9u, {uint32_t(p), 3u}, 5, 1),
                        b = gpu::sobol4Owen(9u, {uint32_t(p), 3u}, 5, 2);
        sum += a.x + a.y + a.z + a.w;
        cross += (a.x - 0.5) * (b.x - 0.5);
    }
    EXPECT_NEAR(sum / (4.0 * pixels), 0.5, 4 * std::sqrt(1.0 / 12.0 / (4.0 * pixels)));
    EXPECT_NEAR(cross / pixels, 0.0, 4 * (1.0 / 12.0) / std::sqrt(double(pixels)));
}

// The G-buffer's per-sample jitter (precompute::jitter) with the Sobol sampler: every
// power-of-two prefix puts one offset in each elementary interval of the pixel (a (0, 2)-
// sequence: n = 2^m offsets, one in each cell of every 2^a x 2^(m - a) grid), in [-0.5, 0.5)
// and another sequence for another seed; the pixel centre for a single frame of one sample.
TEST(Jitter, SobolPrefixesAreStratifiedInThePixel) {
    RenderSettings s;
    s.spp = 2;
    for (uint64_t seed = 0; seed < 16; ++seed)
        for (uint32_t m = 1; m <= 8; ++m) {
            const uint32_t n = 1u << m;
            for (uint32_t a = 0; a <= m; ++a) {
                std::vector<int> cells(n, 0);
                for (uint32_t i = 0; i < n; ++i) {
                    const glm::vec2 j = precompute::jitter(seed, i, s);
                    ASSERT_TRUE(j.x >= -0.5f && j.x < 0.5f && j.y >= -0.5f && j.y < 0.5f) << "seed " << seed;
                    ++cells[(uint32_t((j.y + 0.5f) * float(1u << (m - a))) << a) +
                            uint32_t((j.x + 0.5f) * float(1u << a))];
                }
                for (int c : cells)
                    ASSERT_EQ(c, 1) << "seed " << seed << ", " << n << " samples, " << (1u << a) << " x "
                                    << (1u << (m - a)) << " cells";
            }
        }
    EXPECT_NE(precompute::jitter(1, 3, s), precompute::jitter(2, 3, s));
    EXPECT_EQ(precompute::jitter(1, 3, s), precompute::jitter(1, 3, s));
    s.spp = 1;
    EXPECT_EQ(precompute::jitter(1, 0, s), glm::vec2(0.0f));
    s.accumulate = true;
    EXPECT_NE(precompute::jitter(1, 0, s), glm::vec2(0.0f));
}

// Hybrid quality pairs one jitter sequence for the whole image with each pixel's own Sobol
// groups (the path's later dimensions): in every pixel the pairs must look as independent as
// reference quality's pixel offsets (group 0) and its later groups do. Both pairings go
// through hashed index shuffles, so neither is a uniformly random one (a chi-square over 8 x 8
// cells of 4096 pairs averages about 57 for both, against 49 for independent pairs of two
// stratified sequences); two scramblings of one Sobol dimension over the same index would
// lie on a few of the cells (checked too: rejected).
TEST(Jitter, PairsWithEachPixelsSobolGroupsAsReferencesOffsetsDo) {
    RenderSettings s;
    s.spp = 2;
    const uint64_t seed = 3;
    const uint32_t folded = gpu::foldSeed(seed);
    const int n = 4096, k = 8;
    double jitterSum = 0.0, referenceSum = 0.0, worst = 0.0;
    int pairings = 0;
    for (uint32_t pixel = 0; pixel < 16; ++pixel)
        for (uint32_t group = 1; group < 4; ++group)
            for (int j = 0; j < 2; ++j)
                for (int d = 0; d < 2; ++d) {
                    const glm::uvec2 at(pixel * 37u, 11u);
                    const double hybrid = pairChiSquare(n, k, [&](int i) {
                                              const float u = gpu::sobol4Owen(folded, at, uint32_t(i), group)[d];
                                              return glm::vec2(precompute::jitter(seed, uint32_t(i), s)[j] + 0.5f, u);
                                          }).statistic;
                    const double reference = pairChiSquare(n, k, [&](int i) {
                                                 return glm::vec2(gpu::sobol4Owen(folded, at, uint32_t(i), 0u)[j],
                                                                  gpu::sobol4Owen(folded, at, uint32_t(i), group)[d]);
                                             }).statistic;
                    jitterSum += hybrid;
                    referenceSum += reference;
                    worst = std::max(worst, hybrid);
                    ++pairings;
                }
    std::printf("mean chi-square over %d pairings: jitter with the groups %.1f (worst %.1f), reference's offsets "
                "with them %.1f\n",
                pairings, jitterSum / pairings, worst, referenceSum / pairings);
    EXPECT_LE(jitterSum, 1.2 * referenceSum);
    EXPECT_LE(worst, 400.0);
    const double together = pairChiSquare(n, k, [](int i) {
                                const glm::uvec4 x = gpu::sobol4(uint32_t(i));
                                return glm::vec2(gpu::unitFloat(gpu::nestedUniformScramble(x.x, 0x1234567u)),
                                                 gpu::unitFloat(gpu::nestedUniformScramble(x.x, 0x89abcdefu)));
                            }).statistic;
    std::printf("two scramblings of one dimension: chi-square %.0f\n", together);
    EXPECT_GT(together, 400.0);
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
