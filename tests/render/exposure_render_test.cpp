// Automatic exposure through whole renders (RenderSettings::exposureMode): a uniform
// environment of known radiance L is metered to EV = log2(0.18 / L), twice as bright to one EV
// less, the metered EV is applied before tone mapping, meter mode reports without applying,
// manual mode runs no exposure pass, and a render repeats to the bit. The pass itself is
// tested on buffers of radiance in tests/vk/exposure_gpu_test.cpp.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

// The uniform environment `radiance` seen everywhere: the only geometry is a small triangle
// behind the camera.
Scene uniformView(float radiance) {
    Scene s;
    Camera camera;
    camera.position = {0, 1, 5};
    camera.target = {0, 1, 0};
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
    s.environment.kind = EnvironmentKind::Uniform;
    s.environment.color = glm::vec3(radiance);
    return s;
}

RenderSettings automatic() {
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.exposureMode = ExposureMode::Auto;
    s.encoding = OutputEncoding::Linear;
    return s;
}

RenderOutput render(const Scene& scene, const RenderSettings& s) {
    auto out = test::renderer().render(scene, s);
    EXPECT_TRUE(out) << out.error().message;
    return out ? std::move(*out) : RenderOutput{};
}

bool ranExposurePass(const RenderOutput& out) {
    for (const PassTiming& p : out.timings.passes)
        if (p.name == "exposure") return true;
    return false;
}

class Exposure : public test::GpuTest {};

} // namespace

TEST_F(Exposure, AUniformEnvironmentIsMeteredToMiddleGreyAndTwiceAsBrightIsOneEvLess) {
    for (Quality q : {Quality::Raster, Quality::Reference})
        for (float l : {0.25f, 1.0f, 6.0f}) {
            RenderSettings s = automatic();
            s.quality = q;
            const RenderOutput once = render(uniformView(l), s);
            const RenderOutput twice = render(uniformView(2.0f * l), s);
            std::printf("%s, L = %.2f: EV %.5f (log2(0.18 / L) = %.5f), 2L: %.5f\n", std::string(toString(q)).c_str(),
                        l, once.exposure.ev, std::log2(0.18 / l), twice.exposure.ev);
            ASSERT_TRUE(once.exposure.metered);
            EXPECT_EQ(once.exposure.pixels, 32u * 24u);
            // The epsilon (1e-4 added to Y) moves EV by log2(1 + 1e-4 / L): under 6e-4 here.
            EXPECT_NEAR(once.exposure.ev, std::log2(0.18 / l), 1e-3);
            EXPECT_EQ(once.exposure.ev, once.exposure.meteredEv);
            EXPECT_NEAR(once.exposure.logAverage, l, 2e-4 * l + 1e-4);
            EXPECT_NEAR(once.exposure.ev - twice.exposure.ev, 1.0, 1e-3);
            // Applied before encoding: every pixel shows middle grey, 0.18 x 255 = 45.9.
            for (size_t i = 0; i < once.display.pixels.size(); i += 4)
                ASSERT_NEAR(int(once.display.pixels[i + 1]), 46, 1) << "pixel " << i / 4;
            EXPECT_TRUE(ranExposurePass(once));
        }
}

TEST_F(Exposure, TheMeteredEvIsAppliedBeforeToneMapping) {
    RenderSettings s = automatic();
    s.tonemap = Tonemap::Agx;
    const RenderOutput out = render(uniformView(3.0f), s);
    // Middle grey through AgX: 0.496730^2.2 = 0.214519 (tests/unit/tonemap_test.cpp), 54.7 of 255.
    for (size_t i = 0; i < out.display.pixels.size(); i += 4)
        ASSERT_NEAR(int(out.display.pixels[i]), 55, 1) << "pixel " << i / 4;
}

TEST_F(Exposure, MeterModeReportsWithoutApplyingAndManualModeMetersNothing) {
    RenderSettings s = automatic();
    s.exposureMode = ExposureMode::Meter;
    s.exposure = -1.0f;
    const RenderOutput meter = render(uniformView(0.5f), s);
    EXPECT_TRUE(meter.exposure.metered);
    EXPECT_EQ(meter.exposure.ev, -1.0f);
    EXPECT_NEAR(meter.exposure.meteredEv, std::log2(0.18 / 0.5), 1e-3);
    for (size_t i = 0; i < meter.display.pixels.size(); i += 4)
        ASSERT_NEAR(int(meter.display.pixels[i]), 64, 1) << "0.5 x 2^-1 = 0.25: 63.75 of 255";

    s.exposureMode = ExposureMode::Manual;
    const RenderOutput manual = render(uniformView(0.5f), s);
    EXPECT_FALSE(manual.exposure.metered);
    EXPECT_EQ(manual.exposure.ev, -1.0f);
    EXPECT_FALSE(ranExposurePass(manual)) << "the default renders as before: no exposure pass";
    EXPECT_EQ(manual.display.pixels, meter.display.pixels);

    // Data views are shown as they are: nothing to meter.
    s.exposureMode = ExposureMode::Auto;
    s.debugView = DebugView::Depth;
    const RenderOutput data = render(uniformView(0.5f), s);
    EXPECT_FALSE(data.exposure.metered);
    EXPECT_FALSE(ranExposurePass(data));
}

TEST_F(Exposure, AnAutomaticRenderRepeatsToTheBit) {
    RenderSettings s = automatic();
    s.width = 96, s.height = 64, s.spp = 4;
    s.encoding = OutputEncoding::SrgbFramebuffer;
    s.tonemap = Tonemap::PbrNeutral;
    const RenderOutput a = render(makeDemoScene(), s);
    const RenderOutput b = render(makeDemoScene(), s);
    std::printf("demo: EV %.6f, Lavg %.6g over %u pixels\n", a.exposure.ev, a.exposure.logAverage, a.exposure.pixels);
    EXPECT_EQ(std::memcmp(&a.exposure.ev, &b.exposure.ev, sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(&a.exposure.logAverage, &b.exposure.logAverage, sizeof(float)), 0);
    EXPECT_EQ(a.display.pixels, b.display.pixels);
    EXPECT_GT(a.exposure.ev, -16.0f);
    EXPECT_LT(a.exposure.ev, 16.0f);
}

// Exposure and tone mapping act after the mean: a viewer changing them (as its adapting
// exposure does every frame) keeps accumulating.
TEST_F(Exposure, ChangingTheExposureOrToneMappingKeepsAccumulating) {
    auto scene = test::renderer().prepare(makeDemoScene());
    ASSERT_TRUE(scene);
    RenderSettings s;
    s.width = s.height = 32;
    s.accumulate = true;
    auto first = test::renderer().render(*scene, s);
    s.exposure = 1.5f;
    auto second = test::renderer().render(*scene, s);
    s.exposureMode = ExposureMode::Meter;
    s.tonemap = Tonemap::Agx;
    auto third = test::renderer().render(*scene, s);
    s.seed = 9; // a sample's setting starts again
    auto fourth = test::renderer().render(*scene, s);
    ASSERT_TRUE(first && second && third && fourth);
    EXPECT_EQ(second->spp, 2u);
    EXPECT_EQ(third->spp, 3u);
    EXPECT_EQ(fourth->spp, 1u);
}
