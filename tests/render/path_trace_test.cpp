// Reference-quality path tracing against analytic answers: a white Lambert sphere in a
// uniform environment of radiance 1 is 1 everywhere (the furnace), and inside a closed
// sphere of albedo 0.5 that emits 0.5 a path of d interactions gathers 1 - 0.5^d, exactly
// without Russian roulette and in expectation with it; the demo scene's reference render
// has no NaN or Inf.
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "core/process_memory.h"
#include "gpu_test.h"
#include "image_compare.h"
#include "penumbra/environment.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "shared/gbuffer.h"
#include "test_util.h"

using namespace penumbra;

namespace {

constexpr float kPi = 3.14159265358979f;

// A closed, flat-shaded UV sphere: each triangle has its own corners and its face normal, so
// shading and geometric normals agree. (With interpolated normals some cosine-sampled
// directions fall below the faces and end their paths: a darkening of the shading-normal
// kind, which these analytic checks must not mix in.)
Mesh sphereMesh(uint32_t rings = 24, uint32_t segments = 48) {
    auto at = [&](uint32_t r, uint32_t s) {
        const float phi = kPi * float(r) / float(rings), theta = 2.0f * kPi * float(s) / float(segments);
        return glm::vec3(std::sin(phi) * std::sin(theta), std::cos(phi), std::sin(phi) * std::cos(theta));
    };
    Mesh m;
    auto triangle = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c) {
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        for (const glm::vec3& p : {a, b, c}) {
            m.indices.push_back(uint32_t(m.positions.size()));
            m.positions.push_back(p);
            m.normals.push_back(n);
        }
    };
    for (uint32_t r = 0; r < rings; ++r)
        for (uint32_t s = 0; s < segments; ++s) {
            // None at the poles, where they would be degenerate.
            if (r > 0) triangle(at(r, s), at(r + 1, s), at(r, s + 1));
            if (r + 1 < rings) triangle(at(r, s + 1), at(r + 1, s), at(r + 1, s + 1));
        }
    return m;
}

Material lambert(glm::vec3 albedo) {
    Material m;
    m.baseColorFactor = glm::vec4(albedo, 1.0f);
    m.specularFactor = 0.0f; // pure Lambert: cosine sampling is exact, f cos / pdf = albedo
    return m;
}

RenderSettings reference(uint32_t spp, uint32_t maxDepth, uint32_t rouletteDepth) {
    RenderSettings s;
    s.width = s.height = 32;
    s.spp = spp;
    s.quality = Quality::Reference;
    s.maxDepth = maxDepth;
    s.rouletteDepth = rouletteDepth;
    s.encoding = OutputEncoding::Linear;
    return s;
}

// The camera at the centre of a closed sphere of albedo 0.5 that emits 0.5.
Scene insideSphere() {
    Scene s;
    s.meshes = {sphereMesh()};
    s.instances = {{0, glm::mat4(3.0f)}};
    Material m = lambert(glm::vec3(0.5f));
    m.emissiveFactor = glm::vec3(0.5f);
    s.materials = {m};
    Camera c;
    c.position = {0.0f, 0.0f, 0.0f};
    c.target = {0.0f, 0.0f, -1.0f};
    c.yFov = 1.2f;
    s.cameras = {c};
    return s;
}

// A lat-long map, a rough metal and a rough dielectric sphere on a Lambert floor, under a
// sun; a pinhole camera.
Scene strategiesScene() {
    auto load = loadLatLongMap(PENUMBRA_TEST_DATA_DIR "/env/OrientationLatLong.exr");
    EXPECT_TRUE(load) << load.error().message;
    Scene s;
    Mesh floor;
    floor.positions = {{-3, -1, -3}, {3, -1, -3}, {-3, -1, 3}, {3, -1, 3}};
    floor.normals.assign(4, glm::vec3(0, 1, 0));
    floor.indices = {0, 2, 1, 1, 2, 3};
    floor.material = 2;
    Mesh ball = sphereMesh();
    Mesh glossy = ball;
    glossy.material = 1;
    s.meshes = {ball, glossy, floor};
    glm::mat4 left(0.8f), right(0.8f);
    left[3] = glm::vec4(-0.9f, -0.2f, 0.0f, 1.0f);
    right[3] = glm::vec4(0.9f, -0.2f, 0.0f, 1.0f);
    s.instances = {{0, left}, {1, right}, {2, glm::mat4(1.0f)}};
    Material metal;
    metal.baseColorFactor = glm::vec4(0.95f, 0.64f, 0.54f, 1.0f);
    metal.metallicFactor = 1.0f;
    metal.roughnessFactor = 0.8f;
    Material dielectric;
    dielectric.baseColorFactor = glm::vec4(0.1f, 0.3f, 0.7f, 1.0f);
    dielectric.roughnessFactor = 0.6f;
    s.materials = {metal, dielectric, lambert(glm::vec3(0.6f))};
    Camera c;
    c.position = {0.0f, 0.8f, 4.0f};
    c.target = {0.0f, -0.3f, 0.0f};
    c.yFov = 0.8f;
    s.cameras = {c};
    s.environment = load->environment;
    s.environment.rotationDegrees = 40.0f;
    Light sun;
    sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, -0.4f));
    sun.intensity = 1.5f;
    s.lights = {sun};
    return s;
}

