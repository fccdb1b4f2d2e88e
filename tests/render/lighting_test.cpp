// Punctual lights in glTF's units (KHR_lights_punctual): a Lambert floor (specular weight 0)
// seen from straight above, each light type alone, no ambient and no environment. The pixel
// under the light must show L = (albedo / pi) E with E = I / d^2 (point, spot inside its
// inner cone), 0 outside a spot's outer cone or beyond a light's range, and E lux for a
// directional light, whatever the BRDF model. Then the environment as a light: a uniform
// environment (the white furnace) and a sky whose sun a directional light stands for.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"
#include "shared/brdf.h"

using namespace penumbra;

namespace {

constexpr float kPi = 3.14159265f;
constexpr float kAlbedo = 0.5f;
constexpr float kHeight = 2.0f; // the light's height above the floor
constexpr uint32_t kSize = 33;  // odd: the centre pixel's centre is the point below the camera

Scene floorScene(const Light& light) {
    Scene s;
    Mesh m;
    m.positions = {{-20, 0, -20}, {20, 0, -20}, {20, 0, 20}, {-20, 0, 20}};
    m.normals.assign(4, glm::vec3(0, 1, 0));
    m.indices = {0, 2, 1, 0, 3, 2};
    s.meshes.push_back(m);
    s.instances.push_back({0, glm::mat4(1.0f)});
    Material lambert;
    lambert.baseColorFactor = glm::vec4(kAlbedo, kAlbedo, kAlbedo, 1.0f);
    lambert.metallicFactor = 0.0f;
    lambert.roughnessFactor = 1.0f;
    lambert.specularFactor = 0.0f; // pure Lambert
    s.materials.push_back(lambert);
    Camera c;
    c.position = {0, 3, 0};
    c.target = {0, 0, 0};
    c.up = {0, 0, -1};
    c.yFov = 1.2f;
    s.cameras.push_back(c);
    s.lights.push_back(light);
    s.ambient = {glm::vec3(0.0f), glm::vec3(0.0f)};
    s.environment.kind = EnvironmentKind::None;
    return s;
}

// Linear radiance (red) at pixel (x, y).
float radianceAt(const Scene& scene, uint32_t x, uint32_t y, BrdfModel model = BrdfModel::Ggx) {
    RenderSettings s;
    s.width = s.height = kSize;
    s.spp = 1;
    s.brdf = model;
    auto out = test::renderer().render(scene, s);
    EXPECT_TRUE(out) << out.error().message;
    return out ? out->mean.pixels[(size_t(y) * kSize + x) * 4] : -1.0f;
}

Light pointAbove(float intensity) {
    Light l;
    l.type = LightType::Point;
    l.position = {0, kHeight, 0};
    l.intensity = intensity;
    return l;
}

} // namespace

class Lighting : public test::GpuTest {};

TEST_F(Lighting, PointLightFallsOffWithTheSquareOfDistance) {
    const float expected = kAlbedo / kPi * 40.0f / (kHeight * kHeight);
    for (BrdfModel model : {BrdfModel::Ggx, BrdfModel::BlinnPhong}) {
        const float got = radianceAt(floorScene(pointAbove(40.0f)), kSize / 2, kSize / 2, model);
        std::printf("point light, model %d: %.6f, expected %.6f\n", int(model), got, expected);
        EXPECT_NEAR(got, expected, 1e-4f * expected);
    }
    // 8 m from the light, a pixel near the edge gets cos / d^2 of it: less, but not nothing.
    const float edge = radianceAt(floorScene(pointAbove(40.0f)), 0, kSize / 2);
    EXPECT_GT(edge, 0.0f);
    EXPECT_LT(edge, 0.5f * expected);
}

TEST_F(Lighting, RangeWindowsALightToZero) {
    Light l = pointAbove(40.0f);
    l.range = 1.5f; // shorter than the height: nothing reaches the floor
    EXPECT_EQ(radianceAt(floorScene(l), kSize / 2, kSize / 2), 0.0f);
    l.range = 200.0f; // (1 - (d / range)^4)^2 of 1 - 2e-8: as good as no window
    const float expected = kAlbedo / kPi * 40.0f / (kHeight * kHeight);
    EXPECT_NEAR(radianceAt(floorScene(l), kSize / 2, kSize / 2), expected, 1e-4f * expected);
}

