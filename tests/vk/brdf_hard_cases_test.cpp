// Issue 6's hard cases for the BRDFs, run on the SPIR-V that renders (tests/shaders/
// brdf_check.comp and brdf_sampling_check.comp compile shared/brdf.h and
// shared/brdf_sampling.h as the passes do): evaluation and sampling stay finite and
// non-negative over sweeps of grazing cosines, roughness down to 0, opposite view and light,
// zero-length, denormal and slightly-too-long vectors; and a white metal's directional albedo
// never exceeds 1.01, with the energy that single scattering loses printed against roughness.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/brdf_check.h"
#include "../shaders/brdf_sampling_check.h"
#include "../shaders/material_sample_check.h"
#include "brdf_check.comp.spv.h"
#include "brdf_sampling_check.comp.spv.h"
#include "compute_device.h"
#include "material_sample_check.comp.spv.h"
#include "precompute/dfg_table.h"
#include "test_util.h"

using namespace penumbra;
using glm::vec3;

namespace {

constexpr float kCosines[] = {0.0f, 1e-7f, 1e-5f, 1e-3f, 0.1f, 0.5f, 0.9f, 1.0f};
constexpr float kRoughnesses[] = {0.0f, 1e-6f, 1e-3f, 0.01f, 0.1f, 0.5f, 1.0f};

vec3 atCosine(float c, float phi) {
    const float s = std::sqrt(std::max(0.0f, 1.0f - c * c));
    return {s * std::cos(phi), s * std::sin(phi), c};
}

// The awkward vectors beside the cosine sweep: zero, denormal, a bit too long, v = -l.
std::vector<std::pair<vec3, vec3>> oddPairs() {
    const vec3 up(0, 0, 1), tilted = glm::normalize(vec3(0.3f, 0.1f, 0.9f));
    return {{vec3(0.0f), up},
            {up, vec3(0.0f)},
            {vec3(1e-40f, 0.0f, 1e-40f), up},
            {up, vec3(0.0f, 1e-40f, 1e-40f)},
            {up * (1.0f + 1e-6f), up * (1.0f + 1e-6f)},
            {tilted * (1.0f + 1e-6f), up},
            {tilted, -tilted},
            {up, -up},
            {vec3(1e-20f, 0.0f, 1.0f), vec3(-1e-20f, 0.0f, 1.0f)}};
}

bool finiteNonNegative(vec3 f) {
    return std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z) && f.x >= 0.0f && f.y >= 0.0f && f.z >= 0.0f;
}

gpu::BrdfSurface surface(uint32_t model, float roughness, float metallic) {
    return {vec3(0.9f, 0.6f, 0.3f), metallic, vec3(1.0f), roughness, 1.0f, model};
}

// A white metal's sampling case for stratum (i, j) of a grid x grid layout.
gpu::BrdfSamplingCase whiteMetalSample(uint32_t model, float roughness, vec3 n, vec3 v, int i, int j, int grid) {
    return {{vec3(1.0f), 1.0f, vec3(1.0f), roughness, 1.0f, model},
            n,
            v,
            vec3(0.5f, (float(i) + 0.5f) / float(grid),
                 (float(j) + 0.5f) / float(grid)), // u.x picks the lobe (1 for a metal)
            vec3(0.0f),
            0.0f};
}

// Samples every case on the device, then evaluates the BRDF there at each sampled direction
// (the normal where the sample has no pdf): f for f cos / pdf.
Result<std::vector<gpu::BrdfCheckCase>> sampleThenEvaluate(test::ComputeDevice& d,
                                                           std::vector<gpu::BrdfSamplingCase>& samples) {
    PENUMBRA_TRY(d.runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_sampling_check_comp), samples));
    std::vector<gpu::BrdfCheckCase> evals;
    evals.reserve(samples.size());
    for (const gpu::BrdfSamplingCase& c : samples)
        evals.push_back({c.surface, c.n, c.v, c.pdf > 0.0f ? c.l : c.n, vec3(0.0f)});
    PENUMBRA_TRY(d.runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_check_comp), evals));
    return evals;
}

} // namespace

