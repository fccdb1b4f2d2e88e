// Material textures on the GPU: a quad that fills the view and only emits its texture, so
// the rendered linear radiance is the texel value as the shader decoded it.
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/gltf.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

// Camera at z = 1 looking down -z with a 90 degree field of view: the quad [-1, 1]^2 at
// z = 0 fills a square image exactly. uv (0, 0) is the top-left corner, as in glTF.
Scene screenQuad(const Image& image, const TextureTransform& transform = {}) {
    Scene s;
    Mesh quad;
    quad.name = "quad";
    quad.positions = {{-1, 1, 0}, {1, 1, 0}, {-1, -1, 0}, {1, -1, 0}};
    quad.normals.assign(4, glm::vec3(0, 0, 1));
    quad.uv0 = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    quad.indices = {0, 2, 1, 1, 2, 3};
    s.meshes = {quad};
    s.instances = {{0, glm::mat4(1.0f)}};
    Material m;
    m.baseColorFactor = glm::vec4(0, 0, 0, 1);
    m.emissiveFactor = glm::vec3(1.0f);
    m.emissiveTexture.image = 0;
    m.emissiveTexture.transform = transform;
    s.materials = {m};
    s.images = {image};
    s.samplers = {Sampler{}};
    Camera c;
    c.position = {0, 0, 1};
    c.target = {0, 0, 0};
    c.yFov = 1.5707963f;
    s.cameras = {c};
    s.ambient = {glm::vec3(0.0f), glm::vec3(0.0f)};
    return s;
}

// Left half of the image `left`, right half `right` (sRGB bytes).
Image halves(uint32_t side, uint8_t left, uint8_t right, uint8_t leftAlpha = 255) {
    Image img{"halves", side, side, std::vector<uint8_t>(size_t(side) * side * 4)};
    for (uint32_t y = 0; y < side; ++y)
        for (uint32_t x = 0; x < side; ++x) {
            uint8_t* p = &img.rgba8[(size_t(y) * side + x) * 4];
            const bool l = x < side / 2;
            p[0] = p[1] = p[2] = l ? left : right;
            p[3] = l ? leftAlpha : 255;
        }
    return img;
}

double srgbDecode(int v) {
    const double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

RenderOutput render(const Scene& s, uint32_t size = 64) {
    RenderSettings settings;
    settings.width = settings.height = size;
    settings.encoding = OutputEncoding::Linear;
    auto out = test::renderer().render(s, settings);
    EXPECT_TRUE(out) << out.error().message;
    return out ? std::move(*out) : RenderOutput{};
}

class Textures : public test::GpuTest {};

} // namespace

TEST_F(Textures, SrgbTexelIsDecodedExactlyOnce) {
    const RenderOutput out = render(screenQuad(halves(128, 188, 188)));
    const double expected = srgbDecode(188); // 0.50289
    double worst = 0;
    for (size_t p = 0; p < out.mean.pixelCount(); ++p)
        worst = std::max(worst, std::fabs(out.mean.pixels[p * 4] - expected));
    std::printf("sRGB 188 reads back as %.5f (expected %.5f), worst error %.2e\n", out.mean.pixels[0], expected, worst);
    EXPECT_LT(worst, 2e-3) << "decoded twice would give 0.216, never decoded 0.737";
}

TEST_F(Textures, TransformOffsetAndRepeat) {
    TextureTransform shift;
    shift.offset = {0.5f, 0.0f}; // uv' = uv + (0.5, 0): the right half of the image appears on the left
    const RenderOutput out = render(screenQuad(halves(128, 50, 200), shift));
    const float left = out.mean.at(8, 32)[0], right = out.mean.at(56, 32)[0];
    std::printf("left %.4f right %.4f\n", left, right);
    EXPECT_NEAR(left, srgbDecode(200), 2e-3);
    EXPECT_NEAR(right, srgbDecode(50), 2e-3) << "repeat wraps u past 1 back to the left half";
}

