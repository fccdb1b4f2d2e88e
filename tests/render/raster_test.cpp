// The raster stage end to end: the G-buffer's hit rebuilds the point each view ray meets,
// every G-buffer channel as a debug view against its golden, and goldens for the skybox, the
// normal-mapped plane, and a row of the lecture's metals (docs/techniques.md, section 5.8) under
// one light and under the sky.
// Every golden is also checked for content, so a black or flat image cannot pass.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "gpu_test.h"
#include "image_compare.h"
#include "penumbra/environment.h"
#include "penumbra/gltf.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "scene/world_triangles.h"
#include "shared/gbuffer.h"
#include "test_util.h"

using namespace penumbra;

namespace {

constexpr uint32_t kSize = 128;

RenderSettings small(DebugView view = DebugView::None) {
    RenderSettings s;
    s.width = s.height = kSize;
    s.debugView = view;
    return s;
}

size_t distinctColours(const Image8& img) {
    std::set<uint32_t> colours;
    for (size_t p = 0; p < img.pixelCount(); ++p) {
        const uint8_t* px = &img.pixels[p * 4];
        colours.insert(uint32_t(px[0]) << 16 | uint32_t(px[1]) << 8 | px[2]);
    }
    return colours.size();
}

float bitsToFloat(uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

// The world-space view ray direction through the centre of pixel (x, y), row 0 at the top,
// as the renderer's projection makes it.
glm::vec3 viewRay(const Camera& c, uint32_t x, uint32_t y, uint32_t w, uint32_t h) {
    glm::mat4 proj = glm::perspectiveRH_ZO(c.yFov, float(w) / float(h), c.zNear, c.zFar);
    proj[1][1] *= -1.0f;
    const glm::mat4 clipFromView = proj * glm::lookAtRH(glm::vec3(0.0f), c.target - c.position, c.up);
    const glm::vec2 ndc = (glm::vec2(float(x), float(y)) + 0.5f) / glm::vec2(float(w), float(h)) * 2.0f - 1.0f;
    const glm::vec4 far = glm::inverse(clipFromView) * glm::vec4(ndc, 1.0f, 1.0f);
    return glm::normalize(glm::vec3(far) / far.w);
}

// A UV sphere with normals, UVs and tangents, radius 1 at the origin.
Mesh sphere(uint32_t material, uint32_t rings = 24, uint32_t segments = 48) {
    constexpr float kPi = 3.14159265358979f;
    Mesh m;
    m.material = material;
    for (uint32_t r = 0; r <= rings; ++r)
        for (uint32_t s = 0; s <= segments; ++s) {
            const float phi = kPi * float(r) / float(rings), theta = 2.0f * kPi * float(s) / float(segments);
            const glm::vec3 n(std::sin(phi) * std::sin(theta), std::cos(phi), std::sin(phi) * std::cos(theta));
            m.positions.push_back(n);
            m.normals.push_back(n);
            m.uv0.push_back({float(s) / float(segments), float(r) / float(rings)});
            m.tangents.push_back({std::cos(theta), 0.0f, -std::sin(theta), 1.0f});
        }
    for (uint32_t r = 0; r < rings; ++r)
        for (uint32_t s = 0; s < segments; ++s) {
            const uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return m;
}

// The lecture's five metals (docs/techniques.md, section 5.8) in a row, seen from the front.
Scene metalRow(bool underSky) {
    const glm::vec3 ks[] = {{0.56f, 0.57f, 0.58f},
                            {0.95f, 0.64f, 0.54f},
                            {1.00f, 0.71f, 0.29f},
                            {0.91f, 0.92f, 0.92f},
                            {0.95f, 0.93f, 0.88f}};
    Scene s;
    for (int i = 0; i < 5; ++i) {
        Material m;
        m.baseColorFactor = glm::vec4(ks[i], 1.0f);
        m.metallicFactor = 1.0f;
        m.roughnessFactor = 0.3f;
        s.materials.push_back(m);
        s.meshes.push_back(sphere(uint32_t(i)));
        glm::mat4 t(0.45f);
        t[3] = glm::vec4(-2.0f + float(i), 0.0f, 0.0f, 1.0f);
        s.instances.push_back({uint32_t(i), t});
    }
    Camera c;
    c.position = {0.0f, 0.4f, 4.2f};
    c.target = {0.0f, 0.0f, 0.0f};
    c.yFov = 0.5f;
    s.cameras = {c};
    if (underSky) {
        s.environment.kind = EnvironmentKind::Sky;
        s.environment.sky.toSun = glm::normalize(glm::vec3(-0.4f, 0.7f, 0.6f));
    } else {
        Light lamp;
        lamp.type = LightType::Point;
        lamp.position = {1.5f, 2.5f, 3.0f};
        lamp.intensity = 30.0f;
        s.lights = {lamp};
        s.ambient = {glm::vec3(0.12f), glm::vec3(0.04f)}; // dim, so the spheres' outlines read
    }
    return s;
}

class Raster : public test::GpuTest {
protected:
    // Renders, writes the PNG for looking at, checks it has content and matches its golden.
    void expectGolden(const std::string& name, const Scene& scene, const RenderSettings& s, size_t minColours) {
        auto out = test::renderer().render(scene, s);
        ASSERT_TRUE(out) << out.error().message;
        (void)writePng(test::scratchPath("raster", name + ".png"), out->display);
        const size_t colours = distinctColours(out->display);
        std::printf("%s: %zu distinct colours\n", name.c_str(), colours);
        EXPECT_GE(colours, minColours) << name << " must show something";
        EXPECT_TRUE(test::matchesGolden(name, out->display));
    }
};

} // namespace

TEST_F(Raster, HitRebuildsThePointTheViewRayMeets) {
    const Scene scene = makeDemoScene();
    RenderSettings s = small();
    s.readBackGBuffer = true;
    auto out = test::renderer().render(scene, s);
    ASSERT_TRUE(out) << out.error().message;
    const WorldTriangles world = flattenTriangles(scene);
    // Each world triangle's material, in the same order.
    std::vector<uint32_t> material;
    for (const Instance& inst : scene.instances)
        material.insert(material.end(), scene.meshes[inst.mesh].indices.size() / 3, scene.meshes[inst.mesh].material);
    const Camera& cam = scene.cameras[0];
    size_t hits = 0, misses = 0, outside = 0;
    double worstOffRay = 0, worstOutside = 0, worstNormal = 0;
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            const uint32_t* hit = out->gbuffer.hit.at(x, y);
            const uint32_t* surface = out->gbuffer.surface.at(x, y);
            if (hit[0] == gpu::kGBufferNoHit) {
                EXPECT_EQ(surface[3], gpu::kGBufferNoHit);
                ++misses;
                continue;
            }
            ++hits;
            ASSERT_LT(hit[0], material.size());
            EXPECT_EQ(surface[3], material[hit[0]]) << "material id at " << x << "," << y;
            const glm::vec3 v0 = world.positions[world.indices[3 * hit[0]]];
            const glm::vec3 v1 = world.positions[world.indices[3 * hit[0] + 1]];
            const glm::vec3 v2 = world.positions[world.indices[3 * hit[0] + 2]];
            const float b1 = bitsToFloat(hit[1]), b2 = bitsToFloat(hit[2]);
            const glm::vec3 onTriangle = v0 + b1 * (v1 - v0) + b2 * (v2 - v0);
            const float distance = bitsToFloat(surface[0]);
            const glm::vec3 onRay = cam.position + distance * viewRay(cam, x, y, kSize, kSize);
            worstOffRay = std::max(worstOffRay, double(glm::length(onTriangle - onRay)) / distance);
            const double beyond = std::max({double(-b1), double(-b2), double(b1 + b2 - 1.0f)});
            worstOutside = std::max(worstOutside, beyond);
            outside += beyond > 1e-4;
            // The geometric normal is the triangle's, on the camera's side.
            glm::vec3 face = glm::normalize(glm::cross(v1 - v0, v2 - v0));
            if (glm::dot(face, cam.position - onTriangle) < 0.0f) face = -face;
            glm::vec2 oct;
            uint32_t packed = hit[3];
            oct.x = float(int16_t(packed & 0xFFFF)) / 32767.0f;
            oct.y = float(int16_t(packed >> 16)) / 32767.0f;
            worstNormal = std::max(worstNormal, double(glm::length(gpu::octDecode(oct) - face)));
        }
    std::printf("%zu hits, %zu misses; worst distance between the barycentric point and the view ray's point "
                "%.3g of the distance; %zu hits outside their triangle by more than 1e-4 (worst %.3g, on sub-pixel "
                "slivers); worst geometric normal error %.3g\n",
                hits, misses, worstOffRay, outside, worstOutside, worstNormal);
    EXPECT_GT(hits, size_t(kSize * kSize / 2));
    EXPECT_GT(misses, size_t(kSize * kSize / 10)) << "the sky must show";
    EXPECT_LT(worstOffRay, 5e-5);   // the rasteriser's interpolation, against float rounding
    EXPECT_LT(outside, hits / 100); // sub-pixel snapping, on slivers only
    EXPECT_LT(worstNormal, 2e-4);   // 16-bit octahedral
}

TEST_F(Raster, DebugViewsMatchGoldens) {
    const Scene scene = makeDemoScene();
    // The fewest distinct colours each view must show (the demo has 13 materials, a checker
    // ground, a normal-mapped ground and smooth spheres).
    const struct {
        DebugView view;
        size_t minColours;
    } views[] = {{DebugView::Depth, 60},         {DebugView::ShadingNormal, 500}, {DebugView::GeometricNormal, 300},
                 {DebugView::BaseColor, 8},      {DebugView::Metallic, 2},        {DebugView::Roughness, 4},
                 {DebugView::Specular, 2},       {DebugView::MaterialId, 10},     {DebugView::TriangleId, 2000},
                 {DebugView::Barycentrics, 2000}};
    for (const auto& v : views) {
        SCOPED_TRACE(std::string(toString(v.view)));
        expectGolden("gbuffer_" + std::string(toString(v.view)) + "_128", scene, small(v.view), v.minColours);
    }
}

TEST_F(Raster, EmissionViewMatchesGolden) {
    // The demo emits nothing: the emission view looks at a textured emitter instead.
    auto scene = loadGltf(PENUMBRA_TEST_DATA_DIR "/gltf/emissive_quad.gltf");
    ASSERT_TRUE(scene) << scene.error().message;
    expectGolden("gbuffer_emission_128", *scene, small(DebugView::Emission), 4);
}

TEST_F(Raster, DataViewsShowTheirValuesUnencoded) {
    // Roughness 0.55 shows as 0.55 x 255 = 140 on every encoding: no sRGB curve, no exposure.
    const Scene scene = makeDemoScene();
    for (OutputEncoding e : {OutputEncoding::SrgbFramebuffer, OutputEncoding::Pow22, OutputEncoding::Linear}) {
        RenderSettings s = small(DebugView::Roughness);
        s.encoding = e;
        s.exposure = 3.0f;
        s.readBackGBuffer = true;
        auto out = test::renderer().render(scene, s);
        ASSERT_TRUE(out) << out.error().message;
        std::set<int> rough;
        for (size_t p = 0; p < out->display.pixelCount(); ++p)
            if (out->gbuffer.hit.pixels[p * 4] != gpu::kGBufferNoHit) rough.insert(out->display.pixels[p * 4]);
        EXPECT_TRUE(rough.count(int(std::lround(0.55 * 255)))) << toString(e);
        EXPECT_TRUE(rough.count(int(std::lround(0.15 * 255)))) << toString(e);
    }
}

TEST_F(Raster, SkyboxMatchesGolden) {
    auto load = loadLatLongMap(PENUMBRA_TEST_DATA_DIR "/env/OrientationLatLong.exr");
    ASSERT_TRUE(load) << load.error().message;
    Scene s;
    Mesh behind; // the only geometry: a triangle behind the camera
    behind.positions = {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}};
    behind.normals.assign(3, glm::vec3(0, 0, 1));
    behind.indices = {0, 1, 2};
    s.meshes = {behind};
    s.instances = {{0, glm::mat4(1.0f)}};
    s.materials = {Material{}};
    Camera c;
    c.position = {0, 0, 0};
    c.target = {-1, 0.3f, -1};
    c.yFov = 1.4f;
    s.cameras = {c};
    s.environment = load->environment;
    expectGolden("skybox_orientation_128", s, small(), 500);
}

TEST_F(Raster, NormalMappedPlaneMatchesGolden) {
    // The demo's tiled ground alone (its last instance), from above, lit from the side so the
    // bevels of its normal map show.
    Scene ground = makeDemoScene();
    ground.instances = {ground.instances.back()};
    ground.cameras[0].position = {0.3f, 3.0f, 2.0f};
    ground.cameras[0].target = {0.3f, 0.0f, 0.5f};
    ground.cameras[0].yFov = 0.9f;
    ground.lights[0].direction = glm::normalize(glm::vec3(-1.0f, -0.6f, -0.3f));
    expectGolden("normal_mapped_ground_128", ground, small(), 300);
}

// A row: 192 x 64 pixels, the size of a 128 x 128 golden give or take.
RenderSettings row() {
    RenderSettings s;
    s.width = 192;
    s.height = 64;
    return s;
}

TEST_F(Raster, MetalsUnderOneLightMatchGolden) {
    expectGolden("metals_point_light_192x64", metalRow(false), row(), 300);
}

TEST_F(Raster, MetalsUnderTheSkyMatchGolden) {
    expectGolden("metals_sky_192x64", metalRow(true), row(), 300);
}
