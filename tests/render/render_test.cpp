// Renders of the demo scene on the test device: a raster golden, a statistical reference
// (Z-test), determinism, and the output encodings against their formulas.
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "gpu_test.h"
#include "image_compare.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

RenderSettings small(uint32_t spp, uint64_t seed = 0, OutputEncoding e = OutputEncoding::SrgbFramebuffer) {
    RenderSettings s;
    s.width = 128;
    s.height = 128;
    s.spp = spp;
    s.seed = seed;
    s.encoding = e;
    return s;
}

RenderOutput render(const RenderSettings& s) {
    auto out = test::renderer().render(makeDemoScene(), s);
    EXPECT_TRUE(out) << out.error().message;
    return out ? std::move(*out) : RenderOutput{};
}

double srgbExact(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

// Largest difference, in levels, between the display image and f(mean) quantised to 8 bits.
template <typename F> int worstEncodingError(const RenderOutput& out, F f) {
    int worst = 0;
    for (size_t p = 0; p < out.mean.pixelCount(); ++p)
        for (size_t c = 0; c < 3; ++c) {
            const int expected = int(std::lround(255.0 * f(double(out.mean.pixels[p * 4 + c]))));
            worst = std::max(worst, std::abs(expected - int(out.display.pixels[p * 4 + c])));
        }
    return worst;
}

class Render : public test::GpuTest {};

} // namespace

TEST_F(Render, DemoRasterMatchesGolden) {
    RenderOutput out = render(small(1));
    // Guard against a golden of nothing: the image must have real content.
    std::set<uint32_t> colours;
    double luminance = 0;
    for (size_t p = 0; p < out.display.pixelCount(); ++p) {
        const uint8_t* px = &out.display.pixels[p * 4];
        colours.insert(uint32_t(px[0]) << 16 | uint32_t(px[1]) << 8 | px[2]);
        luminance += (0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2]) / 255.0;
    }
    luminance /= double(out.display.pixelCount());
    std::printf("%zu distinct colours, mean display luminance %.3f\n", colours.size(), luminance);
    EXPECT_GT(colours.size(), 500u);
    EXPECT_GT(luminance, 0.2);
    EXPECT_LT(luminance, 0.9);
    EXPECT_TRUE(test::matchesGolden("demo_raster_128", out.display));
}

TEST_F(Render, JitteredMeanPassesZTestAgainstReference) {
    const std::string name = "demo_mean_128";
    if (test::updatingGoldens()) {
        // The reference: 1024 jittered samples with a seed the test never uses.
        RenderOutput ref = render(small(1024, 0xC0FFEE));
        test::writeReference(name, ref.mean, ref.variance, 1024);
    }
    RenderOutput out = render(small(16, 1));
    test::ZTestOptions options;
    options.otherDriverNote = "Rasterization rules are exact; a statistical pass is expected on any conformant driver.";
    EXPECT_TRUE(test::matchesReference(name, out.mean, 16, options));
}

TEST_F(Render, ZTestRejectsA2PercentBrighterImage) {
    if (test::updatingGoldens()) GTEST_SKIP() << "the reference is being rewritten by another test in parallel";
    RenderOutput out = render(small(16, 2));
    for (auto& v : out.mean.pixels)
        v *= 1.02f;
    EXPECT_FALSE(test::matchesReference("demo_mean_128", out.mean, 16));
}

