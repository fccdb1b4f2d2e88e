// Normal mapping end to end, as a metamorphic pair: a plane whose right half mirrors the
// UVs of its left half, against the same plane with plain UVs where the texture itself holds
// the mirrored pattern with tangent-space x negated. MikkTSpace (the glTF loader's tangent
// generator) gives the mirrored half handedness -1; if the raster pass ignored it, or the
// tangent frame were wrong, the two renders would differ on the right half.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "scene/tangents.h"
#include "test_util.h"

using namespace penumbra;

namespace {

constexpr uint32_t kTexW = 64, kTexH = 32, kColumns = 16, kRows = 8;

// Left half (u < 0.5): an asymmetric bump pattern. Right half: the left half mirrored in u,
// with tangent-space x negated, so that it shows the mirror image of the left half's relief.
Image mirroredNormalTexture() {
    Image img{"normals", kTexW, kTexH, std::vector<uint8_t>(size_t(kTexW) * kTexH * 4)};
    auto left = [](uint32_t x, uint32_t y) {
        const float u = (float(x) + 0.5f) / float(kTexW / 2), v = (float(y) + 0.5f) / float(kTexH);
        const glm::vec3 n =
            glm::normalize(glm::vec3(0.7f * std::sin(9.0f * u * u), 0.4f * std::cos(5.0f * v + u), 1.0f));
        return glm::ivec3(glm::round((0.5f * n + 0.5f) * 255.0f));
    };
    for (uint32_t y = 0; y < kTexH; ++y)
        for (uint32_t x = 0; x < kTexW; ++x) {
            glm::ivec3 c = x < kTexW / 2 ? left(x, y) : left(kTexW - 1 - x, y);
            if (x >= kTexW / 2) c.x = 255 - c.x; // x negated: (-x + 1) / 2 = 1 - (x + 1) / 2
            uint8_t* p = &img.rgba8[(size_t(y) * kTexW + x) * 4];
            p[0] = uint8_t(c.x), p[1] = uint8_t(c.y), p[2] = uint8_t(c.z), p[3] = 255;
        }
    return img;
}

// The plane x in [-1, 1], z in [-0.5, 0.5] facing +y; mirroredUv: u runs 0 -> 0.5 -> 0
// across it (the right half mirrors the left), else 0 -> 1.
Scene planeScene(bool mirroredUv) {
    Scene s;
    Mesh m;
    for (uint32_t j = 0; j <= kRows; ++j)
        for (uint32_t i = 0; i <= kColumns; ++i) {
            const float x = -1.0f + 2.0f * float(i) / kColumns, z = -0.5f + float(j) / kRows;
            m.positions.push_back({x, 0.0f, z});
            m.normals.push_back({0.0f, 1.0f, 0.0f});
            const float u = mirroredUv ? 0.5f - 0.5f * std::abs(x) : 0.5f * (x + 1.0f);
            m.uv0.push_back({u, z + 0.5f});
        }
    for (uint32_t j = 0; j < kRows; ++j)
        for (uint32_t i = 0; i < kColumns; ++i) {
            const uint32_t a = j * (kColumns + 1) + i, b = a + 1, c = a + kColumns + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d}); // counter-clockwise from above
        }
    gltf::generateTangents(m, 0);
    s.meshes.push_back(m);
    s.instances.push_back({0, glm::mat4(1.0f)});
    Material mat;
    mat.baseColorFactor = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    mat.roughnessFactor = 0.35f;
    mat.normalTexture.image = 0;
    s.materials.push_back(mat);
    s.images.push_back(mirroredNormalTexture());
    s.samplers = {Sampler{}};
    Camera cam;
    cam.position = {0.0f, 1.6f, 1.2f};
    cam.target = {0.0f, 0.0f, 0.0f};
    cam.yFov = 0.9f;
    s.cameras.push_back(cam);
    Light sun;
    sun.direction = glm::normalize(glm::vec3(0.6f, -1.0f, -0.4f));
    sun.intensity = 2.0f;
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = {0.3f, 0.8f, 0.4f};
    lamp.intensity = 1.5f;
    s.lights = {sun, lamp};
    s.environment.kind = EnvironmentKind::None;
    return s;
}

// The plane's render settings: 128 x 96, 4 jittered samples.
RenderSettings planeSettings() {
    RenderSettings s;
    s.width = 128;
    s.height = 96;
    s.spp = 4;
    return s;
}

} // namespace

class NormalMap : public test::GpuTest {};

