// The tone mappers of shared/tonemap.h, compiled as C++ (the encode pass compiles the same
// header as GLSL; tests/vk/tonemap_gpu_test.cpp compares the two): PBR Neutral and AgX against
// references written here in double precision from their published definitions
// (docs/techniques.md, section 1.3), and values worked out by hand.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "shared/tonemap.h"
#include "test_util.h"

namespace {

using namespace penumbra;
using D3 = std::array<double, 3>;
using M3 = std::array<D3, 3>; // rows

D3 mul(const M3& m, const D3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

M3 mul(const M3& a, const M3& b) {
    M3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    return r;
}

M3 inverse(const M3& m) {
    const double a = m[0][0], b = m[0][1], c = m[0][2], d = m[1][0], e = m[1][1], f = m[1][2], g = m[2][0], h = m[2][1],
                 i = m[2][2];
    const double A = e * i - f * h, B = f * g - d * i, C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    return {D3{A / det, (c * h - b * i) / det, (b * f - c * e) / det},
            D3{B / det, (a * i - c * g) / det, (c * d - a * f) / det},
            D3{C / det, (b * g - a * h) / det, (a * e - b * d) / det}};
}

// RGB to CIE XYZ for primaries and the D65 white given by their xy chromaticities.
M3 rgbToXyz(const std::array<std::array<double, 2>, 3>& primaries) {
    const double wx = 0.3127, wy = 0.3290;
    M3 p{};
    for (int c = 0; c < 3; ++c) {
        const double x = primaries[c][0], y = primaries[c][1];
        p[0][c] = x / y, p[1][c] = 1.0, p[2][c] = (1.0 - x - y) / y;
    }
    const D3 s = mul(inverse(p), D3{wx / wy, 1.0, (1.0 - wx - wy) / wy});
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            p[r][c] *= s[c];
    return p;
}

// Khronos PBR Neutral as its specification writes it: F90 = 0.04, Ks = 0.8 - F90, Kd = 0.15;
// x = min(R, G, B); f = x - x^2 / (4 F90) for x <= 2 F90, else F90; p = max(c - f);
// pn = 1 - (1 - Ks)^2 / (p + 1 - 2 Ks); g = 1 / (Kd (p - pn) + 1);
// out = c - f for p <= Ks, else (c - f) (pn / p) g + pn (1 - g).
D3 pbrNeutralReference(const D3& c) {
    const double f90 = 0.04, ks = 0.8 - f90, kd = 0.15;
    const double x = std::min({c[0], c[1], c[2]});
    const double f = x <= 2.0 * f90 ? x - x * x / (4.0 * f90) : f90;
    const double p = std::max({c[0], c[1], c[2]}) - f;
    if (p <= ks) return {c[0] - f, c[1] - f, c[2] - f};
    const double pn = 1.0 - (1.0 - ks) * (1.0 - ks) / (p + 1.0 - 2.0 * ks);
    const double g = 1.0 / (kd * (p - pn) + 1.0);
    D3 out{};
    for (int i = 0; i < 3; ++i)
        out[i] = (c[i] - f) * (pn / p) * g + pn * (1.0 - g);
    return out;
}

// AgX's base look: Rec. 709 to Rec. 2020 (both derived here from their primaries), the
// inset matrix, log2 of the result (floored at 1e-10) over [log2(0.18) - 10, log2(0.18) + 6.5],
// the sigmoid's sixth-order polynomial, the outset matrix (the inverse of the published
// outset-inverse), the power 2.2, back to Rec. 709, clamped to [0, 1].
D3 agxReference(const D3& c) {
    const M3 xyzFrom709 = rgbToXyz({{{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}}});
    const M3 xyzFrom2020 = rgbToXyz({{{0.708, 0.292}, {0.170, 0.797}, {0.131, 0.046}}});
    const M3 to2020 = mul(inverse(xyzFrom2020), xyzFrom709);
    const M3 to709 = inverse(to2020);
    const M3 inset = {D3{0.856627153315983, 0.0951212405381588, 0.0482516061458583},
                      D3{0.137318972929847, 0.761241990602591, 0.101439036467562},
                      D3{0.11189821299995, 0.0767994186031903, 0.811302368396859}};
    const M3 outsetInverse = {D3{0.899796955911611, 0.0871996192028351, 0.013003424886554},
                              D3{0.11142098895748, 0.875575586156966, 0.0130034248865539},
                              D3{0.11142098895748, 0.0871996192028349, 0.801379391839686}};
    const double minEv = std::log2(0.18) - 10.0, maxEv = std::log2(0.18) + 6.5;
    D3 v = mul(inset, mul(to2020, c));
    for (double& x : v) {
        const double t = std::clamp((std::log2(std::max(x, 1e-10)) - minEv) / (maxEv - minEv), 0.0, 1.0);
        x = 15.5 * std::pow(t, 6) - 40.14 * std::pow(t, 5) + 31.96 * std::pow(t, 4) - 6.868 * std::pow(t, 3) +
            0.4298 * t * t + 0.1191 * t - 0.00232;
    }
    v = mul(inverse(outsetInverse), v);
    for (double& x : v)
        x = std::pow(std::max(x, 0.0), 2.2);
    v = mul(to709, v);
    for (double& x : v)
        x = std::clamp(x, 0.0, 1.0);
    return v;
}

glm::vec3 mapped(uint32_t op, glm::vec3 c) {
    return gpu::tonemap(op, c);
}

// The largest difference between the header and a reference over colours from 1e-4 to 1e3,
// greys, saturated and everything between.
template <typename Ref> double worstAgainst(uint32_t op, Ref reference) {
    test::TestRng rng{7};
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        glm::vec3 c;
        for (int k = 0; k < 3; ++k)
            c[k] = rng.uniform() < 0.1f ? 0.0f : std::exp2(rng.uniform() * 23.0f - 13.0f);
        if (i % 10 == 0) c = glm::vec3(c.x); // greys
        const glm::vec3 got = mapped(op, c);
        const D3 want = reference(D3{c.x, c.y, c.z});
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, std::fabs(double(got[k]) - want[k]));
    }
    return worst;
}

