// The material's sampler against its pdf (shared/brdf_sampling.h): the pdf integrates to 1
// over the sphere, sampled directions follow it (chi-square on equal-area cells), the
// one-sample estimate f cos / pdf converges to the directional albedo that quadrature gives,
// and grazing or degenerate inputs give no NaN or Inf.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "chi_square.h"
#include "shared/brdf_sampling.h"
#include "test_util.h"

using namespace penumbra;
using glm::vec3;

namespace {

struct Case {
    uint32_t model;
    float roughness, metallic, viewAngle;
};

gpu::BrdfSurface surfaceOf(const Case& c) {
    return {vec3(0.8f, 0.5f, 0.3f), c.metallic, vec3(1.0f), c.roughness, 1.0f, c.model};
}

const char* modelName(uint32_t m) {
    return test::brdfModelName(m);
}

const vec3 kN = glm::normalize(vec3(0.2f, 0.9f, -0.3f)); // not an axis: the frame is built

vec3 viewAt(float angle) {
    vec3 t, b;
    gpu::orthonormalBasis(kN, t, b);
    return std::cos(angle) * kN + std::sin(angle) * t;
}

// The integral of g over the sphere on a grid about the mirror direction, with polar angle
// pi t^2 so that points crowd where glossy lobes peak.
template <typename G> double sphereIntegral(vec3 v, G g, int nt = 2400, int nphi = 720) {
    const vec3 r = glm::normalize(2.0f * glm::dot(kN, v) * kN - v);
    vec3 t, b;
    gpu::orthonormalBasis(r, t, b);
    double sum = 0.0;
    for (int i = 0; i < nt; ++i) {
        const double tt = (i + 0.5) / nt, theta = M_PI * tt * tt, dTheta = 2.0 * M_PI * tt / nt;
        const double st = std::sin(theta), ct = std::cos(theta);
        for (int j = 0; j < nphi; ++j) {
            const double phi = 2.0 * M_PI * (j + 0.5) / nphi;
            const vec3 l =
                glm::normalize(float(st * std::cos(phi)) * t + float(st * std::sin(phi)) * b + float(ct) * r);
            sum += g(l) * st * dTheta * (2.0 * M_PI / nphi);
        }
    }
    return sum;
}

// The share of the material's samples that fall below the surface (their pdf is 0).
double belowShare(const gpu::BrdfSurface& s, vec3 v, uint64_t seed, int n = 200000) {
    test::TestRng rng{seed};
    int below = 0;
    for (int i = 0; i < n; ++i) {
        float pdf = 0.0f;
        const vec3 l = gpu::sampleMaterial(s, kN, v, {rng.uniform(), rng.uniform(), rng.uniform()}, pdf);
        below += glm::dot(l, kN) <= 0.0f;
    }
    return double(below) / n;
}

// Every model, or (samplersOnly) one per sampler and pdf: those depend on the D alone, so the
// G pairings add nothing there but time.
std::vector<Case> cases(std::initializer_list<float> roughnesses, bool samplersOnly = false) {
    std::vector<Case> out;
    for (uint32_t model = 0; model < (samplersOnly ? gpu::kBrdfGgxCorrelated + 1 : gpu::kBrdfModelCount); ++model)
        for (float r : roughnesses)
            for (float m : {0.0f, 1.0f})
                for (float a : {0.1f, 0.8f, 1.4f})
                    out.push_back({model, r, m, a});
    return out;
}

} // namespace

TEST(BrdfSampling, ThePdfIntegratesToOneWithWhatFallsBelow) {
    // Above the surface the pdf is the sampler's density; the rest of its mass is the share
    // of samples below the surface (measured, 200k samples: a standard error under 1.2e-3).
    double worst = 0.0, mostBelow = 0.0;
    uint64_t seed = 70;
    for (const Case& c : cases({0.2f, 0.5f, 1.0f}, true)) {
        const gpu::BrdfSurface s = surfaceOf(c);
        const vec3 v = viewAt(c.viewAngle);
        const double above = sphereIntegral(v, [&](vec3 l) { return double(gpu::materialPdf(s, kN, v, l)); });
        const double below = belowShare(s, v, ++seed);
        worst = std::max(worst, std::fabs(above + below - 1.0));
        mostBelow = std::max(mostBelow, below);
        EXPECT_NEAR(above + below, 1.0, 4e-3)
            << modelName(c.model) << " roughness " << c.roughness << " metallic " << c.metallic << " view "
            << c.viewAngle << ": above " << above << ", below " << below;
    }
    std::printf("worst |integral of the pdf + share below - 1| over every case: %.2e (at most %.3f below)\n", worst,
                mostBelow);
}