TEST_F(NormalMap, MirroredUvsMatchAMirroredTexture) {
    const Scene mirrored = planeScene(true), plain = planeScene(false);
    size_t flipped = 0;
    for (const glm::vec4& t : mirrored.meshes[0].tangents)
        flipped += t.w < 0.0f;
    ASSERT_GT(flipped, 0u) << "the mirrored half must get handedness -1";
    const RenderSettings s = planeSettings();
    auto a = test::renderer().render(mirrored, s);
    auto b = test::renderer().render(plain, s);
    ASSERT_TRUE(a && b);
    // Kept for looking at: test-output/normal_map/{mirrored_uv,mirrored_texture}.png.
    (void)writePng(test::scratchPath("normal_map", "mirrored_uv.png"), a->display);
    (void)writePng(test::scratchPath("normal_map", "mirrored_texture.png"), b->display);
    int worst = 0;
    size_t over = 0, lit = 0;
    for (size_t p = 0; p < a->display.pixelCount(); ++p)
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(int(a->display.pixels[p * 4 + c]) - int(b->display.pixels[p * 4 + c]));
            worst = std::max(worst, d);
            over += d > 5;
            lit += a->display.pixels[p * 4 + c] > 20;
        }
    std::printf("mirrored UVs vs mirrored texture: worst %d levels, %zu channel values over 5\n", worst, over);
    EXPECT_GT(lit, a->display.pixelCount()) << "the plane must be lit for the comparison to mean anything";
    EXPECT_LE(over, a->display.pixelCount() * 3 / 1000) << "the raster golden tolerance: 0.1% of pixels over 5/255";
    // The normal map matters: without it the renders differ from these.
    Scene flat = plain;
    flat.materials[0].normalTexture.image = -1;
    auto f = test::renderer().render(flat, s);
    ASSERT_TRUE(f);
    size_t changed = 0;
    for (size_t p = 0; p < f->display.pixelCount() * 4; ++p)
        changed += std::abs(int(f->display.pixels[p]) - int(b->display.pixels[p])) > 5;
    EXPECT_GT(changed, f->display.pixelCount() / 10);
}

// A normal map that says "no change" renders as no normal map: every texel decoding to the
// tangent-space normal (0, 0, 1), through the whole path (texture, tangent frame, strategy,
// G-buffer), within 1e-4 in linear radiance. In 8 bits glTF's decode 2 t - 1 has no exact
// zero: #8080FF decodes to (1/255, 1/255, 1), a 0.32 degree tilt, so the exact case is the
// map at normalTexture.scale 0; #8080FF at scale 1 is bounded by the tilt it encodes.
TEST_F(NormalMap, FlatNormalMapRendersAsNoNormalMap) {
    Scene none = planeScene(false);
    none.materials[0].normalTexture.image = -1;
    Scene flat = planeScene(false);
    flat.materials[0].normalScale = 0.0f; // any texels: x and y scaled to 0
    Scene rgb8080ff = planeScene(false);
    for (size_t i = 0; i < rgb8080ff.images[0].rgba8.size(); i += 4) {
        uint8_t* p = &rgb8080ff.images[0].rgba8[i];
        p[0] = 128, p[1] = 128, p[2] = 255;
    }
    const RenderSettings s = planeSettings();
    auto a = test::renderer().render(none, s);
    auto b = test::renderer().render(flat, s);
    auto c = test::renderer().render(rgb8080ff, s);
    ASSERT_TRUE(a && b && c);
    double worstFlat = 0, worst8080ff = 0, brightest = 0;
    for (size_t i = 0; i < a->mean.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        worstFlat = std::max(worstFlat, double(std::fabs(a->mean.pixels[i] - b->mean.pixels[i])));
        worst8080ff = std::max(worst8080ff, double(std::fabs(a->mean.pixels[i] - c->mean.pixels[i])));
        brightest = std::max(brightest, double(a->mean.pixels[i]));
    }
    std::printf("flat normal map vs none: worst %.2e; #8080FF vs none: worst %.2e (brightest radiance %.3f)\n",
                worstFlat, worst8080ff, brightest);
    EXPECT_GT(brightest, 0.2) << "the plane must be lit";
    EXPECT_LE(worstFlat, 1e-4);
    // A 0.0055 rad tilt changes a cosine by at most 0.0055: a few tenths of a percent of the
    // brightest radiance, here where the glossy highlight moves.
    EXPECT_LE(worst8080ff, 0.02 * brightest);
}
