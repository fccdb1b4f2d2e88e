// The BRDF formulas of shared/brdf.h on the CPU: the distributions are normalised, the
// lobes reciprocal and energy-bounded, the limits right, and hard arguments (grazing
// angles, roughness 0, directions below the surface) finite.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "penumbra/materials.h"

#include "shared/brdf.h"
#include "test_util.h"

using namespace penumbra;
using glm::vec3;

namespace {

constexpr double kPi = 3.14159265358979323846;

// 2 pi times the integral over theta in [0, pi/2] of f(cos theta) sin theta, by the
// midpoint rule in cos theta, with extra resolution near cos theta = 1 where narrow lobes sit.
template <typename F> double hemisphereIntegral(F f) {
    double sum = 0.0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
        // u runs over [0, 1] with points packed toward 1: u = 1 - s^4.
        const double s0 = double(i) / n, s1 = double(i + 1) / n, s = 0.5 * (s0 + s1);
        const double u0 = 1.0 - s0 * s0 * s0 * s0, u1 = 1.0 - s1 * s1 * s1 * s1;
        const double u = 1.0 - s * s * s * s;
        sum += f(u) * (u0 - u1);
    }
    return 2.0 * kPi * sum;
}

vec3 direction(float theta, float phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

gpu::BrdfSurface metal(vec3 color, float roughness, uint32_t model) {
    return {color, 1.0f, vec3(1.0f), roughness, 1.0f, model};
}

// Directional albedo: the integral of f cos(theta_l) over the hemisphere of l, for view v,
// by a stratified grid in (cos theta, phi).
vec3 albedo(const gpu::BrdfSurface& s, vec3 v) {
    const int nu = 1024, np = 256;
    const vec3 n(0, 0, 1);
    glm::dvec3 sum(0.0);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < np; ++j) {
            const float u = (float(i) + 0.5f) / nu, phi = 2.0f * float(kPi) * (float(j) + 0.5f) / np;
            const float st = std::sqrt(1.0f - u * u);
            const vec3 l(st * std::cos(phi), st * std::sin(phi), u);
            sum += glm::dvec3(gpu::materialBrdf(s, n, v, l)) * double(u);
        }
    return vec3(sum * (2.0 * kPi / (double(nu) * np)));
}

} // namespace

TEST(Brdf, GgxDistributionIsNormalised) {
    for (float roughness : {0.1f, 0.3f, 0.5f, 0.7f, 1.0f}) {
        const float alpha = gpu::brdfAlpha(roughness);
        const double integral =
            hemisphereIntegral([&](double u) { return double(gpu::ggxD(float(u), float(1.0 - u * u), alpha)) * u; });
        EXPECT_NEAR(integral, 1.0, 2e-3) << "roughness " << roughness;
    }
    EXPECT_FLOAT_EQ(gpu::ggxD(1.0f, 0.0f, 0.5f), 1.0f / (float(kPi) * 0.25f));
}

TEST(Brdf, BeckmannDistributionIsNormalised) {
    for (float roughness : {0.1f, 0.3f, 0.5f, 0.7f, 1.0f}) {
        const float alpha = gpu::brdfAlpha(roughness);
        const double integral = hemisphereIntegral(
            [&](double u) { return double(gpu::beckmannD(float(u), float(1.0 - u * u), alpha)) * u; });
        EXPECT_NEAR(integral, 1.0, 2e-3) << "roughness " << roughness;
    }
    EXPECT_FLOAT_EQ(gpu::beckmannD(1.0f, 0.0f, 0.5f), 1.0f / (float(kPi) * 0.25f));
    // Smith's masking for Beckmann: 1 at normal incidence, falling toward grazing.
    EXPECT_FLOAT_EQ(gpu::beckmannSmithG1(1.0f, 0.5f), 1.0f);
    EXPECT_LT(gpu::beckmannSmithG1(0.05f, 0.5f), 0.5f);
}

TEST(Brdf, CorrelatedSmithIsAtLeastTheSeparableProduct) {
    // 1 / (1 + Lambda_v + Lambda_l) >= 1 / ((1 + Lambda_v)(1 + Lambda_l)), equal when either
    // direction is unmasked.
    for (float alpha : {0.05f, 0.3f, 1.0f})
        for (float nv : {0.05f, 0.3f, 0.7f, 1.0f})
            for (float nl : {0.05f, 0.5f, 1.0f}) {
                const float separable = gpu::ggxSmithG1(nv, alpha) * gpu::ggxSmithG1(nl, alpha);
                EXPECT_GE(gpu::smithCorrelated(gpu::ggxSmithG1(nv, alpha), gpu::ggxSmithG1(nl, alpha)),
                          separable * (1.0f - 1e-6f));
            }
    EXPECT_NEAR(gpu::smithCorrelated(gpu::ggxSmithG1(1.0f, 0.5f), gpu::ggxSmithG1(0.4f, 0.5f)),
                gpu::ggxSmithG1(0.4f, 0.5f), 1e-6f);
}