TEST(BrdfSampling, SamplesFollowThePdf) {
    // 8 x 32 cells of equal solid angle on the hemisphere above n (z = l.n in 8 bands, 32
    // azimuth sectors); expected counts from the pdf integrated over each cell: 16 x 16
    // points, or 96 x 96 where 8 x 8 and 16 x 16 disagree by more than 0.1% (the lobes' peaks).
    constexpr int kZ = 8, kPhi = 32, kSamples = 1000000; // the 10^6 per case
    vec3 t, b;
    gpu::orthonormalBasis(kN, t, b);
    uint64_t seed = 1;
    double lowest = 1.0;
    for (const Case& c : cases({0.3f, 0.6f, 1.0f}, true)) {
        const gpu::BrdfSurface s = surfaceOf(c);
        const vec3 v = viewAt(c.viewAngle);
        std::vector<double> observed(kZ * kPhi + 1, 0.0), expected(kZ * kPhi + 1, 0.0);
        for (int iz = 0; iz < kZ; ++iz)
            for (int ip = 0; ip < kPhi; ++ip) {
                // Uniform in the polar angle (weighted by sin theta), not in z: near n, where
                // the cells meet, z-uniform points leave the lobes' peaks unresolved.
                const double thetaHi = std::acos(double(iz) / kZ), thetaLo = std::acos(double(iz + 1) / kZ);
                auto meanPdf = [&](int sub) {
                    double sum = 0.0, weight = 0.0;
                    for (int a = 0; a < sub; ++a)
                        for (int bb = 0; bb < sub; ++bb) {
                            const double theta = thetaLo + (thetaHi - thetaLo) * (a + 0.5) / sub;
                            const double phi = 2.0 * M_PI * (ip + (bb + 0.5) / sub) / kPhi;
                            const double rho = std::sin(theta), z = std::cos(theta);
                            const vec3 l =
                                float(rho * std::cos(phi)) * t + float(rho * std::sin(phi)) * b + float(z) * kN;
                            sum += gpu::materialPdf(s, kN, v, glm::normalize(l)) * rho;
                            weight += rho;
                        }
                    return sum / weight;
                };
                const double coarse = meanPdf(8), fine = meanPdf(16);
                const double mean = std::fabs(fine - coarse) > 1e-3 * fine ? meanPdf(96) : fine;
                // Each cell spans 2 pi / cells of solid angle.
                expected[iz * kPhi + ip] = mean * (2.0 * M_PI / (kZ * kPhi)) * kSamples;
            }
        double expectedAbove = 0.0;
        for (int i = 0; i < kZ * kPhi; ++i)
            expectedAbove += expected[i];
        test::TestRng rng{++seed};
        for (int i = 0; i < kSamples; ++i) {
            float pdf = 0.0f;
            const vec3 l = gpu::sampleMaterial(s, kN, v, {rng.uniform(), rng.uniform(), rng.uniform()}, pdf);
            const double z = std::clamp(double(glm::dot(l, kN)), -1.0, 1.0);
            if (z <= 0.0) {
                observed[kZ * kPhi] += 1.0;
                continue;
            }
            double phi = std::atan2(double(glm::dot(l, b)), double(glm::dot(l, t)));
            phi = phi < 0.0 ? phi + 2.0 * M_PI : phi;
            const int iz = std::min(int(z * kZ), kZ - 1);
            const int ip = std::min(int(phi / (2.0 * M_PI) * kPhi), kPhi - 1);
            observed[iz * kPhi + ip] += 1.0;
        }
        // The distribution given that the sample lands above the surface (what falls below is
        // the integral test's): the above cells' expectations scaled to the samples above.
        const double observedAbove = kSamples - observed[kZ * kPhi];
        observed.pop_back();
        expected.pop_back();
        for (double& e : expected)
            e *= observedAbove / expectedAbove;
        const test::ChiSquareResult r = test::chiSquare(observed, expected);
        lowest = std::min(lowest, r.pValue);
        if (r.pValue < 0.01)
            std::printf("%s roughness %.1f metallic %.0f view %.1f: chi-square %.1f, %d dof, p %.5f\n",
                        modelName(c.model), c.roughness, c.metallic, c.viewAngle, r.statistic, r.degreesOfFreedom,
                        r.pValue);
        EXPECT_GT(r.pValue, 1e-4) << modelName(c.model) << " roughness " << c.roughness << " metallic " << c.metallic
                                  << " view " << c.viewAngle << ": chi-square " << r.statistic << " with "
                                  << r.degreesOfFreedom << " dof";
    }
    std::printf("lowest p-value over every case: %.4f\n", lowest);
}

