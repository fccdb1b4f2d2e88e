// shared/normal_mapping.h on the CPU: texel decoding and scale, the tangent frame and its
// handedness, and what each shading-normal strategy guarantees over random configurations.
#include <cmath>

#include <gtest/gtest.h>

#include "shared/microfacet_normal_mapping.h"
#include "shared/normal_mapping.h"
#include "test_util.h"

using namespace penumbra;
using glm::vec3;
using glm::vec4;

namespace {

void expectNear(const vec3& a, const vec3& b, float eps = 1e-6f) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(a[c], b[c], eps) << "component " << c;
}

vec3 randomUnit(test::TestRng& rng) {
    for (;;) {
        const vec3 p = rng.inCube();
        const float l = glm::length(p);
        if (l > 0.1f && l <= 1.0f) return p / l;
    }
}

// v mirrored about n.
vec3 mirror(const vec3& v, const vec3& n) {
    return 2.0f * glm::dot(n, v) * n - v;
}

} // namespace

TEST(NormalMapping, TexelsDecodeAsGltfSays) {
    expectNear(gpu::tangentSpaceNormal(vec3(0.5f, 0.5f, 1.0f), 1.0f), {0, 0, 1});
    expectNear(gpu::tangentSpaceNormal(vec3(1.0f, 0.5f, 0.5f), 1.0f), {1, 0, 0});
    // scale multiplies x and y before normalising: (0.5, 0, 0.5) scaled by 2 is (1, 0, 0.5).
    expectNear(gpu::tangentSpaceNormal(vec3(0.75f, 0.5f, 0.75f), 2.0f), glm::normalize(vec3(1.0f, 0.0f, 0.5f)));
    expectNear(gpu::tangentSpaceNormal(vec3(0.5f, 0.5f, 0.5f), 1.0f), {0, 0, 1}); // zero length: the surface normal
}

TEST(NormalMapping, TangentFrameFollowsHandedness) {
    const vec3 n(0, 0, 1);
    expectNear(gpu::applyTangentSpace(n, vec4(1, 0, 0, 1), {1, 0, 0}), {1, 0, 0});
    expectNear(gpu::applyTangentSpace(n, vec4(1, 0, 0, 1), {0, 1, 0}), {0, 1, 0});   // b = n x t
    expectNear(gpu::applyTangentSpace(n, vec4(1, 0, 0, -1), {0, 1, 0}), {0, -1, 0}); // mirrored UVs
    // An interpolated tangent tilted out of the surface is made perpendicular first.
    expectNear(gpu::applyTangentSpace(n, vec4(1, 0, 1, 1), {1, 0, 0}), {1, 0, 0});
    // A tangent along the normal gives no frame: the normal stays.
    expectNear(gpu::applyTangentSpace(n, vec4(0, 0, 2, 1), {1, 0, 0}), n);
}

TEST(NormalMapping, StrategiesKeepTheirPromises) {
    test::TestRng rng(11);
    int bent = 0, flipped = 0;
    for (int i = 0; i < 20000; ++i) {
        const vec3 ng(0, 0, 1);
        vec3 v = randomUnit(rng);
        v.z = std::abs(v.z) + 1e-3f; // the viewer is above the surface
        v = glm::normalize(v);
        const vec3 ns = randomUnit(rng); // any mapped normal, even below the surface
        EXPECT_EQ(gpu::shadingNormal(gpu::kNormalStrategyNone, ns, ng, v, 0.0f), ns);
        const vec3 f = gpu::shadingNormal(gpu::kNormalStrategyFlip, ns, ng, v, 0.0f);
        ASSERT_GE(glm::dot(f, v), -1e-6f) << "flip: faces the viewer";
        ASSERT_NEAR(glm::length(f), 1.0f, 1e-5f);
        flipped += f != ns;
        const vec3 k = gpu::shadingNormal(gpu::kNormalStrategyKeller, ns, ng, v, 0.0f);
        ASSERT_NEAR(glm::length(k), 1.0f, 1e-5f);
        const float floorCos = std::min(gpu::kNormalKellerMinCosine, glm::dot(ng, v)); // alpha 0: the smallest lift
        ASSERT_GE(glm::dot(ng, mirror(v, k)), floorCos - 1e-4f) << "keller: the reflection stays above";
        if (glm::dot(ng, mirror(v, ns)) >= floorCos) {
            ASSERT_EQ(k, ns) << "keller: a normal that already works is left alone";
        } else {
            ++bent;
        }
    }
    EXPECT_GT(bent, 1000);
    EXPECT_GT(flipped, 1000);
}