TEST_F(Render, SameSettingsGiveIdenticalBits) {
    RenderOutput a = render(small(6, 42)), b = render(small(6, 42)), c = render(small(6, 43));
    ASSERT_EQ(a.display.pixels.size(), b.display.pixels.size());
    EXPECT_EQ(a.display.pixels, b.display.pixels);
    EXPECT_EQ(std::memcmp(a.mean.pixels.data(), b.mean.pixels.data(), a.mean.pixels.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(a.variance.pixels.data(), b.variance.pixels.data(), a.variance.pixels.size() * 4), 0);
    EXPECT_NE(a.display.pixels, c.display.pixels) << "the seed must change the jitter";
}

TEST_F(Render, OneSampleHasZeroVarianceManyHaveSome) {
    RenderOutput one = render(small(1)), many = render(small(8, 3));
    double v1 = 0, v8 = 0;
    for (size_t i = 0; i < one.variance.pixels.size(); ++i)
        v1 += one.variance.pixels[i], v8 += many.variance.pixels[i];
    EXPECT_EQ(v1, 0.0);
    EXPECT_GT(v8, 0.0) << "jittered samples see edges and checker borders differently";
}

TEST_F(Render, EncodingsFollowTheirFormulas) {
    const RenderOutput fb = render(small(1, 0, OutputEncoding::SrgbFramebuffer));
    const RenderOutput exact = render(small(1, 0, OutputEncoding::SrgbExact));
    const RenderOutput pow22 = render(small(1, 0, OutputEncoding::Pow22));
    const RenderOutput linear = render(small(1, 0, OutputEncoding::Linear));
    const int fbErr = worstEncodingError(fb, srgbExact);
    const int exactErr = worstEncodingError(exact, srgbExact);
    const int powErr = worstEncodingError(pow22, [](double x) { return std::pow(std::clamp(x, 0.0, 1.0), 1 / 2.2); });
    const int linErr = worstEncodingError(linear, [](double x) { return std::clamp(x, 0.0, 1.0); });
    std::printf("worst error vs formula, levels: srgb-framebuffer %d, srgb-exact %d, pow22 %d, linear %d\n", fbErr,
                exactErr, powErr, linErr);
    EXPECT_LE(fbErr, 1);
    EXPECT_LE(exactErr, 1);
    EXPECT_LE(powErr, 1);
    EXPECT_LE(linErr, 1);
    // The two gamma routes differ, most in the darks (sRGB's linear toe): state by how much.
    int worst = 0;
    for (size_t i = 0; i < fb.display.pixels.size(); ++i)
        worst = std::max(worst, std::abs(int(fb.display.pixels[i]) - int(pow22.display.pixels[i])));
    std::printf("srgb-framebuffer vs pow22: up to %d levels apart on the demo\n", worst);
    EXPECT_GT(worst, 1);
    EXPECT_LT(worst, 16);
}

TEST_F(Render, ExposureScalesRadianceBeforeEncoding) {
    RenderSettings s = small(1, 0, OutputEncoding::Linear);
    s.exposure = -1.0f;
    const RenderOutput half = render(s);
    const int err = worstEncodingError(half, [](double x) { return std::clamp(0.5 * x, 0.0, 1.0); });
    EXPECT_LE(err, 1);
}

TEST_F(Render, TonemapsFollowTheirFormulasAfterExposure) {
    for (Tonemap t : {Tonemap::Reinhard, Tonemap::Aces}) {
        RenderSettings s = small(1, 0, OutputEncoding::Linear);
        s.exposure = 2.0f; // bright enough that the curves' shoulders matter
        s.tonemap = t;
        const RenderOutput out = render(s);
        const int err = worstEncodingError(out, [&](double x) {
            const double e = 4.0 * x;
            return t == Tonemap::Reinhard
                       ? e / (1.0 + e)
                       : std::clamp(e * (2.51 * e + 0.03) / (e * (2.43 * e + 0.59) + 0.14), 0.0, 1.0);
        });
        std::printf("%s: worst error vs formula %d levels\n", std::string(toString(t)).c_str(), err);
        EXPECT_LE(err, 1);
        // And it is not the plain clamp: some pixels are above 1 after exposure.
        const int clampErr = worstEncodingError(out, [](double x) { return std::clamp(4.0 * x, 0.0, 1.0); });
        EXPECT_GT(clampErr, 10);
    }
}

TEST_F(Render, TimingsCoverEverySampleAcrossBatches) {
    RenderSettings s = small(70, 5); // three command buffers: 32 + 32 + 6 samples
    s.width = s.height = 32;
    const RenderOutput out = render(s);
    std::map<std::string, unsigned> counts;
    double sum = 0;
    for (const auto& p : out.timings.passes)
        counts[p.name] = p.count, sum += p.gpuMs;
    EXPECT_EQ(counts["gbuffer"], 70u);
    EXPECT_EQ(counts["deferred"], 70u);
    EXPECT_EQ(counts["encode"], 1u);
    EXPECT_NEAR(out.timings.gpuTotalMs, sum, 1e-9);
    EXPECT_GT(sum, 0.0);
}

// A mirroring instance transform (negative determinant) flips the triangle winding. If the
// renderer did not flip it back, faces would shade as back faces, with inverted normals.
TEST_F(Render, MirroredSceneRendersAsTheMirrorImage) {
    Scene scene = makeDemoScene();
    for (Material& m : scene.materials)
        m.procedural = Procedural::None; // checker parity is not mirror-symmetric
    Scene mirrored = scene;
    const glm::mat4 flipX = glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f));
    for (Instance& inst : mirrored.instances)
        inst.worldFromLocal = flipX * inst.worldFromLocal;
    for (Camera& c : mirrored.cameras)
        c.position.x = -c.position.x, c.target.x = -c.target.x;
    for (Light& l : mirrored.lights)
        l.direction.x = -l.direction.x;
    auto a = test::renderer().render(scene, small(1));
    auto b = test::renderer().render(mirrored, small(1));
    ASSERT_TRUE(a && b);
    size_t over = 0;
    int worst = 0;
    for (uint32_t y = 0; y < a->display.height; ++y)
        for (uint32_t x = 0; x < a->display.width; ++x) {
            int d = 0;
            for (int c = 0; c < 3; ++c)
                d = std::max(
                    d, std::abs(int(a->display.at(x, y)[c]) - int(b->display.at(a->display.width - 1 - x, y)[c])));
            worst = std::max(worst, d);
            over += d > 5;
        }
    // Rasterization's tie-breaking rule is not mirror-symmetric: allow a few edge pixels.
    std::printf("mirror image: %zu pixels over 5 levels, worst %d levels\n", over, worst);
    EXPECT_LE(over, a->display.pixelCount() / 1000);
}