TEST(BrdfSampling, TheEstimatorConvergesToTheAlbedo) {
    double worstZ = 0.0;
    uint64_t seed = 50;
    for (const Case& c : cases({0.2f, 0.5f, 1.0f})) {
        const gpu::BrdfSurface s = surfaceOf(c);
        const vec3 v = viewAt(c.viewAngle);
        const double albedo = sphereIntegral(v, [&](vec3 l) {
            return double(gpu::materialBrdf(s, kN, v, l).y) * std::max(0.0, double(glm::dot(kN, l)));
        });
        test::TestRng rng{++seed};
        constexpr int kSamples = 100000;
        double sum = 0.0, sum2 = 0.0;
        for (int i = 0; i < kSamples; ++i) {
            float pdf = 0.0f;
            const vec3 l = gpu::sampleMaterial(s, kN, v, {rng.uniform(), rng.uniform(), rng.uniform()}, pdf);
            const double w =
                pdf > 0.0f ? double(gpu::materialBrdf(s, kN, v, l).y) * std::max(0.0, double(glm::dot(kN, l))) / pdf
                           : 0.0;
            sum += w;
            sum2 += w * w;
        }
        const double mean = sum / kSamples, var = std::max(sum2 / kSamples - mean * mean, 0.0);
        const double z = std::fabs(mean - albedo) / std::sqrt(var / kSamples + 1e-12);
        worstZ = std::max(worstZ, z);
        EXPECT_LT(z, 5.0) << modelName(c.model) << " roughness " << c.roughness << " metallic " << c.metallic
                          << " view " << c.viewAngle << ": estimate " << mean << " quadrature " << albedo;
    }
    std::printf("worst |estimate - quadrature| / standard error over every case: %.2f\n", worstZ);
}

TEST(BrdfSampling, HardCasesGiveNoNanOrInf) {
    const float views[] = {0.0f, 1.5707f, 1.5707963f, 1.6f, 3.1f}; // normal, grazing, at and below the horizon
    const float us[] = {0.0f, 1e-7f, 0.5f, 0.99999994f};
    size_t samples = 0;
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (float roughness : {0.0f, 1e-4f, 0.05f, 1.0f})
            for (float metallic : {0.0f, 0.5f, 1.0f})
                for (float angle : views)
                    for (float ux : us)
                        for (float uy : us)
                            for (float uz : us) {
                                const gpu::BrdfSurface s{vec3(0.9f), metallic, vec3(1.0f), roughness, 1.0f, model};
                                const vec3 v = glm::normalize(viewAt(angle));
                                float pdf = -1.0f;
                                const vec3 l = gpu::sampleMaterial(s, kN, v, {ux, uy, uz}, pdf);
                                ASSERT_TRUE(std::isfinite(l.x) && std::isfinite(l.y) && std::isfinite(l.z));
                                ASSERT_TRUE(std::isfinite(pdf) && pdf >= 0.0f);
                                if (pdf > 0.0f) {
                                    const vec3 f = gpu::materialBrdf(s, kN, v, l);
                                    const float w = f.x * std::max(glm::dot(kN, l), 0.0f) / pdf;
                                    ASSERT_TRUE(std::isfinite(w) && w >= 0.0f)
                                        << modelName(model) << " roughness " << roughness << " view " << angle;
                                }
                                ++samples;
                            }
    std::printf("%zu hard-case samples, all finite\n", samples);
}
