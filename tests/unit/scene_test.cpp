// Scene helpers: texture transforms, bounds under instance transforms, the framing
// camera, and validation errors.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "penumbra/scene.h"
#include "scene/world_triangles.h"

using namespace penumbra;

TEST(Scene, TextureTransformIsTranslateRotateScale) {
    TextureTransform t;
    t.offset = {0.5f, 0.25f};
    t.rotation = 1.5707963f; // 90 degrees
    t.scale = {2.0f, 3.0f};
    // KHR_texture_transform's example matrices: rotation [[cos, sin], [-sin, cos]] applied to (u, v).
    const glm::vec3 uv = t.matrix() * glm::vec3(1.0f, 0.0f, 1.0f);
    EXPECT_NEAR(uv.x, 0.5f, 1e-6f);
    EXPECT_NEAR(uv.y, 0.25f - 2.0f, 1e-6f);
    EXPECT_EQ(TextureTransform{}.matrix(), glm::mat3(1.0f));
}

TEST(Scene, DemoSceneIsValidAndBoundsFollowInstances) {
    Scene s = makeDemoScene();
    ASSERT_TRUE(validateScene(s));
    const Bounds b = sceneBounds(s);
    EXPECT_FALSE(b.empty);
    EXPECT_NEAR(b.min.y, 0.0f, 1e-6f);
    EXPECT_NEAR(b.max.y, 1.2f, 1e-5f) << "tops of the spheres: centre 0.6, radius 0.6";
    s.instances[1].worldFromLocal = glm::translate(s.instances[1].worldFromLocal, glm::vec3(0, 10, 0));
    EXPECT_NEAR(sceneBounds(s).max.y, 0.6f + 0.6f * 11.0f, 1e-4f) << "translation in the instance's scaled space";
}

TEST(Scene, FramingCameraSeesTheWholeScene) {
    const Scene s = makeDemoScene();
    const Camera c = framingCamera(s, 0.8f);
    const Bounds b = sceneBounds(s);
    const glm::vec3 centre = 0.5f * (b.min + b.max);
    const float radius = 0.5f * glm::length(b.max - b.min);
    const float distance = glm::length(c.position - centre);
    EXPECT_NEAR(radius / distance, std::sin(0.4f), 1e-5f) << "the bounding sphere just fits the field of view";
    EXPECT_LT(c.zNear, distance - radius);
    EXPECT_GT(c.zFar, distance + radius);
}

TEST(Scene, ValidationNamesTheProblem) {
    struct Case {
        void (*breakIt)(Scene&);
        const char* expected;
    };
    const Case cases[] = {
        {[](Scene& s) { s.meshes[0].indices.push_back(99999); }, "index count is not a multiple of 3"},
        {[](Scene& s) { s.meshes[0].indices[0] = 99999; }, "index 99999 out of range"},
        {[](Scene& s) { s.meshes[0].uv0.resize(1); }, "uv0 count differs"},
        {[](Scene& s) { s.meshes[0].material = 77; }, "material index out of range"},
        {[](Scene& s) { s.instances[0].mesh = 77; }, "missing mesh"},
        {[](Scene& s) { s.materials[0].baseColorTexture.image = 3; }, "image index out of range"},
        {[](Scene& s) { s.cameras.clear(); }, "has no camera"},
        {[](Scene& s) { s.instances.clear(); }, "has no meshes"},
    };
    for (const Case& c : cases) {
        Scene s = makeDemoScene();
        c.breakIt(s);
        auto r = validateScene(s);
        ASSERT_FALSE(r) << c.expected;
        EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
    }
}

TEST(Scene, WorldTrianglesFollowInstancesAndKeepFacesUnderMirroring) {
    Scene s;
    Mesh tri;
    tri.name = "tri";
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}; // counter-clockwise seen from +z: normal +z
    tri.normals.assign(3, glm::vec3(0, 0, 1));
    tri.indices = {0, 1, 2};
    s.meshes = {tri};
    s.instances = {{0, glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 5))},
                   {0, glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1))}};
    const WorldTriangles w = flattenTriangles(s);
    ASSERT_EQ(w.positions.size(), 6u);
    ASSERT_EQ(w.indices.size(), 6u);
    EXPECT_EQ(w.positions[0], glm::vec3(0, 0, 5));
    auto normal = [&](size_t t) {
        const glm::vec3 a = w.positions[w.indices[3 * t]], b = w.positions[w.indices[3 * t + 1]],
                        c = w.positions[w.indices[3 * t + 2]];
        return glm::normalize(glm::cross(b - a, c - a));
    };
    EXPECT_EQ(normal(0), glm::vec3(0, 0, 1));
    EXPECT_EQ(normal(1), glm::vec3(0, 0, 1)) << "mirrored in x: winding reversed so the face still points +z";
}
