// Environments on the CPU: the lat-long mapping shared with GLSL (landmarks, dense round
// trips through the poles and the seam, rotation), the procedural sky (finite everywhere,
// sun brightest, continuous at the horizon, sun irradiance), and loading lat-long maps
// (non-finite texels, size limits checked before allocation).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "penumbra/environment.h"
#include "penumbra/image_io.h"
#include "scene/environment.h"
#include "shared/latlong.h"
#include "shared/sky.h"
#include "test_util.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    return penumbra::test::scratchPath("environment", name);
}

// The lecture's formula (docs/techniques.md, section 3.1), in double: the reference the float
// code is held to.
glm::dvec3 lectureDirection(double u, double v) {
    const double pi = 3.14159265358979323846, theta = pi * (u - 1), phi = pi * v;
    return {std::sin(phi) * std::sin(theta), std::cos(phi), -std::sin(phi) * std::cos(theta)};
}

double angleBetween(glm::dvec3 a, glm::dvec3 b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

void expectDir(glm::vec3 got, glm::vec3 want, const char* what) {
    EXPECT_LT(glm::length(got - want), 1e-6f) << what << ": (" << got.x << ", " << got.y << ", " << got.z << ")";
}

} // namespace

TEST(LatLong, LandmarksOfTheConvention) {
    using namespace gpu;
    expectDir(latLongDirectionFromImage({0.5f, 0.5f}), {0, 0, -1}, "image centre looks toward -z");
    expectDir(latLongDirectionFromImage({0.75f, 0.5f}), {1, 0, 0}, "three quarters across: +x");
    expectDir(latLongDirectionFromImage({0.25f, 0.5f}), {-1, 0, 0}, "one quarter across: -x");
    expectDir(latLongDirectionFromImage({0.0f, 0.5f}), {0, 0, 1}, "left edge (the seam): +z");
    expectDir(latLongDirectionFromImage({0.3f, 0.0f}), {0, 1, 0}, "top row: +y");
    expectDir(latLongDirectionFromImage({0.3f, 1.0f}), {0, -1, 0}, "bottom row: -y");
    auto st = [](glm::vec3 d) { return latLongImageFromDirection(d); };
    EXPECT_EQ(st({0, 0, -1}), glm::vec2(0.5f, 0.5f));
    EXPECT_EQ(st({1, 0, 0}), glm::vec2(0.75f, 0.5f));
    EXPECT_EQ(st({-1, 0, 0}), glm::vec2(0.25f, 0.5f));
    EXPECT_EQ(st({0, 0, 1}), glm::vec2(0.0f, 0.5f)) << "the seam is s = 0, never 1";
    EXPECT_EQ(st({0, 1, 0}).y, 0.0f);
    EXPECT_EQ(st({0, -1, 0}).y, 1.0f);
    // The shared code is the lecture's formula (docs/techniques.md, section 3.1), u in [0,2].
    for (float u : {0.1f, 0.7f, 1.0f, 1.3f, 1.9f})
        for (float v : {0.05f, 0.5f, 0.8f}) {
            const glm::dvec3 want = lectureDirection(u, v);
            EXPECT_LT(glm::length(glm::dvec3(latLongDirectionFromUv({u, v})) - want), 1e-6) << u << ", " << v;
        }
}