// Pixel channels whose means differ significantly between two renders of n samples each (a
// two-sample Z-test, Sidak-corrected, alpha 0.01), and the worst |z|.
size_t differingChannels(const RenderOutput& a, const RenderOutput& b, uint32_t n, double& worst) {
    const double tests = double(a.mean.pixelCount() * 3);
    const double perTest = 1.0 - std::pow(1.0 - 0.01, 1.0 / tests);
    size_t failed = 0;
    worst = 0.0;
    for (size_t i = 0; i < a.mean.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = double(a.mean.pixels[i]) - double(b.mean.pixels[i]);
        const double var = (double(a.variance.pixels[i]) + double(b.variance.pixels[i])) / n;
        if (var < 1e-12) {
            failed += std::fabs(d) > 1e-4;
            continue;
        }
        const double z = std::fabs(d) / std::sqrt(var);
        worst = std::max(worst, z);
        failed += std::erfc(z / std::sqrt(2.0)) < perTest;
    }
    return failed;
}

// The mean of an image's colour channels (alpha left out).
double colourMean(const ImageF& img) {
    double sum = 0.0;
    for (size_t i = 0; i < img.pixels.size(); ++i)
        if (i % 4 != 3) sum += img.pixels[i];
    return sum / double(img.pixelCount() * 3);
}

// Three estimates of one image, 64 samples at 48x36 from `base`'s other settings: MIS,
// material samples only and light samples only, each from its own seed (seed + the
// strategy), written to the scratch folder as prefix_<strategy>.png. Fewer than three
// outputs where a render failed (and the test with them).
std::vector<RenderOutput> renderEachStrategy(const Scene& scene, RenderSettings base, uint64_t seed,
                                             const std::string& prefix) {
    std::vector<RenderOutput> outs;
    for (LightSampling sampling : {LightSampling::Mis, LightSampling::Brdf, LightSampling::Nee}) {
        RenderSettings settings = base;
        settings.spp = 64;
        settings.width = 48;
        settings.height = 36;
        settings.sampling = sampling;
        settings.seed = uint64_t(sampling) + seed; // independent estimates
        auto out = test::renderer().render(scene, settings);
        if (!out) {
            ADD_FAILURE() << out.error().message;
            break;
        }
        (void)writePng(test::scratchPath("path_trace", prefix + "_" + std::string(toString(sampling)) + ".png"),
                       out->display);
        outs.push_back(std::move(*out));
    }
    return outs;
}

class PathTrace : public test::GpuTest {};

} // namespace

// A white Lambert sphere under a uniform environment of radiance 1.
Scene furnace() {
    Scene s;
    s.meshes = {sphereMesh()};
    s.instances = {{0, glm::mat4(1.0f)}};
    s.materials = {lambert(glm::vec3(1.0f))};
    Camera c;
    c.position = {0.0f, 0.3f, 3.0f};
    c.target = {0.0f, 0.0f, 0.0f};
    c.yFov = 0.9f;
    s.cameras = {c};
    s.environment.kind = EnvironmentKind::Uniform;
    s.environment.color = glm::vec3(1.0f);
    return s;
}

TEST_F(PathTrace, WhiteFurnace) {
    // Material samples alone: cosine sampling of a Lambert surface has f cos / pdf = 1, so
    // every path is exactly 1. With environment samples (NEE, MIS) paths vary; their mean
    // over the image must still be 1 within pbrt's analytic-scene tolerance, 0.025.
    for (LightSampling sampling : {LightSampling::Brdf, LightSampling::Nee, LightSampling::Mis}) {
        RenderSettings settings = reference(sampling == LightSampling::Brdf ? 4 : 32, 5, 3);
        settings.sampling = sampling;
        auto out = test::renderer().render(furnace(), settings);
        ASSERT_TRUE(out) << out.error().message;
        double worst = 0.0, sum = 0.0;
        for (size_t i = 0; i < out->mean.pixels.size(); ++i)
            if (i % 4 != 3) {
                worst = std::max(worst, std::fabs(double(out->mean.pixels[i]) - 1.0));
                sum += out->mean.pixels[i];
            }
        const double mean = sum / double(out->mean.pixelCount() * 3);
        std::printf("white furnace, %s: image mean %.5f, worst pixel |L - 1| = %.2e\n",
                    std::string(toString(sampling)).c_str(), mean, worst);
        const PathStats& p = out->paths;
        EXPECT_EQ(p.paths, uint64_t(32 * 32) * settings.spp);
        EXPECT_EQ(p.rejected, 0u);
        EXPECT_GE(p.nodeVisits, p.rays) << "every ray reads the root";
        if (sampling == LightSampling::Brdf) {
            // No lights to sample: a camera ray per path and one more per interaction (the
            // sphere is convex: every bounce escapes).
            EXPECT_EQ(p.rays, p.paths + p.interactions);
            EXPECT_GT(p.interactions, p.paths / 4) << "the sphere covers part of the image";
        }
        EXPECT_NEAR(mean, 1.0, 0.025) << toString(sampling);
        if (sampling == LightSampling::Brdf) {
            EXPECT_LT(worst, 1e-4);
        }
    }
}

// The furnace with a white metal sphere of this roughness.
Scene whiteMetalFurnace(float roughness) {
    Scene s = furnace();
    Material metal;
    metal.baseColorFactor = glm::vec4(1.0f);
    metal.metallicFactor = 1.0f;
    metal.roughnessFactor = roughness;
    s.materials = {metal};
    return s;
}

