// Texture preparation: size classes, the sRGB curve, and mips averaged in the right space.
#include <gtest/gtest.h>

#include "precompute/texture_prep.h"

using namespace penumbra;
using namespace penumbra::precompute;

namespace {
Image uniformImage(uint32_t w, uint32_t h, uint8_t v, uint8_t a = 255) {
    Image img{"u", w, h, std::vector<uint8_t>(size_t(w) * h * 4, v)};
    for (size_t i = 3; i < img.rgba8.size(); i += 4)
        img.rgba8[i] = a;
    return img;
}
} // namespace

TEST(TexturePrep, SizeClasses) {
    EXPECT_EQ(textureClass(1, 1), 0u) << "small images go to the 128 class";
    EXPECT_EQ(textureClass(128, 128), 0u);
    EXPECT_EQ(textureClass(129, 16), 1u);
    EXPECT_EQ(textureClass(300, 1024), 3u);
    EXPECT_EQ(textureClass(8192, 8192), 5u) << "larger images are downsampled to 4096";
    EXPECT_EQ(classSide(5), 4096u);
    EXPECT_EQ(classLevels(0), 8u) << "128 down to 1";
}

TEST(TexturePrep, ExactSrgbCurve) {
    EXPECT_NEAR(srgbToLinear(188), 0.50289, 1e-5);
    EXPECT_EQ(srgbToLinear(0), 0.0f);
    EXPECT_EQ(srgbToLinear(255), 1.0f);
    for (int i = 0; i < 256; ++i)
        EXPECT_EQ(linearToSrgb(srgbToLinear(uint8_t(i))), i) << "round trip of " << i;
}

TEST(TexturePrep, MipsAverageInLinearLightForSrgbAndAsStoredForData) {
    // A 2x2 checker of 0 and 255 halves to one texel.
    Image checker{"c", 2, 2, {0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255}};
    const auto srgb = halveRgba8(checker.rgba8, 2, true);
    const auto data = halveRgba8(checker.rgba8, 2, false);
    EXPECT_EQ(srgb[0], 188) << "half of the light is sRGB 188, not 128";
    EXPECT_EQ(data[0], 128) << "data (normals, roughness) averages as stored";
    EXPECT_EQ(srgb[3], 255) << "alpha is linear";
}

TEST(TexturePrep, ResampleKeepsUniformValuesAndPreparesEveryLevel) {
    const Image img = uniformImage(100, 37, 77, 200);
    const auto up = resampleRgba8(img, 128, true);
    ASSERT_EQ(up.size(), 128u * 128u * 4u);
    for (size_t i = 0; i < up.size(); ++i)
        ASSERT_EQ(up[i], (i % 4 == 3) ? 200 : 77) << i;
    Scene s;
    s.images = {img, uniformImage(1024, 1024, 5), uniformImage(3, 3, 9)};
    Material m;
    m.baseColorTexture.image = 0;
    s.materials = {m};
    const PreparedTextures p = prepareTextures(s);
    ASSERT_EQ(p.location.size(), 3u);
    EXPECT_EQ(p.location[0], 0u << 16 | 0u);
    EXPECT_EQ(p.location[1], 3u << 16 | 0u);
    EXPECT_EQ(p.location[2], 0u << 16 | 1u) << "second layer of the 128 class";
    size_t bytes128 = 0;
    for (uint32_t side = 128; side >= 1; side /= 2)
        bytes128 += size_t(side) * side * 4;
    EXPECT_EQ(p.arrays[0].layers[0].size(), bytes128) << "all 8 levels";
    EXPECT_EQ(srgbUsage(s), (std::vector<bool>{true, false, false}));
}

TEST(TexturePrep, NearestSampledImagesAreEnlargedByReplication) {
    Image two{"2x2", 2, 2, {10, 10, 10, 255, 200, 200, 200, 255, 50, 50, 50, 255, 90, 90, 90, 255}};
    const auto up = resampleRgba8(two, 128, true, true);
    auto at = [&](uint32_t x, uint32_t y) { return up[(size_t(y) * 128 + x) * 4]; };
    EXPECT_EQ(at(0, 0), 10);
    EXPECT_EQ(at(63, 63), 10) << "a whole quadrant keeps the texel";
    EXPECT_EQ(at(64, 0), 200);
    EXPECT_EQ(at(0, 127), 50);
    EXPECT_EQ(at(127, 127), 90);
    const auto smooth = resampleRgba8(two, 128, true, false);
    EXPECT_GT(smooth[(size_t(63) * 128 + 63) * 4], 10) << "bilinear enlargement blends across the centre";
}