TEST(NormalMapping, MicrofacetWalkMatchesItsEvaluationAndKeepsEnergy) {
    // The two-facet microsurface for mapped normals tilted 30, 60 and 80 degrees, seen from
    // 60 degrees and at 5 degrees above the surface, from the tilt's side and from the other.
    // (1) The walk's once-visiting paths, E[weight, not delta], equal the closed form summed
    // over the hemisphere, microfacetNormalBrdfCos by quadrature: sampling and evaluation are one
    // BRDF, so MIS between them is unbiased. (2) A white Lambert facet loses nothing: the whole
    // walk returns 1 (within its truncation after kMicrofacetMaxVisits visits), never more.
    const vec3 ng(0, 0, 1);
    const gpu::BrdfSurface lambert{vec3(1.0f), 0.0f, vec3(1.0f), 1.0f, 0.0f, gpu::kBrdfGgx, 0.0f};
    const gpu::BrdfSurface metal{vec3(1.0f), 1.0f, vec3(1.0f), 0.5f, 1.0f, gpu::kBrdfGgx, 0.0f};
    constexpr int kWalks = 200000, kTheta = 192, kPhi = 384;
    double worstOnce = 0.0, lowestTotal = 2.0, highestTotal = 0.0;
    for (float tiltDeg : {30.0f, 60.0f, 80.0f})
        for (float viewDeg : {60.0f, 5.0f})
            for (float side : {1.0f, -1.0f})
                for (const gpu::BrdfSurface& s : {lambert, metal}) {
                    const float tilt = glm::radians(tiltDeg), elevation = glm::radians(viewDeg);
                    const vec3 ns(std::sin(tilt), 0.0f, std::cos(tilt));
                    const vec3 v(side * std::cos(elevation), 0.1f, std::sin(elevation));
                    const vec3 vn = glm::normalize(v);
                    const gpu::MicrofacetNormalFrame f = gpu::microfacetNormalFrame(ns, ng);
                    double once = 0.0, onceSq = 0.0, total = 0.0;
                    test::TestRng rng{uint64_t(tiltDeg * 100 + viewDeg * 10 + side + 7 * s.metallic)};
                    for (int i = 0; i < kWalks; ++i) {
                        const vec3 u(rng.uniform(), rng.uniform(), rng.uniform());
                        const gpu::MaterialSample m = gpu::sampleMicrofacetNormal(
                            s, f, ng, vn, u, 9u, glm::uvec2(uint32_t(tiltDeg), 3u), uint32_t(i), 64u);
                        if (!(m.pdf > 0.0f)) continue;
                        ASSERT_GT(glm::dot(m.l, ng), 0.0f) << "nothing leaves below the surface";
                        ASSERT_TRUE(std::isfinite(m.weight.y) && m.weight.y >= 0.0f);
                        total += m.weight.y;
                        if (!m.delta) {
                            once += m.weight.y;
                            onceSq += double(m.weight.y) * m.weight.y;
                        }
                    }
                    once /= kWalks;
                    total /= kWalks;
                    const double se = std::sqrt(std::max(onceSq / kWalks - once * once, 0.0) / kWalks);
                    double quadrature = 0.0; // midpoint rule in (cos theta, phi): equal solid angle cells
                    for (int a = 0; a < kTheta; ++a)
                        for (int b = 0; b < kPhi; ++b) {
                            const float z = (float(a) + 0.5f) / float(kTheta);
                            const float phi = 2.0f * 3.14159265f * (float(b) + 0.5f) / float(kPhi);
                            const float r = std::sqrt(1.0f - z * z);
                            const vec3 l(r * std::cos(phi), r * std::sin(phi), z);
                            quadrature += gpu::microfacetNormalBrdfCos(s, f, ng, vn, l).y;
                        }
                    quadrature *= 2.0 * 3.14159265 / (double(kTheta) * kPhi);
                    const double diff = std::fabs(once - quadrature);
                    worstOnce = std::max(worstOnce, diff / std::max(se, 1e-9));
                    EXPECT_LT(diff, 4.0 * se + 2e-3 * quadrature)
                        << "tilt " << tiltDeg << " view " << viewDeg << " side " << side << " metal " << s.metallic
                        << ": walk " << once << " +- " << se << ", closed form " << quadrature;
                    if (s.metallic == 0.0f) {
                        lowestTotal = std::min(lowestTotal, total);
                        highestTotal = std::max(highestTotal, total);
                        EXPECT_NEAR(total, 1.0, 0.01) << "tilt " << tiltDeg << " view " << viewDeg << " side " << side;
                    }
                    EXPECT_LE(total, 1.0 + 0.01) << "tilt " << tiltDeg << " view " << viewDeg;
                    std::printf("tilt %2.0f, view %2.0f, side %+.0f, %s: once-visiting walk %.4f +- %.4f, closed form "
                                "%.4f; whole walk %.4f\n",
                                double(tiltDeg), double(viewDeg), double(side), s.metallic > 0 ? "GGX 0.5" : "Lambert",
                                once, se, quadrature, total);
                }
    std::printf("worst |walk - closed form| %.2f standard errors; white Lambert whole walk %.4f..%.4f\n", worstOnce,
                lowestTotal, highestTotal);
}