TEST_F(PathTrace, AWhiteMirrorInTheFurnaceIsWhite) {
    // Roughness 0 is the exact mirror, a delta: every path reflects off the sphere with
    // weight exactly 1 (a white metal's Schlick factor) and escapes to the environment, which
    // counts in full under every strategy (no light sample could have found a delta's
    // direction). A metal mirror takes no light samples: a camera ray per path and one more
    // per interaction, whatever the strategy.
    const Scene scene = whiteMetalFurnace(0.0f);
    for (Quality quality : {Quality::Reference, Quality::Hybrid})
        for (LightSampling sampling : {LightSampling::Brdf, LightSampling::Nee, LightSampling::Mis}) {
            RenderSettings settings = reference(4, 5, 3);
            settings.quality = quality;
            settings.sampling = sampling;
            auto out = test::renderer().render(scene, settings);
            ASSERT_TRUE(out) << out.error().message;
            double worst = 0.0;
            for (size_t i = 0; i < out->mean.pixels.size(); ++i)
                if (i % 4 != 3) worst = std::max(worst, std::fabs(double(out->mean.pixels[i]) - 1.0));
            const PathStats& p = out->paths;
            std::printf("white mirror furnace, %s, %s: worst pixel |L - 1| = %.2e, %llu rays for %llu paths and %llu "
                        "interactions\n",
                        std::string(toString(quality)).c_str(), std::string(toString(sampling)).c_str(), worst,
                        (unsigned long long)p.rays, (unsigned long long)p.paths, (unsigned long long)p.interactions);
            EXPECT_LT(worst, 1e-5) << toString(sampling);
            EXPECT_EQ(p.rejected, 0u);
            EXPECT_GT(p.interactions, p.paths / 4) << "the sphere covers part of the image";
            // Hybrid's first hit is the rasteriser's: no ray for it.
            const uint64_t camera = quality == Quality::Hybrid ? 0u : p.paths;
            EXPECT_EQ(p.rays, camera + p.interactions) << toString(sampling);
        }
}

TEST_F(PathTrace, EnergyCompensationKeepsARoughWhiteMetalWhite) {
    // A white metal sphere of roughness 1 in the furnace. Single scattering loses much of the
    // light among its facets (the sphere is darker than the environment); with compensation
    // every pixel of it is 1 within the noise, in both path-traced qualities and in raster
    // (whose split sum is scaled by the same table: exactly 1 up to rounding).
    const Scene scene = whiteMetalFurnace(1.0f);
    for (Quality quality : {Quality::Raster, Quality::Reference, Quality::Hybrid})
        for (bool compensation : {false, true}) {
            RenderSettings settings = reference(quality == Quality::Raster ? 1 : 64, 5, 5);
            settings.quality = quality;
            settings.energyCompensation = compensation;
            settings.readBackGBuffer = true;
            auto out = test::renderer().render(scene, settings);
            ASSERT_TRUE(out) << out.error().message;
            double sum = 0.0, lowest = INFINITY, highest = 0.0;
            size_t pixels = 0;
            for (size_t p = 0; p < out->mean.pixelCount(); ++p) {
                if (out->gbuffer.hit.pixels[p * 4] == gpu::kGBufferNoHit) continue;
                const double v = out->mean.pixels[p * 4 + 1];
                sum += v;
                lowest = std::min(lowest, v);
                highest = std::max(highest, v);
                ++pixels;
            }
            const double mean = sum / double(std::max<size_t>(pixels, 1));
            std::printf("rough white metal in the furnace, %s, compensation %s: %zu sphere pixels, mean %.4f, "
                        "range %.4f..%.4f\n",
                        std::string(toString(quality)).c_str(), compensation ? "on" : "off", pixels, mean, lowest,
                        highest);
            ASSERT_GT(pixels, 200u);
            if (compensation) {
                EXPECT_NEAR(mean, 1.0, 0.01) << toString(quality);
            } else {
                EXPECT_LT(mean, 0.8) << toString(quality) << ": single scattering loses energy";
            }
        }
}

TEST_F(PathTrace, SamplingStrategiesAgree) {
    // Environment light found by material samples only, by light samples only, and by both
    // with MIS: three estimates of the same image (a lat-long map, a rough metal and a rough
    // dielectric sphere on a Lambert floor, under a sun), compared pixel by pixel with a
    // two-sample Z-test (Sidak-corrected, alpha 0.01). The lobes are rough on purpose: on a
    // glossy lobe light samples alone rarely land in it, and at 64 samples their mean and
    // variance are a heavy tail's (mostly too low), which no Z-test can judge.
    const std::vector<RenderOutput> outs = renderEachStrategy(strategiesScene(), reference(64, 4, 3), 1, "strategies");
    ASSERT_EQ(outs.size(), 3u);
    const double tests = double(outs[0].mean.pixelCount() * 3);
    for (size_t k : {1u, 2u}) {
        double worst = 0.0;
        const size_t failed = differingChannels(outs[0], outs[k], 64, worst);
        std::printf("mis vs %s: %zu of %.0f pixel channels differ significantly (worst |z| %.2f)\n",
                    k == 1 ? "brdf" : "nee", failed, tests, worst);
        EXPECT_LE(double(failed), 0.0025 * tests) << (k == 1 ? "brdf" : "nee");
    }
}