// dir -> uv -> dir over a dense sweep: every 0.25 degrees in azimuth (the seam included),
// every 0.25 degrees in polar angle with both poles, plus points within 1e-6 of the seam
// and the poles. Float code against the double formula.
TEST(LatLong, RoundTripDenseSweepWithPolesAndSeam) {
    std::vector<double> us, vs;
    for (int i = 0; i <= 1440; ++i)
        us.push_back(2.0 * i / 1440.0);
    for (int j = 0; j <= 720; ++j)
        vs.push_back(j / 720.0);
    for (double e : {1e-6, 1e-5, 1e-3}) {
        us.insert(us.end(), {e, 2.0 - e, 1.0 - e, 1.0 + e});
        vs.insert(vs.end(), {e, 1.0 - e});
    }
    double worst = 0;
    for (double u : us)
        for (double v : vs) {
            const glm::dvec3 d = lectureDirection(u, v);
            const glm::vec2 uv = gpu::latLongUvFromDirection(glm::vec3(d));
            ASSERT_TRUE(uv.x >= 0.0f && uv.x < 2.0f && uv.y >= 0.0f && uv.y <= 1.0f) << u << ", " << v;
            const glm::vec2 st = gpu::latLongImageFromDirection(glm::vec3(d));
            ASSERT_TRUE(st.x >= 0.0f && st.x < 1.0f) << "s must stay in [0,1): " << st.x;
            worst = std::max(worst, angleBetween(glm::dvec3(gpu::latLongDirectionFromUv(uv)), d));
        }
    std::printf("dir -> uv -> dir: worst angle %.3g rad over %zu directions\n", worst, us.size() * vs.size());
    EXPECT_LT(worst, 1e-6);
}

// uv -> dir -> uv away from the poles (where u is not defined), u compared around the seam.
TEST(LatLong, UvRoundTripAndSeamContinuity) {
    double worst = 0;
    for (int i = 0; i <= 800; ++i)
        for (int j = 1; j < 400; ++j) {
            const glm::vec2 uv(2.0f * float(i) / 800.0f, float(j) / 400.0f);
            const glm::vec2 back = gpu::latLongUvFromDirection(gpu::latLongDirectionFromUv(uv));
            const double du = std::remainder(double(back.x) - uv.x, 2.0); // u = 0 and u = 2 are one place
            worst = std::max({worst, std::abs(du), std::abs(double(back.y) - uv.y)});
        }
    EXPECT_LT(worst, 2e-6);
    // Either side of the seam (+z) lands at either edge of the image.
    EXPECT_LT(gpu::latLongImageFromDirection(glm::normalize(glm::vec3(-1e-4f, 0, 1))).x, 1e-4f);
    EXPECT_GT(gpu::latLongImageFromDirection(glm::normalize(glm::vec3(1e-4f, 0, 1))).x, 1.0f - 1e-4f);
}

// Poles with every sign of zero: GLSL's atan(0, 0) is undefined, so the code must not use it.
TEST(LatLong, PolesAreDefinedForSignedZeros) {
    for (float y : {1.0f, -1.0f})
        for (float x : {0.0f, -0.0f})
            for (float z : {0.0f, -0.0f}) {
                const glm::vec2 uv = gpu::latLongUvFromDirection({x, y, z});
                EXPECT_EQ(uv.x, 1.0f);
                EXPECT_EQ(uv.y, y > 0 ? 0.0f : 1.0f);
                expectDir(gpu::latLongDirectionFromUv(uv), {0, y, 0}, "pole");
            }
}

TEST(LatLong, RotationAboutY) {
    const float c = std::cos(glm::radians(90.0f)), s = std::sin(glm::radians(90.0f));
    expectDir(gpu::rotateAboutY({0, 0, -1}, c, s), {-1, 0, 0}, "+90 takes -z to -x");
    expectDir(gpu::rotateAboutY({1, 0, 0}, c, s), {0, 0, -1}, "+90 takes +x to -z");
    expectDir(gpu::rotateAboutY({0, 1, 0}, c, s), {0, 1, 0}, "+y stays");
    expectDir(gpu::rotateAboutY(gpu::rotateAboutY({0.3f, 0.4f, 0.5f}, c, s), c, -s), {0.3f, 0.4f, 0.5f}, "inverse");
}

