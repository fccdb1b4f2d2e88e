// The emitter list and its alias table: emissive triangles only, chosen in proportion to
// area x emitted luminance (chi-square), probabilities that sum to 1, and the alias table
// itself against weights with zeros, one item, and none positive.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "chi_square.h"
#include "precompute/alias_table.h"
#include "precompute/emitters.h"
#include "test_util.h"

using namespace penumbra;

namespace {

// A unit quad in the xy plane (two triangles), scaled.
Mesh quad(uint32_t material, float scale) {
    Mesh m;
    m.material = material;
    m.positions = {{0, 0, 0}, {scale, 0, 0}, {0, scale, 0}, {scale, scale, 0}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 2, 1, 3};
    return m;
}

Scene emitterScene() {
    Scene s;
    Material dark, warm, bright;
    warm.emissiveFactor = {1.0f, 0.5f, 0.25f};
    bright.emissiveFactor = {1.0f, 1.0f, 1.0f};
    bright.emissiveStrength = 4.0f;
    s.materials = {dark, warm, bright};
    s.meshes = {quad(0, 3.0f), quad(1, 2.0f), quad(2, 0.5f)};
    glm::mat4 mirrored(1.0f);
    mirrored[0][0] = -1.0f; // a mirroring instance: the winding flips, the area does not
    s.instances = {{0, glm::mat4(1.0f)}, {1, glm::mat4(1.0f)}, {2, mirrored}, {1, glm::mat4(2.0f)}};
    s.cameras = {Camera{}};
    return s;
}

} // namespace

TEST(Emitters, OnlyEmissiveTrianglesByPower) {
    const Scene scene = emitterScene();
    const WorldTriangles world = flattenTriangles(scene);
    const precompute::EmitterList list = precompute::buildEmitterList(scene, world);
    // Instances: dark quad (triangles 0-1), warm 2x2 (2-3), bright 0.5x0.5 (4-5), warm 4x4 (6-7).
    ASSERT_EQ(list.triangles, (std::vector<uint32_t>{2, 3, 4, 5, 6, 7}));
    const double warm = 0.2126 * 1.0 + 0.7152 * 0.5 + 0.0722 * 0.25, bright = 4.0;
    const double power[] = {warm * 2, warm * 2, bright * 0.125, bright * 0.125, warm * 8, warm * 8};
    double total = 0.0, sum = 0.0;
    for (double p : power)
        total += p;
    for (size_t i = 0; i < list.triangles.size(); ++i) {
        EXPECT_NEAR(list.table[i].pdf, power[i] / total, 1e-6) << i;
        EXPECT_FLOAT_EQ(list.selectionProbability(list.triangles[i]), list.table[i].pdf);
        sum += list.table[i].pdf;
    }
    EXPECT_NEAR(sum, 1.0, 1e-6);
    EXPECT_EQ(list.selectionProbability(0), 0.0f) << "the dark quad emits nothing";
    EXPECT_FLOAT_EQ(list.areas[4], 8.0f);
    // Sampled frequencies follow the powers.
    test::TestRng rng{12};
    std::vector<double> observed(list.triangles.size(), 0.0), expected;
    constexpr int kSamples = 600000;
    for (int i = 0; i < kSamples; ++i)
        observed[precompute::sampleAlias(list.table, rng.uniform())] += 1.0;
    for (double p : power)
        expected.push_back(p / total * kSamples);
    const test::ChiSquareResult r = test::chiSquare(observed, expected);
    std::printf("emitter choice: chi-square %.2f with %d degrees of freedom, p = %.3f\n", r.statistic,
                r.degreesOfFreedom, r.pValue);
    EXPECT_GT(r.pValue, 1e-3);
}

TEST(Emitters, NoEmissionNoList) {
    Scene scene = emitterScene();
    for (Material& m : scene.materials)
        m.emissiveFactor = glm::vec3(0.0f);
    EXPECT_TRUE(precompute::buildEmitterList(scene, flattenTriangles(scene)).empty());
}

TEST(AliasTable, ZerosOneItemAndNothingPositive) {
    const std::vector<double> withZeros = {0.0, 3.0, 0.0, 1.0};
    const auto t = precompute::buildAliasTable(withZeros);
    test::TestRng rng{4};
    std::vector<int> counts(4, 0);
    for (int i = 0; i < 100000; ++i)
        ++counts[precompute::sampleAlias(t, rng.uniform())];
    EXPECT_EQ(counts[0] + counts[2], 0) << "zero weight is never chosen";
    EXPECT_NEAR(counts[1] / 100000.0, 0.75, 0.01);
    const std::vector<double> one = {5.0};
    EXPECT_EQ(precompute::sampleAlias(precompute::buildAliasTable(one), 0.999f), 0u);
    const std::vector<double> none = {0.0, -1.0, NAN};
    const auto uniform = precompute::buildAliasTable(none);
    for (const gpu::AliasEntry& e : uniform)
        EXPECT_FLOAT_EQ(e.pdf, 1.0f / 3.0f) << "nothing positive: uniform";
    EXPECT_EQ(precompute::sampleAlias(uniform, 0.0f), 0u);
    EXPECT_EQ(precompute::sampleAlias(uniform, 0.99999994f), 2u);
}