TEST(BrdfHardCases, EvaluationAndSamplingStayFinite) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    std::vector<gpu::BrdfCheckCase> evals;
    std::vector<gpu::BrdfSamplingCase> samples;
    const vec3 n(0, 0, 1);
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (float roughness : kRoughnesses)
            for (float metallic : {0.0f, 1.0f}) {
                const gpu::BrdfSurface s = surface(model, roughness, metallic);
                std::vector<std::pair<vec3, vec3>> pairs = oddPairs();
                for (float cv : kCosines)
                    for (float cl : kCosines)
                        for (float phi : {0.0f, 1.5707964f, 3.1415927f})
                            pairs.push_back({atCosine(cv, 0.0f), atCosine(cl, phi)});
                for (const auto& [v, l] : pairs) {
                    evals.push_back({s, n, v, l, vec3(0.0f)});
                    for (float u0 : {0.0f, 1e-7f, 0.3f, 0.99999994f})
                        for (float u1 : {0.0f, 0.5f, 0.99999994f})
                            samples.push_back({s, n, v, vec3(u0, u1, 0.7f), vec3(0.0f), 0.0f});
                }
            }
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_check_comp), evals);
    ASSERT_TRUE(ran) << ran.error().message;
    ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_sampling_check_comp), samples);
    ASSERT_TRUE(ran) << ran.error().message;
    size_t badEvals = 0, badSamples = 0, unitless = 0;
    for (const gpu::BrdfCheckCase& c : evals)
        badEvals += !finiteNonNegative(c.f);
    for (const gpu::BrdfSamplingCase& c : samples) {
        const bool finite = std::isfinite(c.l.x) && std::isfinite(c.l.y) && std::isfinite(c.l.z);
        const bool bad = !finite || !std::isfinite(c.pdf) || c.pdf < 0.0f;
        if (bad && badSamples < 4) // name the first few
            std::printf("  bad sample: model %u, roughness %g, v (%g %g %g), u (%g %g) -> l (%g %g %g), pdf %g\n",
                        c.surface.model, double(c.surface.roughness), double(c.v.x), double(c.v.y), double(c.v.z),
                        double(c.u.x), double(c.u.y), double(c.l.x), double(c.l.y), double(c.l.z), double(c.pdf));
        badSamples += bad;
        if (finite && c.pdf > 0.0f) unitless += std::fabs(glm::length(c.l) - 1.0f) > 1e-4f;
    }
    std::printf("%zu evaluations: %zu non-finite or negative; %zu samples: %zu non-finite or negative pdfs, %zu "
                "directions with a pdf that are not unit length\n",
                evals.size(), badEvals, samples.size(), badSamples, unitless);
    EXPECT_EQ(badEvals, 0u);
    EXPECT_EQ(badSamples, 0u);
    EXPECT_EQ(unitless, 0u);
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}