TEST_F(Textures, AlphaMaskCutsOut) {
    Scene s = screenQuad(halves(128, 255, 255, 0));
    s.materials[0].baseColorTexture.image = 0;
    s.materials[0].baseColorFactor = glm::vec4(0, 0, 0, 1);
    s.materials[0].alphaMode = AlphaMode::Mask;
    s.materials[0].specularFactor = 0.0f; // black Lambert: reflects none of the environment's light
    s.environment.kind = EnvironmentKind::Uniform;
    s.environment.color = glm::vec3(0.25f);
    const RenderOutput out = render(s);
    EXPECT_NEAR(out.mean.at(8, 32)[0], 0.25f, 1e-6f) << "alpha 0 < cutoff: the background shows";
    EXPECT_NEAR(out.mean.at(56, 32)[0], 1.0f, 2e-3f) << "alpha 1: the emissive quad";
}

// The same path through the glTF loader: file -> Scene -> textures -> shader -> radiance.
TEST_F(Textures, GltfEmissiveQuadThroughTheLoader) {
    auto scene = loadGltf(PENUMBRA_TEST_DATA_DIR "/gltf/emissive_quad.gltf");
    ASSERT_TRUE(scene) << scene.error().message;
    ASSERT_EQ(scene->cameras.size(), 1u);
    ASSERT_EQ(scene->lights.size(), 1u);
    EXPECT_NEAR(scene->lights[0].direction.y, -0.7071068f, 1e-5f) << "tilted 45 degrees down";
    scene->environment = Environment{};
    scene->ambient = {glm::vec3(0.0f), glm::vec3(0.0f)};
    const RenderOutput out = render(*scene);
    struct Probe {
        uint32_t x, y;
        glm::vec3 expected;
    };
    const Probe probes[] = {{16, 16, glm::vec3(float(srgbDecode(188)))},
                            {48, 16, {1.0f, 0.0f, 0.0f}},
                            {16, 48, {0.0f, float(srgbDecode(128)), 0.0f}},
                            {48, 48, {0.0f, 0.0f, float(srgbDecode(64))}}};
    for (const Probe& p : probes)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(out.mean.at(p.x, p.y)[c], p.expected[c], 2e-3f)
                << "pixel " << p.x << "," << p.y << " channel " << c;
}

// Data textures are never decoded: a normal map and a metallic-roughness texture of known
// texels, read back through the G-buffer's debug views (data, shown as they are).
TEST_F(Textures, NormalAndMetallicRoughnessTexturesAreNeverDecoded) {
    Image texel{"data", 128, 128, {}};
    for (size_t i = 0; i < size_t(128) * 128; ++i)
        texel.rgba8.insert(texel.rgba8.end(), {200, 100, 180, 255});
    Scene s = screenQuad(texel);
    Material& m = s.materials[0];
    m.emissiveTexture = {};
    m.normalTexture.image = 0;
    m.metallicRoughnessTexture.image = 0;
    m.metallicFactor = m.roughnessFactor = 1.0f; // the texture alone
    RenderSettings settings;
    settings.width = settings.height = 32;
    settings.normalStrategy = NormalStrategy::None;
    auto view = [&](DebugView v) {
        settings.debugView = v;
        auto out = test::renderer().render(s, settings);
        EXPECT_TRUE(out) << out.error().message;
        return out ? out->display : Image8{};
    };
    // Tangent frame: the quad's default tangent +x, bitangent +y, normal +z.
    const glm::vec3 ts = glm::normalize(glm::vec3(200, 100, 180) / 255.0f * 2.0f - 1.0f);
    const Image8 normal = view(DebugView::ShadingNormal), rough = view(DebugView::Roughness),
                 metal = view(DebugView::Metallic);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(normal.at(16, 16)[c], 255.0f * (0.5f * ts[c] + 0.5f), 1.0f)
            << "channel " << c << " (an sRGB decode would give " << 255.0f * (0.5f * 0.156f + 0.5f) << " for x)";
    EXPECT_NEAR(rough.at(16, 16)[0], 100, 1) << "roughness is green, as stored (decoded it would be 32)";
    EXPECT_NEAR(metal.at(16, 16)[0], 180, 1) << "metallic is blue, as stored (decoded it would be 116)";
}
