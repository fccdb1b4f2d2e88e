// Issue 6's normal-map hard case: a plane whose normal map tilts up to 80 degrees, seen 5
// degrees above it, a white metal under a uniform white environment of radiance 1. A white
// metal reflects at most what arrives, so no pixel may exceed 1 beyond its noise, whatever the
// strategy; where the strategy lets the view's reflection dip below the surface the path
// ends there and the pixel darkens (the black fringes). The test prints each strategy's
// darkest and brightest pixel and the share of the plane below 0.5, and checks that the bend
// and the switch leave no pixel below 0.5, on a mirror and on a glossy metal (roughness 0.3).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "test_util.h"

using namespace penumbra;

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kMaxTilt = 80.0f * kPi / 180.0f;

// Round bumps, 4 x 4 per texture: the normal tilts away from each bump's centre by up to 80
// degrees at its rim (flat between bumps), in every azimuth.
Image bumpNormalTexture() {
    constexpr uint32_t kSize = 64, kCell = 16;
    Image img{"bumps", kSize, kSize, std::vector<uint8_t>(size_t(kSize) * kSize * 4)};
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            const glm::vec2 d = (glm::vec2(x % kCell, y % kCell) + 0.5f) / float(kCell) - 0.5f;
            const float r = glm::length(d) / 0.5f;
            const float tilt = r < 1.0f ? kMaxTilt * r : 0.0f;
            const float phi = std::atan2(d.y, d.x);
            const glm::vec3 n(std::sin(tilt) * std::cos(phi), std::sin(tilt) * std::sin(phi), std::cos(tilt));
            const glm::ivec3 c = glm::ivec3(glm::round((0.5f * n + 0.5f) * 255.0f));
            uint8_t* p = &img.rgba8[(size_t(y) * kSize + x) * 4];
            p[0] = uint8_t(c.x), p[1] = uint8_t(c.y), p[2] = uint8_t(c.z), p[3] = 255;
        }
    return img;
}

// The plane x, z in [-4, 4] at y = 0, the texture repeated twice across it.
Scene bumpyPlane(float roughness) {
    Scene s;
    Mesh m;
    for (int j = 0; j <= 1; ++j)
        for (int i = 0; i <= 1; ++i) {
            m.positions.push_back({-4.0f + 8.0f * float(i), 0.0f, -4.0f + 8.0f * float(j)});
            m.normals.push_back({0.0f, 1.0f, 0.0f});
            m.tangents.push_back({1.0f, 0.0f, 0.0f, 1.0f});
            m.uv0.push_back({2.0f * float(i), 2.0f * float(j)});
        }
    m.indices = {0, 2, 1, 1, 2, 3};
    s.meshes = {m};
    s.instances = {{0, glm::mat4(1.0f)}};
    s.images = {bumpNormalTexture()};
    s.samplers = {Sampler{}};
    Material metal;
    metal.baseColorFactor = glm::vec4(1.0f);
    metal.metallicFactor = 1.0f;
    metal.roughnessFactor = roughness;
    metal.normalTexture.image = 0;
    s.materials = {metal};
    Camera c; // 5 degrees above the plane, looking at its centre
    const float elevation = 5.0f * kPi / 180.0f;
    c.position = {0.0f, 5.0f * std::sin(elevation), 5.0f * std::cos(elevation)};
    c.target = {0.0f, 0.0f, 0.0f};
    c.yFov = 0.5f;
    s.cameras = {c};
    s.environment.kind = EnvironmentKind::Uniform;
    s.environment.color = glm::vec3(1.0f);
    return s;
}

struct Figures {
    float darkest = INFINITY, brightest = 0.0f;
    double belowHalf = 0.0; // share of the plane's pixels
    size_t aboveNoise = 0;  // pixels above 1 by more than 5 standard errors (and 1e-3)
    size_t plane = 0;
};

Figures measure(const RenderOutput& out) {
    Figures f;
    const GBufferOutput& g = out.gbuffer;
    for (size_t p = 0; p < out.mean.pixelCount(); ++p) {
        if (g.hit.pixels.empty() || g.hit.pixels[p * 4] == 0xFFFFFFFFu) continue; // the environment, exactly 1
        ++f.plane;
        for (int k = 0; k < 3; ++k) {
            const float v = out.mean.pixels[p * 4 + k];
            const double se = std::sqrt(double(out.variance.pixels[p * 4 + k]) / double(out.spp));
            f.darkest = std::min(f.darkest, v);
            f.brightest = std::max(f.brightest, v);
            f.aboveNoise += k == 1 && v > 1.0 + std::max(5.0 * se, 2e-3); // 2e-3: the raster's irradiance coefficients
            f.belowHalf += k == 1 && v < 0.5f;
        }
    }
    f.belowHalf /= double(std::max<size_t>(f.plane, 1));
    return f;
}

class NormalStrategyHardCase : public test::GpuTest {};

} // namespace

TEST_F(NormalStrategyHardCase, BumpsAtGrazingStayWithinOne) {
    const NormalStrategy strategies[] = {NormalStrategy::None, NormalStrategy::Flip, NormalStrategy::Switch,
                                         NormalStrategy::Keller, NormalStrategy::Microfacet};
    for (float roughness : {0.0f, 0.3f})
        for (Quality quality : {Quality::Raster, Quality::Reference})
            for (NormalStrategy strategy : strategies) {
                RenderSettings s;
                s.width = 96;
                s.height = 48;
                s.spp = quality == Quality::Raster ? 1 : 64;
                s.quality = quality;
                s.maxDepth = 8;
                s.normalStrategy = strategy;
                s.encoding = OutputEncoding::Linear;
                s.readBackRadiance = true;
                s.readBackGBuffer = true;
                auto out = test::renderer().render(bumpyPlane(roughness), s);
                ASSERT_TRUE(out) << out.error().message;
                const Figures f = measure(*out);
                std::printf("roughness %.1f, %-9s %-6s: plane pixels %zu, darkest %.3f, brightest %.4f, %.1f%% below "
                            "0.5, %zu above 1 + noise, %llu rejected, %.0f ms\n",
                            double(roughness), std::string(toString(quality)).c_str(),
                            std::string(toString(strategy)).c_str(), f.plane, double(f.darkest), double(f.brightest),
                            100.0 * f.belowHalf, f.aboveNoise, (unsigned long long)out->paths.rejected,
                            out->timings.renderMs);
                if (std::getenv("PENUMBRA_WRITE_IMAGES")) {
                    const std::string name = "normal_strategy_" + std::string(toString(quality)) + "_" +
                                             std::string(toString(strategy)) + "_" +
                                             std::to_string(int(roughness * 10)) + ".png";
                    (void)writePng(name, out->display);
                }
                EXPECT_GT(f.plane, 1000u) << "the plane fills part of the image";
                EXPECT_EQ(f.aboveNoise, 0u) << toString(strategy);
                EXPECT_LE(f.brightest, 1.0f + 0.2f) << toString(strategy);
                EXPECT_EQ(out->paths.rejected, 0u);
                if (strategy == NormalStrategy::Keller || strategy == NormalStrategy::Switch ||
                    strategy == NormalStrategy::Microfacet) {
                    EXPECT_GE(f.darkest, 0.5f) << toString(strategy) << ": no black fringe";
                }
                if (quality == Quality::Reference && strategy == NormalStrategy::None) {
                    EXPECT_LT(f.darkest, 0.1f) << "the case is hard: without a strategy paths end below the surface";
                }
            }
}