TEST(BrdfHardCases, AWhiteMetalReflectsAtMostWhatArrives) {
    // Directional albedo E(mu) = integral of f cos over the hemisphere, estimated as the mean
    // of f cos / pdf over a stratified grid of the material's own samples: sampled on the
    // device, evaluated on the device. Single scattering: at most 1.01 for every model,
    // roughness and angle, and its loss printed as the hemispherical average 2 integral
    // E(mu) mu dmu against roughness. With multiple-scattering compensation (the boost 1 / E - 1
    // from the directional-albedo table at each angle, as the passes compute it), the same
    // average is within 1% of 1 for every model and roughness.
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    constexpr int kGrid = 64; // 64 x 64 stratified samples per (model, roughness, angle)
    constexpr int kAngles = 16;
    const float roughnesses[] = {0.05f, 0.25f, 0.5f, 0.75f, 1.0f};
    std::vector<uint32_t> models;
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        models.push_back(model);
    const vec3 n(0, 0, 1);
    std::vector<gpu::BrdfSamplingCase> samples;
    for (bool compensated : {false, true})
        for (uint32_t model : models)
            for (float roughness : roughnesses)
                for (int a = 0; a < kAngles; ++a) {
                    const float mu = (float(a) + 0.5f) / kAngles;
                    const vec3 v = atCosine(mu, 0.0f);
                    const glm::vec2 ab = precompute::dfgLookup(model, roughness, mu);
                    for (int i = 0; i < kGrid; ++i)
                        for (int j = 0; j < kGrid; ++j) {
                            samples.push_back(whiteMetalSample(model, roughness, n, v, i, j, kGrid));
                            if (compensated) samples.back().surface.energyBoost = gpu::brdfEnergyBoost(ab.x + ab.y);
                        }
                }
    // In runs of 2^19 cases: one buffer of every case would pass the 128 MiB a storage buffer
    // may span.
    std::vector<gpu::BrdfCheckCase> evals;
    for (size_t first = 0; first < samples.size(); first += size_t(1) << 19) {
        const size_t last = std::min(samples.size(), first + (size_t(1) << 19));
        std::vector<gpu::BrdfSamplingCase> run(samples.begin() + std::ptrdiff_t(first),
                                               samples.begin() + std::ptrdiff_t(last));
        auto ran = sampleThenEvaluate(*d, run);
        ASSERT_TRUE(ran) << ran.error().message;
        std::copy(run.begin(), run.end(), samples.begin() + std::ptrdiff_t(first));
        evals.insert(evals.end(), ran->begin(), ran->end());
    }
    size_t k = 0;
    double worst = 0.0, worstCompensated = 0.0, worstAverage = 0.0;
    for (bool compensated : {false, true})
        for (uint32_t model : models) {
            std::printf("%s white metal%s, hemispherical average albedo by roughness:", test::brdfModelName(model),
                        compensated ? ", compensated" : "");
            for (float roughness : roughnesses) {
                double average = 0.0, lowest = 2.0, highest = 0.0;
                for (int a = 0; a < kAngles; ++a) {
                    double sum = 0.0;
                    for (int s = 0; s < kGrid * kGrid; ++s, ++k) {
                        const gpu::BrdfSamplingCase& c = samples[k];
                        if (!(c.pdf > 0.0f)) continue;
                        sum += double(evals[k].f.y) * double(glm::dot(c.n, c.l)) / double(c.pdf);
                    }
                    const double albedo = sum / (kGrid * kGrid), mu = (a + 0.5) / kAngles;
                    (compensated ? worstCompensated : worst) = std::max(compensated ? worstCompensated : worst, albedo);
                    lowest = std::min(lowest, albedo);
                    highest = std::max(highest, albedo);
                    average += 2.0 * albedo * mu / kAngles;
                }
                std::printf(" %.2f: %.3f", double(roughness), average);
                if (compensated) {
                    std::printf(" (%.3f..%.3f)", lowest, highest);
                    worstAverage = std::max(worstAverage, std::fabs(average - 1.0));
                    EXPECT_NEAR(average, 1.0, 0.01) << test::brdfModelName(model) << " roughness " << roughness;
                }
                if (!compensated && model == gpu::kBrdfGgx && roughness == 1.0f) {
                    // Single scattering at alpha = 1 keeps well under half.
                    EXPECT_GT(average, 0.3);
                    EXPECT_LT(average, 0.6);
                }
            }
            std::printf("\n");
        }
    std::printf("largest directional albedo: %.4f single scattering, %.4f compensated; compensated averages within "
                "%.4f of 1\n",
                worst, worstCompensated, worstAverage);
    EXPECT_LE(worst, 1.01);
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}