TEST(Brdf, LectureBlinnPhongDistributionIsNormalised) {
    // The lecture's Blinn-Phong exponents: docs/techniques.md, section 5.9.
    for (float e : {1.0f, 10.0f, 50.0f, 500.0f}) { // the lecture's exponents
        const double integral =
            hemisphereIntegral([&](double u) { return double(gpu::blinnPhongD(float(u), float(1.0 - u * u), e)) * u; });
        EXPECT_NEAR(integral, 1.0, 2e-3) << "exponent " << e;
    }
    // The exponent matched to a roughness gives about GGX's peak: (e + 2) / (2 pi) = 1 / (pi alpha^2).
    const float alpha = gpu::brdfAlpha(0.4f);
    EXPECT_NEAR(gpu::blinnPhongD(1.0f, 0.0f, gpu::blinnPhongExponent(alpha)), gpu::ggxD(1.0f, 0.0f, alpha), 1e-3f);
}

TEST(Brdf, FresnelAndGeometryLimits) {
    // The lecture's metal table: docs/techniques.md, section 5.8.
    const vec3 ks(0.95f, 0.64f, 0.54f); // the lecture's copper
    const vec3 head = gpu::schlickF(ks, 1.0f), grazing = gpu::schlickF(ks, 0.0f);
    for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(head[c], ks[c]);
        EXPECT_FLOAT_EQ(grazing[c], 1.0f);
    }
    EXPECT_FLOAT_EQ(gpu::cookTorranceG(1.0f, 1.0f, 1.0f, 1.0f), 1.0f);
    EXPECT_NEAR(gpu::ggxSmithG1(1.0f, 0.3f), 1.0f, 1e-6f);
    for (float c : {0.0f, 1e-7f, 0.01f, 0.3f, 0.99f})
        for (float alpha : {gpu::kBrdfMinAlpha, 0.2f, 1.0f}) {
            const float g = gpu::ggxSmithG1(c, alpha);
            EXPECT_GE(g, 0.0f);
            EXPECT_LE(g, 1.0f + 1e-6f);
        }
}

TEST(Brdf, SpecularWeightZeroIsExactlyLambert) {
    const gpu::BrdfSurface s{vec3(0.8f, 0.5f, 0.2f), 0.0f, vec3(1.0f), 0.3f, 0.0f, gpu::kBrdfGgx};
    const vec3 n(0, 0, 1);
    for (float t : {0.1f, 0.7f, 1.3f}) {
        const vec3 f = gpu::materialBrdf(s, n, direction(t, 0.3f), direction(0.5f, 2.0f));
        for (int c = 0; c < 3; ++c)
            EXPECT_FLOAT_EQ(f[c], s.baseColor[c] / float(kPi));
    }
}

TEST(Brdf, ReciprocalInBothModels) {
    test::TestRng rng(7);
    const vec3 n(0, 0, 1);
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (int i = 0; i < 2000; ++i) {
            const vec3 v = direction(rng.uniform() * 1.55f, rng.uniform() * 6.28f);
            const vec3 l = direction(rng.uniform() * 1.55f, rng.uniform() * 6.28f);
            const gpu::BrdfSurface s{vec3(rng.uniform(), rng.uniform(), rng.uniform()),
                                     rng.uniform(),
                                     vec3(1.0f),
                                     rng.uniform(),
                                     1.0f,
                                     model};
            const vec3 a = gpu::materialBrdf(s, n, v, l), b = gpu::materialBrdf(s, n, l, v);
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(a[c], b[c], 1e-5f * std::max(1.0f, std::abs(a[c]))) << "model " << model << " i " << i;
        }
}

TEST(Brdf, WhiteMetalReflectsAtMostWhatArrives) {
    // Directional albedo of a white metal: at most 1 (the microfacet models lose energy to
    // single scattering, never gain it), and near 1 for smooth GGX seen head-on.
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (float roughness : {0.2f, 0.5f, 1.0f})
            for (float theta : {0.0f, 0.8f, 1.4f}) {
                const vec3 a = albedo(metal(vec3(1.0f), roughness, model), direction(theta, 0.0f));
                std::printf("model %u roughness %.1f theta %.1f: albedo %.4f\n", model, roughness, theta, a.x);
                EXPECT_LE(a.x, 1.0f + 2e-3f);
                EXPECT_GT(a.x, 0.25f);
            }
    EXPECT_GT(albedo(metal(vec3(1.0f), 0.2f, gpu::kBrdfGgx), vec3(0, 0, 1)).x, 0.95f);
    // Analytic: at alpha = 1 GGX's D is 1 / pi, and seen head-on the albedo is
    // 2 pi / pi * integral of u / (2 (u + 1)) du over [0, 1] = 1 - ln 2.
    EXPECT_NEAR(albedo(metal(vec3(1.0f), 1.0f, gpu::kBrdfGgx), vec3(0, 0, 1)).x, 1.0 - std::log(2.0), 1e-3);
}