// A map whose texels hold their own direction: environmentRadiance must return (close to)
// the looked-up direction, and rotation must turn the content as documented.
TEST(LatLong, EnvironmentRadianceSamplesAndRotates) {
    auto map = std::make_shared<ImageF>(256, 128);
    for (uint32_t j = 0; j < map->height; ++j)
        for (uint32_t i = 0; i < map->width; ++i) {
            const glm::vec3 d =
                gpu::latLongDirectionFromImage({(float(i) + 0.5f) / 256.0f, (float(j) + 0.5f) / 128.0f});
            float* p = map->at(i, j);
            p[0] = d.x, p[1] = d.y, p[2] = d.z, p[3] = 1;
        }
    Environment env;
    env.kind = EnvironmentKind::LatLong;
    env.map = map;
    const glm::vec3 d = glm::normalize(glm::vec3(0.3f, 0.2f, -0.9f));
    EXPECT_LT(glm::length(environmentRadiance(env, d) - d), 2e-3f) << "bilinear between texel centres";
    env.rotationDegrees = 90.0f;
    EXPECT_LT(glm::length(environmentRadiance(env, {-1, 0, 0}) - glm::vec3(0, 0, -1)), 2e-3f)
        << "rotated +90: the map centre (-z) is seen toward -x";
    env.intensity = 2.0f;
    EXPECT_LT(glm::length(environmentRadiance(env, {-1, 0, 0}) - glm::vec3(0, 0, -2)), 4e-3f);
    Environment uniform;
    uniform.kind = EnvironmentKind::Uniform;
    uniform.color = {0.5f, 1.0f, 2.0f};
    uniform.intensity = 3.0f;
    EXPECT_EQ(environmentRadiance(uniform, {0, 0, 1}), glm::vec3(1.5f, 3.0f, 6.0f));
    EXPECT_EQ(environmentRadiance(Environment{}, {0, 0, 1}), glm::vec3(0.0f));
}

namespace {

// Directions over the whole sphere: a 1-degree grid with both poles, the horizon y = 0
// exactly and just either side, and the poles with every sign of zero.
std::vector<glm::vec3> sphereSweep() {
    std::vector<glm::vec3> dirs;
    for (int i = 0; i <= 360; ++i)
        for (int j = 0; j <= 180; ++j)
            dirs.push_back(gpu::latLongDirectionFromUv({float(i) / 180.0f, float(j) / 180.0f}));
    for (int i = 0; i < 360; ++i) {
        const float a = glm::radians(float(i));
        for (float y : {0.0f, 1e-7f, -1e-7f, 1e-4f, -1e-4f})
            dirs.push_back(glm::vec3(std::cos(a), y, std::sin(a)));
    }
    for (float x : {0.0f, -0.0f})
        for (float z : {0.0f, -0.0f})
            dirs.insert(dirs.end(), {glm::vec3(x, 1, z), glm::vec3(x, -1, z)});
    return dirs;
}

float luminance(glm::vec3 c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

} // namespace

TEST(Sky, FiniteAndNonNegativeEverywhere) {
    std::vector<SkyDescription> skies(7);
    skies[1].sunRadiusDegrees = 0.01f;
    skies[2].sunRadiusDegrees = 45.0f;
    skies[3].horizonBlendDegrees = 0.001f;
    skies[4].toSun = {0, 1, 0}; // the sun on the pole
    skies[5].toSun = {1, 0, 0}; // on the horizon
    skies[6].toSun = {0.2f, -0.5f, 0.3f};
    const auto dirs = sphereSweep();
    for (size_t k = 0; k < skies.size(); ++k) {
        Environment env;
        env.kind = EnvironmentKind::Sky;
        env.sky = skies[k];
        ASSERT_TRUE(validateEnvironment(env)) << validateEnvironment(env).error().message;
        const gpu::SkyGpu sky = makeSkyGpu(skies[k]);
        size_t bad = 0;
        for (const glm::vec3& d : dirs) {
            const glm::vec3 c = gpu::skyRadiance(sky, d);
            bad += !(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) &&
                     glm::all(glm::greaterThanEqual(c, glm::vec3(0))));
        }
        EXPECT_EQ(bad, 0u) << "sky " << k << ": non-finite or negative radiance";
    }
    std::printf("sky: %zu directions x %zu skies, all finite and >= 0\n", dirs.size(), skies.size());
}