TEST_F(PathTrace, MicrofacetNormalMappingStrategiesAgree) {
    // The same three estimates with microfacet-based normal mapping on a floor that is a rough
    // metal under a normal map of 30 to 75 degree tilts: the walk's once-visiting paths are
    // weighed by MIS against light samples that evaluate them in closed form, the longer paths
    // count in full; if the two disagreed on any path the images would differ.
    Scene s = strategiesScene();
    Mesh& floor = s.meshes[2];
    floor.uv0 = {{0, 0}, {3, 0}, {0, 3}, {3, 3}};
    floor.tangents.assign(4, glm::vec4(1, 0, 0, 1));
    Image img{"tilts", 4, 4, std::vector<uint8_t>(64)};
    for (uint32_t i = 0; i < 16; ++i) {
        const float tilt = glm::radians(30.0f + 3.0f * float(i)), phi = 0.4f * float(i);
        const glm::vec3 n(std::sin(tilt) * std::cos(phi), std::sin(tilt) * std::sin(phi), std::cos(tilt));
        const glm::ivec3 c = glm::ivec3(glm::round((0.5f * n + 0.5f) * 255.0f));
        img.rgba8[i * 4] = uint8_t(c.x), img.rgba8[i * 4 + 1] = uint8_t(c.y), img.rgba8[i * 4 + 2] = uint8_t(c.z);
        img.rgba8[i * 4 + 3] = 255;
    }
    s.images = {img};
    Sampler nearest;
    nearest.magFilter = nearest.minFilter = FilterMode::Nearest;
    nearest.mipmaps = false;
    s.samplers = {nearest};
    Material floorMetal;
    floorMetal.baseColorFactor = glm::vec4(0.9f, 0.9f, 0.8f, 1.0f);
    floorMetal.metallicFactor = 1.0f;
    floorMetal.roughnessFactor = 0.6f;
    floorMetal.normalTexture.image = 0;
    s.materials[2] = floorMetal;
    RenderSettings settings = reference(64, 4, 3);
    settings.normalStrategy = NormalStrategy::Microfacet;
    const std::vector<RenderOutput> outs = renderEachStrategy(s, settings, 11, "microfacet");
    ASSERT_EQ(outs.size(), 3u);
    for (const RenderOutput& out : outs)
        EXPECT_EQ(out.paths.rejected, 0u);
    const double tests = double(outs[0].mean.pixelCount() * 3);
    for (size_t k : {1u, 2u}) {
        double worst = 0.0;
        const size_t failed = differingChannels(outs[0], outs[k], 64, worst);
        // The image means, whose standard error is small enough to see a bias of 1%.
        double sum = 0.0, var = 0.0;
        for (size_t i = 0; i < outs[0].mean.pixels.size(); ++i)
            if (i % 4 != 3) {
                sum += double(outs[0].mean.pixels[i]) - double(outs[k].mean.pixels[i]);
                var += (double(outs[0].variance.pixels[i]) + double(outs[k].variance.pixels[i])) / 64.0;
            }
        const double zMean = std::fabs(sum) / std::sqrt(var);
        std::printf("microfacet normal mapping, mis vs %s: %zu of %.0f pixel channels differ significantly (worst "
                    "|z| %.2f), image means %.4f and %.4f (|z| %.2f)\n",
                    k == 1 ? "brdf" : "nee", failed, tests, worst, colourMean(outs[0].mean), colourMean(outs[k].mean),
                    zMean);
        EXPECT_LE(double(failed), 0.0025 * tests) << (k == 1 ? "brdf" : "nee");
        EXPECT_LT(zMean, 4.0) << (k == 1 ? "brdf" : "nee");
    }
}

TEST_F(PathTrace, EnvironmentStrategiesAgree) {
    // Light samples from the texel table and from the tessellated sphere: two proposals for
    // the same integral (the radiance is the map's either way), so with light samples only and
    // with MIS the images must agree pixel by pixel (the Z-test above); and the sphere keeps
    // the white furnace at 1.
    const Scene s = strategiesScene();
    for (LightSampling sampling : {LightSampling::Nee, LightSampling::Mis}) {
        std::vector<RenderOutput> outs;
        for (EnvironmentSampling env : {EnvironmentSampling::Table, EnvironmentSampling::Sphere}) {
            RenderSettings settings = reference(64, 4, 3);
            settings.width = 48;
            settings.height = 36;
            settings.sampling = sampling;
            settings.environmentSampling = env;
            settings.seed = 10 + uint64_t(env); // independent estimates
            auto out = test::renderer().render(s, settings);
            ASSERT_TRUE(out) << out.error().message;
            (void)writePng(test::scratchPath("path_trace", "environment_" + std::string(toString(env)) + "_" +
                                                               std::string(toString(sampling)) + ".png"),
                           out->display);
            outs.push_back(std::move(*out));
        }
        double worst = 0.0;
        const double tests = double(outs[0].mean.pixelCount() * 3);
        const size_t failed = differingChannels(outs[0], outs[1], 64, worst);
        std::printf("%s, table vs sphere: %zu of %.0f pixel channels differ significantly (worst |z| %.2f)\n",
                    std::string(toString(sampling)).c_str(), failed, tests, worst);
        EXPECT_LE(double(failed), 0.0025 * tests) << toString(sampling);
    }
    RenderSettings settings = reference(32, 5, 3);
    settings.sampling = LightSampling::Nee;
    settings.environmentSampling = EnvironmentSampling::Sphere;
    auto out = test::renderer().render(furnace(), settings);
    ASSERT_TRUE(out) << out.error().message;
    const double mean = colourMean(out->mean);
    std::printf("white furnace, light samples from the sphere: image mean %.5f\n", mean);
    EXPECT_NEAR(mean, 1.0, 0.025);
    EXPECT_EQ(out->paths.rejected, 0u);
}