TEST(Brdf, HardArgumentsStayFinite) {
    const vec3 n(0, 0, 1);
    const vec3 dirs[] = {{0, 0, 1},  glm::normalize(vec3(1, 0, 1e-7f)), glm::normalize(vec3(0, 1, 1e-3f)), {1, 0, 0},
                         {0, 0, -1}, glm::normalize(vec3(1, 1, -1e-6f))};
    for (uint32_t model = 0; model < gpu::kBrdfModelCount; ++model)
        for (float roughness : {0.0f, 1e-6f, 0.01f, 1.0f})
            for (const vec3& v : dirs)
                for (const vec3& l : dirs) {
                    const vec3 f = gpu::materialBrdf(metal(vec3(1.0f, 0.7f, 0.3f), roughness, model), n, v, l);
                    for (int c = 0; c < 3; ++c) {
                        ASSERT_TRUE(std::isfinite(f[c])) << "model " << model << " roughness " << roughness;
                        ASSERT_GE(f[c], 0.0f);
                    }
                    if (glm::dot(n, v) <= 0.0f || glm::dot(n, l) <= 0.0f) {
                        ASSERT_EQ(f, vec3(0.0f)) << "below the surface";
                    }
                }
}

TEST(Brdf, LecturePresets) {
    // The metal table by name, and the lecture's Blinn-Phong exponents through the roughness
    // conversion: roughnessForBlinnPhongExponent(e) gives a material whose Blinn-Phong lobe is
    // exactly the lecture's (e + 2) / (2 pi) (N.H)^e (docs/techniques.md, sections 5.8, 5.9).
    const char* names[] = {"iron", "copper", "gold", "aluminum", "silver"};
    for (const char* name : names) {
        const auto m = parseMetalPreset(name);
        ASSERT_TRUE(m) << name;
        EXPECT_EQ(toString(*m), name);
        const Material mat = metalMaterial(*m, 0.3f);
        EXPECT_EQ(mat.metallicFactor, 1.0f);
        EXPECT_EQ(mat.roughnessFactor, 0.3f);
        EXPECT_EQ(glm::vec3(mat.baseColorFactor), metalReflectance(*m));
    }
    EXPECT_FALSE(parseMetalPreset("brass"));
    EXPECT_EQ(metalReflectance(MetalPreset::Gold), vec3(1.00f, 0.71f, 0.29f));
    EXPECT_EQ(metalReflectance(MetalPreset::Copper), vec3(0.95f, 0.64f, 0.54f));
    const float expectedRoughness[] = {0.904f, 0.639f, 0.443f, 0.251f};
    for (size_t i = 0; i < std::size(kLectureBlinnPhongExponents); ++i) {
        const float e = kLectureBlinnPhongExponents[i];
        const float r = roughnessForBlinnPhongExponent(e);
        EXPECT_NEAR(r, expectedRoughness[i], 1e-3f) << "exponent " << e;
        EXPECT_NEAR(blinnPhongExponent(r), e, 1e-4f * e) << "exponent " << e;
        for (float theta : {0.0f, 0.05f, 0.3f, 1.0f}) {
            const float c = std::cos(theta), s2 = std::sin(theta) * std::sin(theta);
            const double lecture = (e + 2.0) / (2.0 * M_PI) * std::pow(double(c), double(e));
            const double d = gpu::blinnPhongD(c, s2, gpu::blinnPhongExponent(gpu::brdfAlpha(r)));
            EXPECT_NEAR(d, lecture, 1e-3 * lecture + 1e-9) << "exponent " << e << " theta " << theta;
        }
    }
    EXPECT_EQ(roughnessForBlinnPhongExponent(0.0f), 1.0f);
    std::printf("lecture Blinn-Phong exponents 1, 10, 50, 500 are roughness %.3f, %.3f, %.3f, %.3f\n",
                double(roughnessForBlinnPhongExponent(1.0f)), double(roughnessForBlinnPhongExponent(10.0f)),
                double(roughnessForBlinnPhongExponent(50.0f)), double(roughnessForBlinnPhongExponent(500.0f)));
}