TEST_F(Render, BadSettingsAreErrorsNotCrashes) {
    RenderSettings s = small(1);
    s.width = 0;
    auto r = test::renderer().render(makeDemoScene(), s);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind, ErrorKind::BadInput);
    // 16384^2 x 16 bytes = 4 GiB per accumulation buffer: beyond any device's binding range.
    s = small(1);
    s.width = s.height = 16384;
    auto huge = test::renderer().render(makeDemoScene(), s);
    ASSERT_FALSE(huge);
    EXPECT_NE(huge.error().message.find("maxStorageBufferRange"), std::string::npos) << huge.error().message;
    Scene broken = makeDemoScene();
    broken.meshes[1].indices.push_back(1u << 30);
    broken.meshes[1].indices.push_back(0);
    broken.meshes[1].indices.push_back(0);
    auto b = test::renderer().render(broken, small(1));
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().message.find("out of range"), std::string::npos) << b.error().message;
    RenderSettings noSuchCamera = small(1);
    noSuchCamera.camera = 3;
    auto c = test::renderer().render(makeDemoScene(), noSuchCamera);
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("the scene has 1 camera(s)"), std::string::npos) << c.error().message;
}

TEST_F(Render, DisplayOnlyFramesGiveTheSameDisplay) {
    RenderSettings s = small(1);
    const RenderOutput full = render(s);
    s.readBackRadiance = false;
    const RenderOutput displayOnly = render(s);
    EXPECT_TRUE(displayOnly.mean.pixels.empty() && displayOnly.variance.pixels.empty());
    EXPECT_EQ(displayOnly.display.pixels, full.display.pixels);
}

TEST_F(Render, APreparedSceneRendersAsTheSceneDoes) {
    // Frames from one upload, at two sizes and back (targets and skybox made again), match
    // renders that upload the scene themselves.
    auto prepared = test::renderer().prepare(makeDemoScene());
    ASSERT_TRUE(prepared) << prepared.error().message;
    for (uint32_t size : {128u, 64u, 128u}) {
        RenderSettings s = small(2);
        s.width = s.height = size;
        auto a = test::renderer().render(*prepared, s);
        ASSERT_TRUE(a) << a.error().message;
        EXPECT_EQ(a->mean.pixels, render(s).mean.pixels) << size;
    }
}