TEST(Sky, SunDirectionIsTheBrightest) {
    const SkyDescription desc;
    const gpu::SkyGpu sky = makeSkyGpu(desc);
    const float atSun = luminance(gpu::skyRadiance(sky, sky.toSun));
    float brightest = 0;
    for (const glm::vec3& d : sphereSweep())
        brightest = std::max(brightest, luminance(gpu::skyRadiance(sky, d)));
    EXPECT_GE(atSun, brightest);
    EXPECT_GT(atSun, 1000.0f * luminance(desc.zenith)) << "the disc is small, so its radiance is large";
    // Below the horizon the ground hides the sun.
    SkyDescription low = desc;
    low.toSun = {0.3f, -0.2f, -0.9f};
    const gpu::SkyGpu lowSky = makeSkyGpu(low);
    EXPECT_EQ(gpu::skyRadiance(lowSky, lowSky.toSun), low.ground);
}

// Sky to ground is blended over +-horizonBlend, so the radiance is Lipschitz across the
// horizon: |L(+delta) - L(-delta)| <= 2 delta * (the model's slope bound), shrinking with delta.
TEST(Sky, ContinuousAcrossTheHorizonAndTheSunEdge) {
    const SkyDescription desc;
    const gpu::SkyGpu sky = makeSkyGpu(desc);
    const float slope = 1.5f / (2.0f * sky.horizonBlend) * glm::length(desc.horizon - desc.ground) +
                        gpu::kSkyGradientExponent * glm::length(desc.zenith - desc.horizon);
    for (float delta : {1e-2f, 1e-3f, 1e-4f, 1e-5f})
        for (int i = 0; i < 36; ++i) {
            const float a = glm::radians(10.0f * float(i));
            const glm::vec3 up(std::cos(a) * std::cos(delta), std::sin(delta), std::sin(a) * std::cos(delta));
            const glm::vec3 down(up.x, -up.y, up.z);
            const float jump = glm::length(gpu::skyRadiance(sky, up) - gpu::skyRadiance(sky, down));
            EXPECT_LE(jump, 2.0f * delta * slope * 1.01f + 1e-6f) << "delta " << delta << " azimuth " << 10 * i;
        }
    // Across the sun's edge, steps of radius / 1000 change the radiance by at most 3% of the
    // disc's (the edge spans 10% of the radius: ~100 steps).
    const glm::vec3 side = glm::normalize(glm::cross(sky.toSun, glm::vec3(0, 1, 0)));
    const float r = glm::radians(desc.sunRadiusDegrees);
    glm::vec3 previous = gpu::skyRadiance(sky, sky.toSun);
    for (int k = 1; k <= 2000; ++k) {
        const float t = r * float(k) / 1000.0f;
        const glm::vec3 now = gpu::skyRadiance(sky, std::cos(t) * sky.toSun + std::sin(t) * side);
        EXPECT_LE(glm::length(now - previous), 0.03f * glm::length(sky.sunRadiance)) << "at " << k << "/1000 radius";
        previous = now;
    }
}