TEST_F(PathTrace, HybridAgreesWithReference) {
    // Paths from the G-buffer's first hits against paths from camera rays: the same image.
    const Scene s = strategiesScene();
    std::vector<RenderOutput> outs;
    for (Quality q : {Quality::Reference, Quality::Hybrid}) {
        RenderSettings settings = reference(64, 4, 3);
        settings.width = 48;
        settings.height = 36;
        settings.quality = q;
        settings.seed = uint64_t(q) + 7;
        auto out = test::renderer().render(s, settings);
        ASSERT_TRUE(out) << out.error().message;
        (void)writePng(test::scratchPath("path_trace", "quality_" + std::string(toString(q)) + ".png"), out->display);
        ASSERT_TRUE(out->timings.passes.size() >= 1);
        outs.push_back(std::move(*out));
    }
    bool rasterised = false;
    for (const PassTiming& p : outs[1].timings.passes)
        rasterised |= p.name == "gbuffer";
    EXPECT_TRUE(rasterised) << "hybrid quality starts from the G-buffer";
    double worst = 0.0;
    const size_t failed = differingChannels(outs[0], outs[1], 64, worst);
    const double tests = double(outs[0].mean.pixelCount() * 3);
    std::printf("reference vs hybrid: %zu of %.0f pixel channels differ significantly (worst |z| %.2f)\n", failed,
                tests, worst);
    EXPECT_LE(double(failed), 0.0025 * tests);
}

namespace {

// strategiesScene with a checker on its floor (24 x 24 cells of 0.25 m, nearest texels) and
// no sun: detail below the pixel everywhere (the checker seen at a grazing angle, the
// spheres' silhouettes, the map's lettering behind them), so how well a quality integrates
// over each pixel shows in its error, beside the noise of the bounces.
Scene subPixelDetailScene() {
    Scene s = strategiesScene();
    Image checker{"checker", 128, 128, std::vector<uint8_t>(128 * 128 * 4, 255)};
    for (uint32_t y = 0; y < 128; ++y)
        for (uint32_t x = 0; x < 128; ++x)
            if (((x / 16) ^ (y / 16)) & 1u)
                for (int c = 0; c < 3; ++c)
                    checker.rgba8[(size_t(y) * 128 + x) * 4 + c] = 24;
    s.images = {checker};
    Sampler nearest;
    nearest.magFilter = FilterMode::Nearest;
    s.samplers = {nearest};
    Mesh& floor = s.meshes[2];
    floor.uv0 = {{0, 0}, {3, 0}, {0, 3}, {3, 3}};
    s.materials[2].baseColorFactor = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
    s.materials[2].baseColorTexture.image = 0;
    s.lights.clear();
    return s;
}

// relMSE of `test` against `truth` (penumbra::computeMetrics: epsilon 1e-2).
double relMse(const ImageF& test, const ImageF& truth) {
    auto m = computeMetrics(test, truth);
    EXPECT_TRUE(m) << m.error().message;
    return m ? m->relMse : 0.0;
}

} // namespace

TEST_F(PathTrace, HybridIsNoNoisierThanReference) {
    // At equal samples, paths from the G-buffer's jittered first hits must be as good an
    // estimate as paths from camera rays whose pixel offsets are the Sobol sampler's: their
    // relMSE at 16 samples against 128 samples of reference quality (32 x 32, max depth 2),
    // summed over four seeds. Here hybrid gives 0.97x reference's; a jitter hashed afresh for
    // each sample, not stratified over them, gave 1.52x (1.18x to 2.19x by seed).
    auto scene = test::renderer().prepare(subPixelDetailScene());
    ASSERT_TRUE(scene) << scene.error().message;
    RenderSettings s = reference(128, 2, 3);
    s.seed = 1000;
    auto truth = test::renderer().render(*scene, s);
    ASSERT_TRUE(truth) << truth.error().message;
    (void)writePng(test::scratchPath("path_trace", "sub_pixel_detail_truth.png"), truth->display);
    s.spp = 16;
    double sum[2] = {0.0, 0.0};
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        s.seed = seed;
        double e[2];
        for (int q = 0; q < 2; ++q) {
            s.quality = q == 0 ? Quality::Reference : Quality::Hybrid;
            auto out = test::renderer().render(*scene, s);
            ASSERT_TRUE(out) << out.error().message;
            e[q] = relMse(out->mean, truth->mean);
            sum[q] += e[q];
        }
        std::printf("seed %llu: relMSE reference %.3e, hybrid %.3e (%.2fx)\n", (unsigned long long)seed, e[0], e[1],
                    e[1] / e[0]);
    }
    std::printf("over the seeds: reference %.3e, hybrid %.3e (%.2fx)\n", sum[0], sum[1], sum[1] / sum[0]);
    EXPECT_LE(sum[1], 1.2 * sum[0]) << "hybrid quality is noisier than reference quality at equal samples";
}

TEST_F(PathTrace, HybridWithAnApertureTracesCameraRays) {
    // The demo's camera has a lens: hybrid quality then traces its camera rays, as reference does.
    RenderSettings settings = reference(2, 3, 3);
    settings.width = 32;
    settings.height = 18;
    auto ref = test::renderer().render(makeDemoScene(), settings);
    settings.quality = Quality::Hybrid;
    auto hybrid = test::renderer().render(makeDemoScene(), settings);
    ASSERT_TRUE(ref && hybrid);
    EXPECT_EQ(ref->mean.pixels, hybrid->mean.pixels);
}