TEST(Tonemap, PbrNeutralFollowsItsSpecification) {
    const double worst = worstAgainst(gpu::kTonemapPbrNeutral, pbrNeutralReference);
    std::printf("pbr-neutral: worst difference from the double reference %.2e\n", worst);
    EXPECT_LT(worst, 2e-6);
}

TEST(Tonemap, PbrNeutralHandCheckedValues) {
    // Below the compression only the toe offset moves a colour: 0.04 once its smallest channel
    // passes 0.08, x - 6.25 x^2 below (0.02 - 6.25 * 0.0004 = 0.0175).
    const glm::vec3 a = mapped(gpu::kTonemapPbrNeutral, glm::vec3(0.5f));
    EXPECT_NEAR(a.x, 0.46f, 1e-6f);
    const glm::vec3 b = mapped(gpu::kTonemapPbrNeutral, glm::vec3(0.7f, 0.3f, 0.02f));
    EXPECT_NEAR(b.x, 0.6825f, 1e-6f);
    EXPECT_NEAR(b.y, 0.2825f, 1e-6f);
    EXPECT_NEAR(b.z, 0.0025f, 1e-6f);
    // Differences between channels are kept exactly while the largest stays under 0.76.
    const glm::vec3 c = mapped(gpu::kTonemapPbrNeutral, glm::vec3(0.79f, 0.5f, 0.2f));
    EXPECT_NEAR(c.x - c.y, 0.29f, 1e-6f);
    EXPECT_NEAR(c.x, 0.75f, 1e-6f);
    // Grey 1: p = 0.96, compressed to 1 - 0.24^2 / (0.96 - 0.52) = 0.869091 (a grey stays grey).
    const glm::vec3 one = mapped(gpu::kTonemapPbrNeutral, glm::vec3(1.0f));
    EXPECT_NEAR(one.x, 1.0 - 0.0576 / 0.44, 1e-6);
    EXPECT_EQ(one.x, one.y);
    EXPECT_EQ(one.y, one.z);
    EXPECT_LT(one.x, 1.0f);
    // Black stays black; a huge value approaches white, never past it.
    EXPECT_EQ(mapped(gpu::kTonemapPbrNeutral, glm::vec3(0.0f)), glm::vec3(0.0f));
    const glm::vec3 huge = mapped(gpu::kTonemapPbrNeutral, glm::vec3(1e6f, 10.0f, 0.5f));
    EXPECT_LE(huge.x, 1.0f);
    EXPECT_GT(huge.z, 0.9f) << "desaturated toward white";
}