// The disc's radiance integrated over solid angle gives back sunIrradiance * sunColor.
TEST(Sky, SunDiscIntegratesToItsIrradiance) {
    for (float radius : {0.2666f, 5.0f}) {
        SkyDescription desc;
        desc.sunRadiusDegrees = radius;
        SkyDescription dark = desc;
        dark.sunIrradiance = 0.0f;
        const gpu::SkyGpu sky = makeSkyGpu(desc), noSun = makeSkyGpu(dark);
        glm::vec3 t = glm::normalize(glm::cross(sky.toSun, glm::vec3(0, 1, 0))), b = glm::cross(sky.toSun, t);
        const int nTheta = 3000, nPhi = 96;
        const double maxTheta = 1.5 * glm::radians(double(radius));
        glm::dvec3 sum(0.0);
        for (int i = 0; i < nTheta; ++i) {
            const double theta = maxTheta * (i + 0.5) / nTheta;
            for (int j = 0; j < nPhi; ++j) {
                const double phi = 2.0 * 3.14159265358979 * (j + 0.5) / nPhi;
                const glm::vec3 d =
                    glm::normalize(float(std::cos(theta)) * sky.toSun +
                                   float(std::sin(theta)) * (float(std::cos(phi)) * t + float(std::sin(phi)) * b));
                const glm::dvec3 disc = glm::dvec3(gpu::skyRadiance(sky, d) - gpu::skyRadiance(noSun, d));
                sum += disc * std::sin(theta) * (maxTheta / nTheta) * (2.0 * 3.14159265358979 / nPhi);
            }
        }
        const glm::dvec3 want = glm::dvec3(desc.sunColor) * double(desc.sunIrradiance);
        EXPECT_LT(glm::length(sum - want) / glm::length(want), 5e-3) << "radius " << radius << ": got " << sum.r;
    }
}

TEST(Sky, ValidationNamesTheField) {
    Environment env;
    env.kind = EnvironmentKind::Sky;
    EXPECT_TRUE(validateEnvironment(env));
    auto expectError = [&](const char* word) {
        auto r = validateEnvironment(env);
        ASSERT_FALSE(r) << word;
        EXPECT_NE(r.error().message.find(word), std::string::npos) << r.error().message;
        env = Environment{};
        env.kind = EnvironmentKind::Sky;
    };
    env.sky.sunRadiusDegrees = 0;
    expectError("sun radius");
    env.sky.toSun = glm::vec3(0);
    expectError("sun direction");
    env.sky.zenith.g = std::numeric_limits<float>::quiet_NaN();
    expectError("zenith");
    env.sky.horizonBlendDegrees = -1;
    expectError("horizon blend");
    env.intensity = std::numeric_limits<float>::infinity();
    expectError("intensity");
    env.kind = EnvironmentKind::LatLong;
    expectError("lat-long map");
}

TEST(LatLongLoad, NonFiniteTexelsAreReplacedAndCounted) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    ImageF img(8, 4);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = 0.25f + 0.01f * float(i);
    img.at(1, 0)[0] = nan;
    img.at(2, 1)[1] = inf;
    img.at(3, 2)[2] = -inf;
    img.at(4, 3)[3] = nan; // alpha only: not a radiance texel, not counted; alpha becomes 1
    const auto path = scratch("nonfinite.exr");
    ASSERT_TRUE(writeExr(path, img, ExrPixelType::Float));
    auto loaded = loadLatLongMap(path);
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_EQ(loaded->nonFiniteTexels, 3u);
    const ImageF& map = *loaded->environment.map;
    for (auto [x, y] : {std::pair{1u, 0u}, {2u, 1u}, {3u, 2u}})
        EXPECT_EQ(glm::vec3(map.at(x, y)[0], map.at(x, y)[1], map.at(x, y)[2]), glm::vec3(0.0f)) << x << "," << y;
    EXPECT_EQ(map.at(0, 0)[0], img.at(0, 0)[0]) << "finite texels are kept";
    for (size_t i = 3; i < map.pixels.size(); i += 4)
        EXPECT_EQ(map.pixels[i], 1.0f);
    const std::string note = loaded->note();
    std::printf("%s\n", note.c_str());
    EXPECT_NE(note.find(path.string()), std::string::npos);
    EXPECT_NE(note.find("3 of 32 texels"), std::string::npos) << note;
    // Half files: 70000 is beyond half's range and is stored as +Inf.
    ImageF h(4, 2);
    std::fill(h.pixels.begin(), h.pixels.end(), 0.5f);
    h.at(0, 0)[0] = 70000.0f;
    h.at(3, 1)[2] = -inf;
    const auto halfPath = scratch("nonfinite-half.exr");
    ASSERT_TRUE(writeExr(halfPath, h, ExrPixelType::Half));
    auto loadedHalf = loadLatLongMap(halfPath);
    ASSERT_TRUE(loadedHalf) << loadedHalf.error().message;
    EXPECT_EQ(loadedHalf->nonFiniteTexels, 2u);
    ImageF fine(4, 2);
    ASSERT_TRUE(writeExr(scratch("finite.exr"), fine));
    EXPECT_EQ(loadLatLongMap(scratch("finite.exr"))->note(), "");
}

