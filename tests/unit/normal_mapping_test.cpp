// shared/normal_mapping.h on the CPU: texel decoding and scale, the tangent frame and its
// handedness, and what each shading-normal strategy guarantees over random configurations.
#include <cmath>

#include <gtest/gtest.h>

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
