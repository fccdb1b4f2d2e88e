// The background pass (the skybox, drawn from the environment cube) looks up the
// environment along each pixel's view direction: a lat-long map whose texels store their
// own direction (0.5 + 0.5 d) makes every rendered pixel report the direction it looked
// up, compared with the camera ray on the CPU. The cube's own texels are checked against
// the CPU reference in tests/vk/env_cube_test.cpp.
#include <cmath>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"
#include "shared/latlong.h"

using namespace penumbra;

namespace {

std::shared_ptr<const ImageF> directionMap(uint32_t w, uint32_t h) {
    auto img = std::make_shared<ImageF>(w, h); // texel centres: (x + 0.5) / w
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const glm::vec3 d =
                gpu::latLongDirectionFromImage({(float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h)});
            float* p = img->at(x, y);
            p[0] = 0.5f + 0.5f * d.x, p[1] = 0.5f + 0.5f * d.y, p[2] = 0.5f + 0.5f * d.z, p[3] = 1.0f;
        }
    return img;
}

// A scene whose only geometry is a small triangle behind the camera.
Scene emptyView(const Camera& camera, std::shared_ptr<const ImageF> map, float rotationDegrees) {
    Scene s;
    Mesh m;
    m.name = "behind";
    m.positions = {camera.position + glm::vec3(0, 0, 50), camera.position + glm::vec3(1, 0, 50),
                   camera.position + glm::vec3(0, 1, 50)};
    m.normals.assign(3, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2};
    s.meshes = {m};
    s.instances = {{0, glm::mat4(1.0f)}};
    s.materials = {Material{}};
    s.cameras = {camera};
    s.environment.kind = EnvironmentKind::LatLong;
    s.environment.map = std::move(map);
    s.environment.source = "direction map";
    s.environment.rotationDegrees = rotationDegrees;
    return s;
}

// The world-space direction through the centre of pixel (x, y), image row 0 at the top.
glm::vec3 cameraRay(const Camera& c, uint32_t x, uint32_t y, uint32_t w, uint32_t h) {
    const glm::vec3 forward = glm::normalize(c.target - c.position);
    const glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
    const glm::vec3 up = glm::cross(right, forward);
    const float t = std::tan(0.5f * c.yFov), aspect = float(w) / float(h);
    const float sx = (2.0f * (float(x) + 0.5f) / float(w) - 1.0f) * t * aspect;
    const float sy = (1.0f - 2.0f * (float(y) + 0.5f) / float(h)) * t;
    return glm::normalize(forward + sx * right + sy * up);
}

class EnvironmentRender : public test::GpuTest {};

} // namespace

TEST_F(EnvironmentRender, BackgroundLooksAlongEachPixelsViewDirection) {
    Camera c;
    c.position = {0.3f, 1.0f, 2.0f};
    c.target = {1.3f, 1.4f, -1.0f};
    c.yFov = 1.0f;
    for (float rotation : {0.0f, 90.0f}) {
        RenderSettings s;
        s.width = 48;
        s.height = 32;
        s.encoding = OutputEncoding::Linear;
        auto out = test::renderer().render(emptyView(c, directionMap(512, 256), rotation), s);
        ASSERT_TRUE(out) << out.error().message;
        const float a = glm::radians(rotation);
        double worst = 0;
        for (uint32_t y = 0; y < s.height; ++y)
            for (uint32_t x = 0; x < s.width; ++x) {
                // The map's content turned by +rotation: a world direction sees the content at -rotation.
                const glm::vec3 expected =
                    gpu::rotateAboutY(cameraRay(c, x, y, s.width, s.height), std::cos(a), -std::sin(a));
                const float* p = out->mean.at(x, y);
                const glm::vec3 seen = glm::vec3(p[0], p[1], p[2]) * 2.0f - 1.0f;
                worst = std::max(worst, double(glm::length(seen - expected)));
            }
        std::printf("rotation %.0f: worst |seen - expected direction| %.4f\n", rotation, worst);
        EXPECT_LT(worst, 0.02) << "bilinear lookup of a 512x256 map is accurate to about a texel";
    }
}