TEST_F(PathTrace, DepthLimitGivesTheGeometricSeries) {
    const Scene s = insideSphere();
    for (uint32_t d = 1; d <= 5; ++d) {
        // Russian roulette after the last interaction and material samples only (the emitter's
        // own samples would add noise): every path is the same number.
        RenderSettings settings = reference(2, d, d + 1);
        settings.sampling = LightSampling::Brdf;
        auto out = test::renderer().render(s, settings);
        ASSERT_TRUE(out) << out.error().message;
        const double expected = 1.0 - std::pow(0.5, d);
        double worst = 0.0;
        for (size_t i = 0; i < out->mean.pixels.size(); ++i)
            if (i % 4 != 3) worst = std::max(worst, std::fabs(double(out->mean.pixels[i]) - expected));
        std::printf("depth %u: expected %.5f, worst deviation %.2e\n", d, expected, worst);
        EXPECT_LT(worst, 1e-4) << "depth " << d;
    }
}

TEST_F(PathTrace, EveryStrategyCountsTheSamePaths) {
    // Light samples of the emitter at interaction k light interaction k + 1: at the depth
    // limit they must stop where material samples do, or NEE and MIS would add a bounce.
    const Scene s = insideSphere();
    for (uint32_t d : {2u, 4u})
        for (LightSampling sampling : {LightSampling::Nee, LightSampling::Mis}) {
            RenderSettings settings = reference(256, d, d + 1);
            settings.width = settings.height = 16;
            settings.sampling = sampling;
            auto out = test::renderer().render(s, settings);
            ASSERT_TRUE(out) << out.error().message;
            double sum = 0.0, variance = 0.0;
            const double n = double(out->mean.pixelCount());
            for (size_t p = 0; p < out->mean.pixelCount(); ++p) {
                sum += out->mean.pixels[p * 4 + 1];
                variance += out->variance.pixels[p * 4 + 1];
            }
            const double mean = sum / n, expected = 1.0 - std::pow(0.5, d);
            const double standardError = std::sqrt(variance / n / (256.0 * n));
            std::printf("depth %u, %s: mean %.5f, expected %.5f, standard error %.5f\n", d,
                        std::string(toString(sampling)).c_str(), mean, expected, standardError);
            EXPECT_LT(std::fabs(mean - expected), 4.0 * standardError + 1e-5) << toString(sampling) << " depth " << d;
        }
}

TEST_F(PathTrace, RussianRouletteStaysUnbiased) {
    // Roulette from the first interaction on, and the emitter sampled too (MIS): noisy paths,
    // the same expectation.
    const Scene s = insideSphere();
    const uint32_t d = 6, spp = 64;
    auto out = test::renderer().render(s, reference(spp, d, 1));
    ASSERT_TRUE(out) << out.error().message;
    double sum = 0.0, variance = 0.0;
    const size_t pixels = out->mean.pixelCount();
    for (size_t p = 0; p < pixels; ++p) {
        sum += out->mean.pixels[p * 4 + 1];
        variance += out->variance.pixels[p * 4 + 1];
    }
    const double n = double(pixels), mean = sum / n, expected = 1.0 - std::pow(0.5, d);
    const double standardError = std::sqrt(variance / n / (double(spp) * n));
    std::printf("roulette: mean %.5f, expected %.5f, standard error %.5f\n", mean, expected, standardError);
    EXPECT_GT(variance, 0.0) << "roulette must make paths differ";
    EXPECT_LT(std::fabs(mean - expected), 4.0 * standardError + 1e-6);
}

TEST_F(PathTrace, ApertureZeroIsThePinholeToTheBit) {
    // The demo's camera has a lens. With the aperture set to 0 every lens sample (disc or
    // hexagon) gives the pinhole's rays, so the images match a camera without a lens to the bit.
    Scene pinhole = makeDemoScene();
    pinhole.cameras[0].apertureRadius = 0.0f;
    RenderSettings settings = reference(2, 3, 3);
    settings.width = 32;
    settings.height = 18;
    auto expected = test::renderer().render(pinhole, settings);
    ASSERT_TRUE(expected) << expected.error().message;
    settings.apertureRadius = 0.0f;
    for (uint32_t blades : {0u, 6u}) {
        settings.apertureBlades = blades;
        auto out = test::renderer().render(makeDemoScene(), settings);
        ASSERT_TRUE(out) << out.error().message;
        EXPECT_EQ(out->mean.pixels, expected->mean.pixels) << blades << " blades";
    }
    settings.apertureRadius = 0.05f; // and a real aperture does change the image
    auto blurred = test::renderer().render(makeDemoScene(), settings);
    ASSERT_TRUE(blurred);
    EXPECT_NE(blurred->mean.pixels, expected->mean.pixels);
}