TEST_F(Lighting, SpotLightConesCutOff) {
    Light l = pointAbove(40.0f);
    l.type = LightType::Spot;
    l.direction = {0, -1, 0};
    l.innerConeAngle = 0.1f;
    l.outerConeAngle = 0.2f; // tan(0.2) x 2 m = 0.41 m around the centre
    const Scene scene = floorScene(l);
    const float expected = kAlbedo / kPi * 40.0f / (kHeight * kHeight);
    EXPECT_NEAR(radianceAt(scene, kSize / 2, kSize / 2), expected, 1e-4f * expected) << "inside the inner cone";
    EXPECT_EQ(radianceAt(scene, kSize / 2 + 6, kSize / 2), 0.0f) << "about 1.4 m out: beyond the outer cone";
}

// Light adds up: a floor under lights of every kind at once shows the sum of what each shows
// alone, for a few lights (the deferred pass's loop has their count as a constant and code
// for their kinds only) and for more than gpu::kLightCountMaxConstant (the count read at run
// time). Sums of floats in another order: equal within a few ulps, not to the bit.
TEST_F(Lighting, LightsOfEveryKindAddUpWithFewAndManyLights) {
    std::vector<Light> lights;
    for (int i = 0; i < 10; ++i) {
        Light l = pointAbove(10.0f + float(i));
        l.position.x = float(i % 5) - 2.0f;
        l.position.z = float(i / 5) - 0.5f;
        if (i % 3 == 1) {
            l.type = LightType::Spot;
            l.direction = glm::normalize(glm::vec3(0.1f * float(i), -1.0f, 0.0f));
            l.innerConeAngle = 0.3f;
            l.outerConeAngle = 0.6f;
        } else if (i % 3 == 2) {
            l.type = LightType::Directional;
            l.direction = glm::normalize(glm::vec3(0.2f, -1.0f, 0.1f * float(i)));
            l.intensity = 0.5f;
        } else {
            l.range = i == 3 ? 3.0f : 0.0f;
        }
        lights.push_back(l);
    }
    RenderSettings s;
    s.width = s.height = kSize;
    s.spp = 1;
    auto render = [&](std::span<const Light> some) {
        Scene scene = floorScene(some.front());
        scene.lights.assign(some.begin(), some.end());
        auto out = test::renderer().render(scene, s);
        EXPECT_TRUE(out) << out.error().message;
        return out ? out->mean.pixels : std::vector<float>{};
    };
    for (size_t count : {size_t(3), lights.size()}) {
        const std::vector<float> all = render(std::span<const Light>(lights).first(count));
        std::vector<float> sum(all.size(), 0.0f);
        for (size_t i = 0; i < count; ++i) {
            const std::vector<float> one = render(std::span<const Light>(lights).subspan(i, 1));
            ASSERT_EQ(one.size(), sum.size());
            for (size_t k = 0; k < sum.size(); ++k)
                sum[k] += one[k];
        }
        float worst = 0.0f, largest = 0.0f;
        for (size_t k = 0; k < sum.size(); k += 4) { // red, green, blue; alpha counts samples
            for (size_t c = 0; c < 3; ++c) {
                worst = std::max(worst, std::abs(all[k + c] - sum[k + c]) / std::max(sum[k + c], 1e-6f));
                largest = std::max(largest, sum[k + c]);
            }
        }
        std::printf("%zu lights: largest radiance %.4f, worst relative difference from the sum %.2e\n", count, largest,
                    worst);
        EXPECT_GT(largest, 0.1f);
        EXPECT_LT(worst, 1e-5f) << count << " lights";
    }
}

TEST_F(Lighting, DirectionalLightIsLux) {
    Light l;
    l.type = LightType::Directional;
    l.direction = {0, -1, 0};
    l.intensity = 3.0f;
    l.color = {1.0f, 0.5f, 0.25f};
    const float expected = kAlbedo / kPi * 3.0f;
    EXPECT_NEAR(radianceAt(floorScene(l), kSize / 2, kSize / 2), expected, 1e-4f * expected);
    // The same light at 60 degrees from the normal gives half: E cos(theta).
    l.direction = glm::normalize(glm::vec3(std::sqrt(3.0f), -1.0f, 0.0f));
    EXPECT_NEAR(radianceAt(floorScene(l), 3, 30), 0.5f * expected, 1e-4f * expected);
}

