// Issue 6's geometry hard cases: degenerate and sliver triangles, corner normals that are zero
// or cancel, collapsed UVs (so no tangent direction) under a tilted normal map, seen at
// grazing angles, give finite output in every quality, with no sample rejected; scenes with
// non-finite positions are refused with an error naming the mesh.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

Scene hardGeometry() {
    Scene s;
    Mesh m;
    auto corner = [&](glm::vec3 p, glm::vec3 n, glm::vec4 t, glm::vec2 uv) {
        m.positions.push_back(p);
        m.normals.push_back(n);
        m.tangents.push_back(t);
        m.uv0.push_back(uv);
        return uint32_t(m.positions.size() - 1);
    };
    const glm::vec3 up(0, 1, 0);
    const glm::vec4 tx(1, 0, 0, 1);
    auto tri = [&](uint32_t a, uint32_t b, uint32_t c) { m.indices.insert(m.indices.end(), {a, b, c}); };
    // A floor whose corners' normals are zero, and whose UVs all coincide with zero tangents.
    tri(corner({-4, 0, -4}, glm::vec3(0.0f), glm::vec4(0.0f), {0.5f, 0.5f}),
        corner({-4, 0, 4}, glm::vec3(0.0f), glm::vec4(0.0f), {0.5f, 0.5f}),
        corner({4, 0, -4}, glm::vec3(0.0f), glm::vec4(0.0f), {0.5f, 0.5f}));
    tri(corner({4, 0, -4}, up, glm::vec4(0.0f), {0.5f, 0.5f}), corner({-4, 0, 4}, up, glm::vec4(0.0f), {0.5f, 0.5f}),
        corner({4, 0, 4}, up, glm::vec4(0.0f), {0.5f, 0.5f}));
    // A wall whose corner normals cancel: +z, -z, and a tangent frame turned inside out.
    tri(corner({-1, 0, -1}, {0, 0, 1}, tx, {0, 0}), corner({1, 0, -1}, {0, 0, -1}, tx, {1, 0}),
        corner({0, 2, -1}, {0, 0, 1}, -tx, {0.5f, 1}));
    // Zero-area triangles: a repeated corner and three collinear ones; and a sliver.
    tri(corner({0, 0.5f, 0}, up, tx, {0, 0}), corner({0, 0.5f, 0}, up, tx, {1, 0}),
        corner({1, 0.5f, 0}, up, tx, {0, 1}));
    tri(corner({0, 0.6f, 0}, up, tx, {0, 0}), corner({1, 0.6f, 0}, up, tx, {1, 0}),
        corner({2, 0.6f, 0}, up, tx, {0, 1}));
    tri(corner({-2, 0.3f, 1}, up, tx, {0, 0}), corner({2, 0.3f, 1}, up, tx, {1, 0}),
        corner({0, 0.3f + 1e-6f, 1.0f + 1e-6f}, up, tx, {0, 1}));
    s.meshes = {m};
    s.instances = {{0, glm::mat4(1.0f)}};
    // A normal map tilted 80 degrees, so the collapsed frame has something to bend.
    Image img;
    img.width = img.height = 2;
    const uint8_t tilted[4] = {uint8_t(127.5f + 127.5f * std::sin(1.396f)), 128,
                               uint8_t(127.5f + 127.5f * std::cos(1.396f)), 255};
    img.rgba8.resize(16);
    for (size_t i = 0; i < img.rgba8.size(); ++i)
        img.rgba8[i] = tilted[i % 4];
    s.images = {img};
    s.samplers = {Sampler{}};
    Material metal;
    metal.baseColorFactor = glm::vec4(1.0f);
    metal.metallicFactor = 1.0f;
    metal.roughnessFactor = 0.2f;
    metal.normalTexture.image = 0;
    s.materials = {metal};
    Camera c; // grazing: 1 degree above the floor
    c.position = {0.0f, 0.1f, 5.0f};
    c.target = {0.0f, 0.1f - 5.0f * std::tan(0.01745f), 0.0f};
    c.yFov = 0.6f;
    s.cameras = {c};
    s.environment.kind = EnvironmentKind::Uniform;
    s.environment.color = glm::vec3(1.0f);
    Light sun;
    sun.direction = glm::normalize(glm::vec3(0.2f, -1.0f, -0.3f));
    s.lights = {sun};
    return s;
}

class GeometryHardCases : public test::GpuTest {};

} // namespace

TEST_F(GeometryHardCases, EveryQualityStaysFinite) {
    const Scene scene = hardGeometry();
    for (Quality q : {Quality::Raster, Quality::Hybrid, Quality::Reference}) {
        for (NormalStrategy strategy : {NormalStrategy::None, NormalStrategy::Flip, NormalStrategy::Keller,
                                        NormalStrategy::Switch, NormalStrategy::Microfacet}) {
            RenderSettings s;
            s.width = 64;
            s.height = 48;
            s.spp = 4;
            s.quality = q;
            s.normalStrategy = strategy;
            s.maxDepth = 4;
            auto out = test::renderer().render(scene, s);
            ASSERT_TRUE(out) << out.error().message;
            size_t bad = 0;
            double sum = 0.0;
            for (size_t i = 0; i < out->mean.pixels.size(); ++i) {
                bad += !std::isfinite(out->mean.pixels[i]) || out->mean.pixels[i] < 0.0f;
                sum += out->mean.pixels[i];
            }
            std::printf("%s, normal strategy %s: %zu non-finite or negative values, %llu rejected samples, mean %.3f\n",
                        std::string(toString(q)).c_str(), std::string(toString(strategy)).c_str(), bad,
                        static_cast<unsigned long long>(out->paths.rejected), sum / double(out->mean.pixels.size()));
            EXPECT_EQ(bad, 0u);
            EXPECT_EQ(out->paths.rejected, 0u);
            EXPECT_GT(sum, 0.0) << "the image must show something";
        }
    }
}

TEST_F(GeometryHardCases, NonFinitePositionsAreRefused) {
    for (float bad : {NAN, INFINITY, -INFINITY}) {
        Scene scene = hardGeometry();
        scene.meshes[0].name = "floor";
        scene.meshes[0].positions[4].y = bad;
        auto out = test::renderer().render(scene, RenderSettings{});
        ASSERT_FALSE(out);
        EXPECT_NE(out.error().message.find("mesh 'floor': position 4 is not finite"), std::string::npos)
            << out.error().message;
    }
}