TEST(BrdfHardCases, SmoothLobesApproachTheMirror) {
    // A white metal seen 30 degrees off the normal, sampled on the device as the path tracer
    // samples it (sampleMaterialWeighted). Below alpha 1e-3 (roughness 0 and 0.03) the lobe is
    // the exact mirror: every sample is the delta, along the mirror direction, with weight
    // exactly 1 (Schlick's factor of a white metal). Just above it (roughness 0.0317, alpha
    // 1.005e-3, the narrowest lobe) the samples gather within a degree or two of the mirror and
    // their weights f cos / pdf average 1: the lobe meets the mirror without a jump. Blinn-Phong
    // at the lecture's sharpest exponent, 500 (roughness 0.251; docs/techniques.md, section 5.9),
    // is a narrow lobe a few degrees wide.
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    const vec3 n(0, 0, 1), v = atCosine(std::cos(0.5236f), 0.0f), mirror = 2.0f * glm::dot(n, v) * n - v;
    struct Limit {
        uint32_t model;
        float roughness;
        bool delta;
        float degrees; // this share of the samples falls within `degrees` of the mirror
        double share;
        double tolerance; // the mean weight's distance from 1
    };
    // GGX keeps long tails even at alpha = 1e-3 (5% of its reflections lie beyond 0.5 degrees,
    // 1% beyond 1.1), Beckmann and Blinn-Phong do not. At exponent 500 Blinn-Phong is a glossy
    // lobe that keeps 97% of the energy at this angle, not yet a mirror.
    const Limit limits[] = {{gpu::kBrdfGgx, 0.0f, true, 1e-3f, 1.0, 1e-6},
                            {gpu::kBrdfGgx, 0.03f, true, 1e-3f, 1.0, 1e-6},
                            {gpu::kBrdfGgxCorrelated, 0.0f, true, 1e-3f, 1.0, 1e-6},
                            {gpu::kBrdfBeckmann, 0.0f, true, 1e-3f, 1.0, 1e-6},
                            {gpu::kBrdfBlinnPhong, 0.0f, true, 1e-3f, 1.0, 1e-6},
                            {gpu::kBrdfGgx, 0.0317f, false, 2.0f, 0.99, 0.02},
                            {gpu::kBrdfGgxCorrelated, 0.0317f, false, 2.0f, 0.99, 0.02},
                            {gpu::kBrdfBeckmann, 0.0317f, false, 0.5f, 0.99, 0.02},
                            {gpu::kBrdfBlinnPhong, 0.0317f, false, 0.5f, 0.99, 0.02},
                            {gpu::kBrdfBlinnPhong, 0.251f, false, 15.0f, 0.97, 0.05}};
    constexpr int kGrid = 48;
    std::vector<gpu::MaterialSampleCase> samples;
    for (const Limit& lim : limits)
        for (int i = 0; i < kGrid; ++i)
            for (int j = 0; j < kGrid; ++j)
                samples.push_back({{vec3(1.0f), 1.0f, vec3(1.0f), lim.roughness, 1.0f, lim.model},
                                   n,
                                   v,
                                   vec3(0.5f, (float(i) + 0.5f) / float(kGrid), (float(j) + 0.5f) / float(kGrid)),
                                   vec3(0.0f),
                                   0.0f,
                                   vec3(0.0f),
                                   0u});
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_material_sample_check_comp), samples);
    ASSERT_TRUE(ran) << ran.error().message;
    for (size_t k = 0; k < std::size(limits); ++k) {
        size_t within = 0, nonFinite = 0, deltas = 0;
        double weight = 0.0, worstAngle = 0.0, worstWeight = 0.0;
        for (int s = 0; s < kGrid * kGrid; ++s) {
            const gpu::MaterialSampleCase& c = samples[k * kGrid * kGrid + size_t(s)];
            const float w = c.weight.y;
            nonFinite += !std::isfinite(c.pdf) || !std::isfinite(w);
            deltas += c.delta;
            const double angle =
                std::acos(std::clamp(double(glm::dot(glm::normalize(c.l), mirror)), -1.0, 1.0)) * 180.0 / M_PI;
            worstAngle = std::max(worstAngle, angle);
            worstWeight = std::max(worstWeight, std::fabs(double(w) - 1.0));
            within += angle <= limits[k].degrees;
            weight += w / (kGrid * kGrid);
        }
        const double share = double(within) / (kGrid * kGrid);
        std::printf(
            "%s, roughness %.4f: %zu of %d samples the mirror's delta, %.1f%% within %.3g degrees of the mirror "
            "(farthest %.4f), mean weight %.4f (farthest from 1 by %.2e), %zu non-finite\n",
            test::brdfModelName(limits[k].model), double(limits[k].roughness), deltas, kGrid * kGrid, 100.0 * share,
            double(limits[k].degrees), worstAngle, weight, worstWeight, nonFinite);
        EXPECT_EQ(nonFinite, 0u);
        EXPECT_EQ(deltas, limits[k].delta ? size_t(kGrid * kGrid) : 0u);
        EXPECT_GE(share, limits[k].share)
            << test::brdfModelName(limits[k].model) << " roughness " << limits[k].roughness;
        EXPECT_NEAR(weight, 1.0, limits[k].tolerance)
            << test::brdfModelName(limits[k].model) << " roughness " << limits[k].roughness;
        if (limits[k].delta) {
            EXPECT_EQ(worstWeight, 0.0) << "a white mirror reflects everything";
        }
    }
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}

