// shared/cubemap.h: the face table of the Vulkan specification. Each face's centre looks
// along its axis, the (s, t) of a direction lead back to it, and the face edges meet.
#include <gtest/gtest.h>

#include "shared/cubemap.h"
#include "test_util.h"

using namespace penumbra;
using glm::vec3;

TEST(Cubemap, FaceCentresLookAlongTheirAxes) {
    const vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (uint32_t f = 0; f < 6; ++f)
        EXPECT_EQ(gpu::cubeDirection(f, {0.5f, 0.5f}), axes[f]) << "face " << f;
    // The specification's table: on +X, s grows toward -z and t toward -y; on +Y, s toward +x
    // and t toward +z; on +Z, s toward +x and t toward -y.
    EXPECT_EQ(gpu::cubeDirection(0, {1.0f, 1.0f}), vec3(1, -1, -1));
    EXPECT_EQ(gpu::cubeDirection(2, {1.0f, 1.0f}), vec3(1, 1, 1));
    EXPECT_EQ(gpu::cubeDirection(4, {1.0f, 1.0f}), vec3(1, -1, 1));
}

TEST(Cubemap, FaceCoordinatesInvertDirections) {
    test::TestRng rng(5);
    for (int i = 0; i < 10000; ++i) {
        const uint32_t f = rng.below(6);
        const glm::vec2 st(rng.uniform(), rng.uniform());
        const vec3 d = gpu::cubeDirection(f, st) * (0.5f + rng.uniform()); // any length
        const vec3 back = gpu::cubeFaceCoordinates(d);
        // On an edge either face is right; elsewhere the face must be f.
        if (std::abs(st.x - 0.5f) < 0.499f && std::abs(st.y - 0.5f) < 0.499f) {
            ASSERT_EQ(uint32_t(back.z), f);
        }
        const vec3 again = gpu::cubeDirection(uint32_t(back.z), {back.x, back.y});
        ASSERT_LT(glm::length(glm::normalize(again) - glm::normalize(d)), 1e-5f) << "face " << f;
    }
}