TEST_F(EnvironmentRender, SkyMatchesTheCpuReference) {
    Camera c;
    c.position = {0.0f, 1.0f, 0.0f};
    c.target = {0.0f, 1.2f, -1.0f}; // looking a little up: sky, horizon and ground in view
    c.yFov = 1.4f;
    Scene scene = emptyView(c, nullptr, 30.0f);
    scene.environment.kind = EnvironmentKind::Sky;
    scene.environment.sky.toSun = glm::normalize(glm::vec3(0.2f, 0.3f, -1.0f));
    scene.environment.sky.sunRadiusDegrees = 3.0f;
    scene.environment.intensity = 1.5f;
    RenderSettings s;
    s.width = s.height = 48;
    s.encoding = OutputEncoding::Linear;
    s.environmentCubeSize = 1024; // 0.09 degrees per texel, some 30 per pixel here
    auto out = test::renderer().render(scene, s);
    ASSERT_TRUE(out) << out.error().message;
    // The cube is filtered bilinearly, so near the sun disc's edge (2.85 to 3.15 degrees) a
    // pixel mixes disc and sky; the disc is 600 times the sky, so even the texel beyond the
    // edge shows it: pixels from 2.5 to 3.6 degrees are left out. Elsewhere the bilinear
    // interpolation of the smooth sky (0.09 degrees per texel) is within 0.5%.
    const float cosEdgeOut = std::cos(glm::radians(3.6f)), cosEdgeIn = std::cos(glm::radians(2.5f));
    const float turn = glm::radians(scene.environment.rotationDegrees); // the content turns by +rotation
    const glm::vec3 sun = gpu::rotateAboutY(scene.environment.sky.toSun, std::cos(turn), std::sin(turn));
    double worst = 0, peak = 0;
    uint32_t skipped = 0;
    for (uint32_t y = 0; y < s.height; ++y)
        for (uint32_t x = 0; x < s.width; ++x) {
            const glm::vec3 d = cameraRay(c, x, y, s.width, s.height);
            const glm::vec3 expected = environmentRadiance(scene.environment, d);
            peak = std::max(peak, double(glm::length(expected)));
            const float cosSun = glm::dot(d, sun);
            if (cosSun > cosEdgeOut && cosSun < cosEdgeIn) {
                ++skipped;
                continue;
            }
            const float* p = out->mean.at(x, y);
            const double e = glm::length(glm::vec3(p[0], p[1], p[2]) - expected);
            worst = std::max(worst, e / std::max(1.0, double(glm::length(expected))));
        }
    std::printf("sky through the cube: worst |GPU - CPU| / max(1, |CPU|) %.3g (brightest expected %.3g), %u edge "
                "pixels left out\n",
                worst, peak, skipped);
    EXPECT_LT(skipped, s.width * s.height / 20);
    EXPECT_LT(worst, 5e-3);
}

// RenderSettings::environmentIntensity and environmentRotation change a PreparedScene's
// environment without preparing it again: every quality's image is the bits of a scene
// prepared with that intensity and rotation, and going back gives the first image again.
TEST_F(EnvironmentRender, IntensityAndRotationSettingsEqualAPreparedScene) {
    Renderer& r = test::renderer();
    Scene base = makeDemoScene();
    base.environment = Environment{};
    base.environment.kind = EnvironmentKind::LatLong;
    base.environment.map = directionMap(64, 32);
    base.environment.source = "direction map";
    Scene turned = base;
    turned.environment.intensity = 2.5f;
    turned.environment.rotationDegrees = 70.0f;
    auto prepared = r.prepare(base);
    ASSERT_TRUE(prepared) << prepared.error().message;
    auto reference = r.prepare(turned);
    ASSERT_TRUE(reference) << reference.error().message;
    for (Quality q : {Quality::Raster, Quality::Hybrid, Quality::Reference}) {
        SCOPED_TRACE(std::string(toString(q)));
        RenderSettings s;
        s.width = 48, s.height = 32, s.spp = 2, s.seed = 3, s.quality = q, s.maxDepth = 3;
        auto before = r.render(*prepared, s);
        ASSERT_TRUE(before) << before.error().message;
        auto expected = r.render(*reference, s);
        ASSERT_TRUE(expected) << expected.error().message;
        RenderSettings changed = s;
        changed.environmentIntensity = 2.5f;
        changed.environmentRotation = 70.0f;
        auto got = r.render(*prepared, changed);
        ASSERT_TRUE(got) << got.error().message;
        EXPECT_EQ(got->mean.pixels, expected->mean.pixels) << "the settings differ from the prepared scene";
        EXPECT_NE(got->mean.pixels, before->mean.pixels) << "the settings changed nothing";
        auto back = r.render(*prepared, s);
        ASSERT_TRUE(back) << back.error().message;
        EXPECT_EQ(back->mean.pixels, before->mean.pixels) << "the scene's own environment did not come back";
    }
    RenderSettings bad;
    bad.environmentIntensity = -1.0f;
    auto refused = r.render(*prepared, bad);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().kind, ErrorKind::BadInput);
    EXPECT_NE(refused.error().message.find("environment intensity"), std::string::npos) << refused.error().message;
}