namespace {

// A closed room 4 x 3 x 4 m lit by an emitting panel 30 cm under its ceiling (at 1e5 a float
// steps by 2^-7 m and ray origins move by up to 6 cm: features must be larger; the panel's
// corners are multiples of 2^-7, so its area is the same there), a sphere on its floor,
// the camera inside; everything moved by `offset`.
Scene room(glm::vec3 offset) {
    Scene s;
    Mesh box;
    auto quad = [&](glm::vec3 o, glm::vec3 u, glm::vec3 v) { // faces along cross(u, v)
        const uint32_t base = uint32_t(box.positions.size());
        const glm::vec3 n = glm::normalize(glm::cross(u, v));
        for (glm::vec3 p : {o, o + u, o + v, o + u + v}) {
            box.positions.push_back(p + offset);
            box.normals.push_back(n);
        }
        box.indices.insert(box.indices.end(), {base, base + 1, base + 2, base + 1, base + 3, base + 2});
    };
    quad({-2, 0, -2}, {0, 0, 4}, {4, 0, 0}); // floor, up
    quad({-2, 3, -2}, {4, 0, 0}, {0, 0, 4}); // ceiling, down
    quad({-2, 0, -2}, {4, 0, 0}, {0, 3, 0}); // back wall
    quad({-2, 0, 2}, {0, 3, 0}, {4, 0, 0});  // front wall
    quad({-2, 0, -2}, {0, 3, 0}, {0, 0, 4}); // left wall
    quad({2, 0, -2}, {0, 0, 4}, {0, 3, 0});  // right wall
    Mesh panel;
    for (glm::vec3 p : {glm::vec3(-0.625f, 2.6875f, -0.625f), glm::vec3(0.625f, 2.6875f, -0.625f),
                        glm::vec3(-0.625f, 2.6875f, 0.625f), glm::vec3(0.625f, 2.6875f, 0.625f)}) {
        panel.positions.push_back(p + offset);
        panel.normals.push_back({0, -1, 0});
    }
    panel.indices = {0, 1, 2, 1, 3, 2};
    panel.material = 1;
    Mesh ball = sphereMesh(12, 24);
    for (glm::vec3& p : ball.positions)
        p = p * 0.6f + glm::vec3(0.3f, 0.6f, -0.4f) + offset;
    ball.material = 2;
    s.meshes = {box, panel, ball};
    s.instances = {{0, glm::mat4(1.0f)}, {1, glm::mat4(1.0f)}, {2, glm::mat4(1.0f)}};
    Material light = lambert(glm::vec3(0.0f));
    light.emissiveFactor = glm::vec3(4.0f);
    s.materials = {lambert(glm::vec3(0.7f)), light, lambert(glm::vec3(0.8f, 0.4f, 0.2f))};
    Camera c;
    c.position = glm::vec3(-1.2f, 1.6f, 1.8f) + offset;
    c.target = glm::vec3(0.2f, 0.8f, -0.6f) + offset;
    c.yFov = 1.0f;
    s.cameras = {c};
    return s;
}

} // namespace

TEST_F(PathTrace, AClosedRoomFarFromTheOriginRendersTheSame) {
    // Rays leave surfaces from error-bounded origins (shared/ray_offset.h): at 1e5, where a
    // float's step is 8 mm, the room must render as it does at the origin: no light leaking
    // in, no surface shadowing itself. A two-sample Z-test per pixel channel, and the means.
    std::vector<RenderOutput> outs;
    for (float at : {0.0f, 1e5f}) {
        RenderSettings settings = reference(64, 4, 3);
        settings.width = 48;
        settings.height = 36;
        settings.seed = at == 0.0f ? 21 : 22;
        auto out = test::renderer().render(room(glm::vec3(at)), settings);
        ASSERT_TRUE(out) << out.error().message;
        (void)writePng(test::scratchPath("path_trace", at == 0.0f ? "room_origin.png" : "room_1e5.png"), out->display);
        outs.push_back(std::move(*out));
    }
    double worst = 0.0;
    const size_t failed = differingChannels(outs[0], outs[1], 64, worst);
    const double means[2] = {colourMean(outs[0].mean), colourMean(outs[1].mean)};
    const double tests = double(outs[0].mean.pixelCount() * 3);
    std::printf("room at the origin vs at 1e5: %zu of %.0f pixel channels differ significantly (worst |z| %.2f); "
                "image means %.4f and %.4f\n",
                failed, tests, worst, means[0], means[1]);
    EXPECT_GT(means[0], 0.05) << "the room must be lit";
    EXPECT_LE(double(failed), 0.0025 * tests);
    EXPECT_NEAR(means[1] / means[0], 1.0, 0.02);
}

TEST_F(PathTrace, RadianceClampBoundsEverySample) {
    // One sample per pixel, so each pixel is one path: with the clamp none exceeds it, and
    // without it some do (the sun's caustics), so the bound is the clamp's doing. Off by
    // default, as it is bias.
    RenderSettings s = reference(1, 4, 3);
    s.width = 96;
    s.height = 54;
    EXPECT_EQ(s.radianceClamp, 0.0f);
    auto largest = [](const ImageF& img) {
        float m = 0.0f;
        for (size_t i = 0; i < img.pixels.size(); ++i)
            if (i % 4 != 3) m = std::max(m, img.pixels[i]);
        return m;
    };
    auto unclamped = test::renderer().render(makeDemoScene(), s);
    ASSERT_TRUE(unclamped) << unclamped.error().message;
    s.radianceClamp = 1.5f;
    auto clamped = test::renderer().render(makeDemoScene(), s);
    ASSERT_TRUE(clamped) << clamped.error().message;
    std::printf("largest component: %.2f unclamped, %.4f clamped at 1.5\n", largest(unclamped->mean),
                largest(clamped->mean));
    EXPECT_GT(largest(unclamped->mean), 1.5f);
    EXPECT_LE(largest(clamped->mean), 1.5f * (1.0f + 1e-6f));
    s.radianceClamp = -1.0f;
    EXPECT_FALSE(test::renderer().render(makeDemoScene(), s));
}

