// The viewer's orbit and fly cameras (samples/viewer/camera_control.h): no input leaves the
// scene's camera as it is (so the first frames accumulate the scene camera's image); orbiting
// keeps the distance to the target; zoom moves toward it; fly moves the eye and keeps looking.
#include <gtest/gtest.h>

#include <glm/gtc/epsilon.hpp>

#include "camera_control.h"

using namespace penumbra;
using penumbra::viewer::CameraControl;
using penumbra::viewer::CameraInput;

namespace {
Camera start() {
    Camera c;
    c.position = {1.0f, 2.0f, 6.0f};
    c.target = {0.0f, 0.5f, 0.0f};
    return c;
}
bool near(glm::vec3 a, glm::vec3 b, float eps = 1e-4f) {
    return glm::all(glm::epsilonEqual(a, b, eps));
}
} // namespace

TEST(CameraControl, NoInputKeepsTheScenesCamera) {
    CameraControl c;
    c.reset(start(), 5.0f);
    EXPECT_FALSE(c.update(CameraInput{}));
    EXPECT_EQ(c.camera(), start());
}

TEST(CameraControl, OrbitKeepsTheDistanceAndZoomApproaches) {
    CameraControl c;
    c.reset(start(), 5.0f);
    const float d0 = glm::length(start().target - start().position);
    CameraInput in;
    in.rotate = {120.0f, -40.0f};
    ASSERT_TRUE(c.update(in));
    EXPECT_TRUE(near(c.camera().target, start().target));
    EXPECT_NEAR(glm::length(c.camera().target - c.camera().position), d0, 1e-4f);
    EXPECT_FALSE(near(c.camera().position, start().position, 1e-2f));
    in = {};
    in.zoom = 3.0f;
    ASSERT_TRUE(c.update(in));
    EXPECT_NEAR(glm::length(c.camera().target - c.camera().position), d0 * std::pow(0.9f, 3.0f), 1e-4f);
    // Pitch is limited short of the pole: up stays usable.
    in = {};
    in.rotate = {0.0f, -1e5f};
    c.update(in);
    const glm::vec3 view = glm::normalize(c.camera().target - c.camera().position);
    EXPECT_LT(std::fabs(view.y), 0.9999f);
}

TEST(CameraControl, FlyMovesTheEyeAlongTheView) {
    CameraControl c;
    c.reset(start(), 5.0f);
    c.setMode(CameraControl::Mode::Fly);
    const glm::vec3 forward = glm::normalize(start().target - start().position);
    CameraInput in;
    in.move = {0.0f, 0.0f, 1.0f};
    in.seconds = 0.5f;
    ASSERT_TRUE(c.update(in));
    const glm::vec3 moved = c.camera().position - start().position;
    EXPECT_NEAR(glm::dot(glm::normalize(moved), forward), 1.0f, 1e-4f);
    EXPECT_NEAR(glm::length(moved), 5.0f * 0.4f * 0.5f, 1e-4f);
    EXPECT_TRUE(near(glm::normalize(c.camera().target - c.camera().position), forward));
    // Back to orbit: it turns about a point ahead, where it looks.
    c.setMode(CameraControl::Mode::Orbit);
    EXPECT_TRUE(near(glm::normalize(c.camera().target - c.camera().position), forward));
}