TEST(LatLongLoad, SizeLimitsNameFileSizeAndLimit) {
    const auto path = scratch("64x32.exr");
    ASSERT_TRUE(writeExr(path, ImageF(64, 32)));
    EXPECT_TRUE(loadLatLongMap(path));
    auto wide = loadLatLongMap(path, LatLongLimits{32, uint64_t(1) << 27});
    ASSERT_FALSE(wide);
    const std::string& w = wide.error().message;
    EXPECT_EQ(wide.error().kind, ErrorKind::BadInput);
    for (const std::string& part : {path.string(), std::string("64x32"), std::string("limit of 32 pixels per side"),
                                    std::string("--limit env-side=N")})
        EXPECT_NE(w.find(part), std::string::npos) << w;
    auto many = loadLatLongMap(path, LatLongLimits{16384, 1024});
    ASSERT_FALSE(many);
    const std::string& m = many.error().message;
    for (const std::string& part : {path.string(), std::string("64x32 (2048 pixels)"), std::string("limit of 1024"),
                                    std::string("--limit env-texels=N")})
        EXPECT_NE(m.find(part), std::string::npos) << m;
    std::printf("%s\n%s\n", w.c_str(), m.c_str());
}

namespace {

// Copies `from` to `to` with the header's data window replaced: a file that claims a huge
// image but holds a tiny one.
void withDataWindow(const fs::path& from, const fs::path& to, int32_t maxX, int32_t maxY) {
    std::ifstream in(from, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key("dataWindow\0box2i\0", 17);
    auto it = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
    ASSERT_NE(it, bytes.end());
    char* box = &*it + key.size() + 4; // after the attribute's size: xMin, yMin, xMax, yMax
    std::memcpy(box + 8, &maxX, 4);
    std::memcpy(box + 12, &maxY, 4);
    std::ofstream(to, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

} // namespace

// A header that claims 16384 x 16384 (4 GiB as float RGBA) or 20000 x 10000 is refused from
// the header alone: quickly, and before the pixels are allocated.
TEST(LatLongLoad, HugeHeaderIsRefusedBeforeAllocation) {
    const auto small = scratch("small.exr");
    ASSERT_TRUE(writeExr(small, ImageF(8, 4)));
    struct Case {
        int32_t maxX, maxY;
        const char* expect;
    };
    for (const Case& c : {Case{16383, 16383, "16384x16384 (268435456 pixels), over the limit of 134217728 pixels"},
                          Case{19999, 9999, "20000x10000, over the limit of 16384 pixels per side"}}) {
        const auto huge = scratch("claims-" + std::to_string(c.maxX + 1) + ".exr");
        withDataWindow(small, huge, c.maxX, c.maxY);
        const auto t0 = std::chrono::steady_clock::now();
        auto r = loadLatLongMap(huge);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        ASSERT_FALSE(r);
        EXPECT_NE(r.error().message.find(huge.string()), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(c.expect), std::string::npos) << r.error().message;
        EXPECT_LT(ms, 100.0);
        std::printf("%.2f ms: %s\n", ms, r.error().message.c_str());
    }
}