TEST(BrdfHardCases, SampleWeightsMatchEvaluationAndModelsAreReciprocal) {
    // On the device: every material sample's weight (what the path tracer multiplies by)
    // equals f cos / pdf from the evaluation of the same direction within 1e-3 relative, and a
    // sample without a pdf carries no weight; f(v, l) = f(l, v) within 1e-5 relative for every
    // model. Energy compensation scales the lobe by a factor of N.V alone: not reciprocal, and
    // the test states by how much.
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    test::TestRng rng{23};
    const vec3 n(0, 0, 1);
    std::vector<gpu::MaterialSampleCase> samples;
    std::vector<gpu::BrdfCheckCase> pairs;
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (int i = 0; i < 4000; ++i) {
            const gpu::BrdfSurface s{vec3(rng.uniform(), rng.uniform(), rng.uniform()),
                                     rng.uniform() < 0.3f ? 1.0f : rng.uniform(),
                                     vec3(1.0f),
                                     0.04f + 0.96f * rng.uniform(),
                                     rng.uniform(),
                                     model,
                                     0.0f};
            const vec3 v = atCosine(std::max(rng.uniform(), 1e-3f), 6.2832f * rng.uniform());
            const vec3 l = atCosine(std::max(rng.uniform(), 1e-3f), 6.2832f * rng.uniform());
            samples.push_back(
                {s, n, v, vec3(rng.uniform(), rng.uniform(), rng.uniform()), vec3(0.0f), 0.0f, vec3(0.0f), 0u});
            pairs.push_back({s, n, v, l, vec3(0.0f)});
            pairs.push_back({s, n, l, v, vec3(0.0f)});
            // Compensation as the passes apply it: the boost for the view's N.V.
            auto boosted = [&](vec3 view) {
                gpu::BrdfSurface c = s;
                const glm::vec2 ab = precompute::dfgLookup(model, s.roughness, view.z);
                c.energyBoost = gpu::brdfEnergyBoost(ab.x + ab.y);
                return c;
            };
            pairs.push_back({boosted(v), n, v, l, vec3(0.0f)});
            pairs.push_back({boosted(l), n, l, v, vec3(0.0f)});
        }
    auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_material_sample_check_comp), samples);
    ASSERT_TRUE(ran) << ran.error().message;
    std::vector<gpu::BrdfCheckCase> evals;
    for (const gpu::MaterialSampleCase& c : samples)
        evals.push_back({c.surface, c.n, c.v, c.pdf > 0.0f ? c.l : c.n, vec3(0.0f)});
    auto ranEvals = d->runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_check_comp), evals);
    ASSERT_TRUE(ranEvals) << ranEvals.error().message;
    auto ranPairs = d->runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_check_comp), pairs);
    ASSERT_TRUE(ranPairs) << ranPairs.error().message;
    double worstWeight = 0.0;
    size_t withPdf = 0, weightWithoutPdf = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
        const gpu::MaterialSampleCase& c = samples[i];
        if (!(c.pdf > 0.0f)) {
            weightWithoutPdf += c.weight != vec3(0.0f);
            continue;
        }
        ++withPdf;
        // Relative to the weight's largest channel: a channel near zero beside a large one
        // carries the large one's rounding.
        const vec3 expected = evals[i].f * glm::dot(c.n, c.l) / c.pdf;
        const double scale = std::max(1e-6, double(std::max(expected.x, std::max(expected.y, expected.z))));
        for (int k = 0; k < 3; ++k)
            worstWeight = std::max(worstWeight, double(std::fabs(c.weight[k] - expected[k])) / scale);
    }
    double worstReciprocal = 0.0, worstCompensated = 0.0;
    for (size_t i = 0; i < pairs.size(); i += 4)
        for (int k = 0; k < 3; ++k) {
            const float a = pairs[i].f[k], b = pairs[i + 1].f[k], ca = pairs[i + 2].f[k], cb = pairs[i + 3].f[k];
            worstReciprocal = std::max(worstReciprocal, double(std::fabs(a - b) / std::max(1e-6f, std::fabs(a))));
            worstCompensated = std::max(worstCompensated, double(std::fabs(ca - cb) / std::max(1e-6f, std::fabs(ca))));
        }
    std::printf("%zu samples with a pdf: weight against f cos / pdf within %.2e relative; %zu without a pdf carry a "
                "weight\n",
                withPdf, worstWeight, weightWithoutPdf);
    std::printf("f(v, l) against f(l, v): within %.2e relative; with energy compensation (each direction's own "
                "boost) apart by up to %.2e (not reciprocal)\n",
                worstReciprocal, worstCompensated);
    EXPECT_GT(withPdf, samples.size() / 2);
    EXPECT_LE(worstWeight, 1e-3);
    EXPECT_EQ(weightWithoutPdf, 0u);
    EXPECT_LE(worstReciprocal, 1e-5);
    EXPECT_GT(worstCompensated, 1e-3) << "compensation depends on N.V alone";
    EXPECT_EQ(d->ctx->validationLog().count(), before);
}