TEST(Tonemap, AgxFollowsItsPublishedDefinition) {
    const double worst = worstAgainst(gpu::kTonemapAgx, agxReference);
    std::printf("agx: worst difference from the double reference %.2e\n", worst);
    // Float rounding of the polynomial (its terms reach 40 and cancel), log2 and pow, and the
    // matrices rounded to 7 digits: 2.2e-5 measured, 1/180 of an 8-bit level.
    EXPECT_LT(worst, 5e-5);
}

TEST(Tonemap, AgxHandCheckedValues) {
    // 0 is floored at 1e-10, below the range: the sigmoid's bottom, -0.00232, clipped to black.
    EXPECT_EQ(mapped(gpu::kTonemapAgx, glm::vec3(0.0f)), glm::vec3(0.0f));
    // Middle grey sits at 10 / 16.5 of the log range, where the polynomial is 0.496730 (about
    // half the display range); 0.496730^2.2 = 0.214519.
    const glm::vec3 grey = mapped(gpu::kTonemapAgx, glm::vec3(0.18f));
    EXPECT_NEAR(grey.x, 0.214519f, 2e-5f);
    EXPECT_NEAR(grey.y, grey.x, 2e-5f) << "greys stay grey";
    EXPECT_NEAR(grey.z, grey.x, 2e-5f);
    // 1.0 is 2.47393 EV above middle grey: t = 12.47393 / 16.5, polynomial 0.786856, so 0.590159.
    EXPECT_NEAR(mapped(gpu::kTonemapAgx, glm::vec3(1.0f)).x, 0.590159f, 2e-5f);
    // The top of the range (6.5 EV over middle grey) and beyond: 15.5 - 40.14 + 31.96 - 6.868 +
    // 0.4298 + 0.1191 - 0.00232 = 0.99858, 0.99858^2.2 = 0.99688.
    EXPECT_NEAR(mapped(gpu::kTonemapAgx, glm::vec3(1e4f)).x, 0.99688f, 2e-4f);
}

TEST(Tonemap, NewCurvesAreMonotonicAlongTheGreyRamp) {
    for (uint32_t op : {gpu::kTonemapPbrNeutral, gpu::kTonemapAgx}) {
        float last = -1.0f;
        for (int i = 0; i <= 4000; ++i) {
            const float x = std::exp2(-14.0f + 24.0f * float(i) / 4000.0f);
            const glm::vec3 y = mapped(op, glm::vec3(x));
            EXPECT_GE(y.x, last) << "op " << op << " at " << x;
            EXPECT_GE(y.x, 0.0f);
            EXPECT_LE(y.x, 1.0f);
            last = y.x;
        }
        // Each channel alone, others fixed, too.
        float lastRed = -1.0f;
        for (int i = 0; i <= 2000; ++i) {
            const float r = 8.0f * float(i) / 2000.0f;
            const float y = mapped(op, glm::vec3(r, 0.3f, 0.1f)).x;
            EXPECT_GE(y, lastRed - 1e-6f) << "op " << op << " red " << r;
            lastRed = y;
        }
    }
}

} // namespace