namespace {

Scene furnace(float albedo, float metallic, float roughness, float specularWeight) {
    Light none;
    none.intensity = 0.0f;
    Scene s = floorScene(none);
    s.lights.clear();
    s.environment.kind = EnvironmentKind::Uniform;
    s.environment.color = glm::vec3(1.0f);
    Material& m = s.materials[0];
    m.baseColorFactor = glm::vec4(albedo, albedo, albedo, 1.0f);
    m.metallicFactor = metallic;
    m.roughnessFactor = roughness;
    m.specularFactor = specularWeight;
    return s;
}

// Directional albedo of a white GGX metal seen head-on, integrated on the CPU (shared/brdf.h).
double headOnAlbedo(float roughness) {
    const gpu::BrdfSurface s{glm::vec3(1.0f), 1.0f, glm::vec3(1.0f), roughness, 1.0f, gpu::kBrdfGgx};
    double sum = 0.0;
    const int nu = 2048, np = 64;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < np; ++j) {
            const float u = (float(i) + 0.5f) / nu, phi = 6.2831853f * (float(j) + 0.5f) / np,
                        st = std::sqrt(1 - u * u);
            const glm::vec3 l(st * std::cos(phi), st * std::sin(phi), u);
            sum += double(gpu::materialBrdf(s, {0, 0, 1}, {0, 0, 1}, l).x) * u;
        }
    return sum * 6.2831853 / (double(nu) * np);
}

} // namespace

TEST_F(Lighting, WhiteFurnaceLambertReflectsItsAlbedo) {
    // A uniform environment of radiance 1: irradiance pi from every side, so a Lambert
    // surface shows its albedo. The 9 irradiance coefficients hold a constant exactly.
    const float got = radianceAt(furnace(0.5f, 0.0f, 1.0f, 0.0f), kSize / 2, kSize / 2);
    std::printf("white furnace, Lambert albedo 0.5: %.5f\n", got);
    EXPECT_NEAR(got, 0.5f, 2e-3f);
}

TEST_F(Lighting, WhiteFurnaceMetalShowsItsLobesAlbedo) {
    // A white metal in the furnace reflects the lobe's directional albedo: the split sum's
    // table (importance-sampled) against a grid integral of the same BRDF on the CPU.
    for (float roughness : {0.2f, 0.5f, 0.8f}) {
        const float got = radianceAt(furnace(1.0f, 1.0f, roughness, 1.0f), kSize / 2, kSize / 2);
        const double want = headOnAlbedo(roughness);
        std::printf("white furnace, metal roughness %.1f: %.4f, CPU albedo %.4f\n", roughness, got, want);
        EXPECT_NEAR(got, want, 0.01 * want) << "roughness " << roughness;
    }
}

TEST_F(Lighting, ASunThatIsALightIsNotCountedTwice) {
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
    sun.intensity = 3.0f;
    Scene s = floorScene(sun);
    s.environment.kind = EnvironmentKind::Sky;
    s.environment.sky.toSun = -sun.direction;
    s.environment.sky.sunIrradiance = 3.0f;
    s.environment.sky.sunColor = glm::vec3(1.0f);
    s.environment.sky.sunRadiusDegrees = 2.0f;
    s.environment.sky.sunIsLight = true;
    const float once = radianceAt(s, kSize / 2, kSize / 2);
    s.environment.sky.sunIsLight = false; // the sky's disc lights the floor as well
    const float twice = radianceAt(s, kSize / 2, kSize / 2);
    const float sunAlone = kAlbedo / kPi * 3.0f * -sun.direction.y;
    std::printf("floor under a sky and its sun: %.4f with the disc left out, %.4f with it (the sun alone %.4f)\n", once,
                twice, sunAlone);
    // The disc seen through 9 coefficients is a blurred sun, but its irradiance on a surface
    // facing it is close to the light's.
    EXPECT_NEAR(twice - once, sunAlone, 0.1f * sunAlone);
}