TEST_F(PathTrace, TheDemoHasNoNanOrInf) {
    RenderSettings s = reference(2, 5, 3);
    s.width = 96;
    s.height = 54;
    auto out = test::renderer().render(makeDemoScene(), s);
    ASSERT_TRUE(out) << out.error().message;
    (void)writePng(test::scratchPath("path_trace", "demo_reference.png"), out->display);
    size_t bad = 0;
    double sum = 0.0;
    for (float v : out->mean.pixels) {
        bad += !std::isfinite(v);
        sum += v;
    }
    EXPECT_EQ(bad, 0u);
    EXPECT_EQ(out->paths.rejected, 0u) << "no sample of the demo had a non-finite radiance";
    std::printf("demo, reference: %llu paths, %.2f rays and %.2f interactions a path, %.1f node visits a ray\n",
                static_cast<unsigned long long>(out->paths.paths), double(out->paths.rays) / double(out->paths.paths),
                double(out->paths.interactions) / double(out->paths.paths),
                double(out->paths.nodeVisits) / double(out->paths.rays));
    EXPECT_GT(sum / double(out->mean.pixels.size()), 0.1) << "the demo must be lit";
}

namespace {

// The demo at 128x72 and 4 seeded samples, in hybrid quality (a pinhole, so paths start at the
// G-buffer) or reference quality (the camera's thin lens), against its golden.
void expectDemoGolden(Quality quality, const char* name) {
    RenderSettings s = reference(4, 4, 3);
    s.width = 128;
    s.height = 72;
    s.seed = 11;
    s.quality = quality;
    s.encoding = OutputEncoding::SrgbFramebuffer;
    if (quality == Quality::Hybrid) s.apertureRadius = 0.0f;
    auto out = test::renderer().render(makeDemoScene(), s);
    ASSERT_TRUE(out) << out.error().message;
    // Guard against a golden of nothing: a lit image of many colours.
    std::set<uint32_t> colours;
    double luminance = 0;
    for (size_t p = 0; p < out->display.pixelCount(); ++p) {
        const uint8_t* px = &out->display.pixels[p * 4];
        colours.insert(uint32_t(px[0]) << 16 | uint32_t(px[1]) << 8 | px[2]);
        luminance += (0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2]) / 255.0 / double(out->display.pixelCount());
    }
    std::printf("%s: %zu distinct colours, mean display luminance %.3f\n", name, colours.size(), luminance);
    EXPECT_GT(colours.size(), 1000u);
    EXPECT_GT(luminance, 0.3);
    EXPECT_LT(luminance, 0.9);
    EXPECT_EQ(out->paths.rejected, 0u);
    // Same driver: the same bits but for rounding at a few edges. Another driver rounds
    // differently, and a path that turns the other way at one bounce lands elsewhere: noise
    // moves, so the stated bound there is loose (64 levels on 5% of the pixels).
    test::GoldenOptions options;
    options.otherDriver = {64, 0.05};
    EXPECT_TRUE(test::matchesGolden(name, out->display, options));
}

} // namespace

TEST_F(PathTrace, DemoHybridMatchesGolden) {
    expectDemoGolden(Quality::Hybrid, "demo_hybrid_128x72");
}

TEST_F(PathTrace, DemoReferenceMatchesGolden) {
    expectDemoGolden(Quality::Reference, "demo_reference_128x72");
}

// Many samples keep memory flat: a path dispatch must not leave anything behind. (On lavapipe
// a pushed uniform buffer whose values decide branches made the driver compile and keep a
// shader variant per dispatch: 2.2 MB a sample, 1.1 GB over these 512.)
TEST_F(PathTrace, ManySamplesKeepMemoryFlat) {
    const Scene scene = makeDemoScene();
    RenderSettings s;
    s.width = 8;
    s.height = 8;
    s.quality = Quality::Reference;
    s.spp = 32; // warm-up: the pipelines, the BVH and the tables
    auto prepared = test::renderer().prepare(scene);
    ASSERT_TRUE(prepared) << prepared.error().message;
    ASSERT_TRUE(test::renderer().render(*prepared, s));
    const double before = residentBytes();
    ASSERT_GT(before, 0.0);
    s.spp = 512;
    auto out = test::renderer().render(*prepared, s);
    ASSERT_TRUE(out) << out.error().message;
    const double grownMiB = (residentBytes() - before) / (1024.0 * 1024.0);
    std::printf("resident memory grew by %.1f MiB over 512 path samples\n", grownMiB);
    EXPECT_LT(grownMiB, 64.0);
}

// The path-length view: the sky (no interaction) is black, the ground (paths of one or two
// interactions) is not; another max depth is another ramp; raster quality has no paths.
TEST_F(PathTrace, ThePathLengthViewShowsHowLongPathsAre) {
    const Scene scene = makeDemoScene();
    RenderSettings s = reference(4, 2, 8);
    s.width = 64, s.height = 48;
    s.debugView = DebugView::PathLength;
    s.encoding = OutputEncoding::Linear;
    auto shallow = test::renderer().render(scene, s);
    ASSERT_TRUE(shallow.ok()) << shallow.error().message;
    const uint8_t* sky = shallow->display.at(32, 0);
    EXPECT_EQ(sky[0] + sky[1] + sky[2], 0) << "the sky's paths meet nothing";
    const uint8_t* ground = shallow->display.at(32, 47);
    EXPECT_GT(ground[0] + ground[1] + ground[2], 60) << "the ground's paths have interactions";
    s.maxDepth = 6;
    auto deep = test::renderer().render(scene, s);
    ASSERT_TRUE(deep.ok());
    EXPECT_NE(deep->display.pixels, shallow->display.pixels);
    s.quality = Quality::Raster;
    auto raster = test::renderer().render(scene, s);
    ASSERT_FALSE(raster.ok());
    EXPECT_NE(raster.error().message.find("path-length needs path tracing"), std::string::npos);
}
