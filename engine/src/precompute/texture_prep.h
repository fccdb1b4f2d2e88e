// CPU side of texture binding: every scene image becomes one layer of a per-size-class
// 2D array texture with a full mip chain. Why: lavapipe has no runtime descriptor arrays
// and no dynamic indexing of sampler arrays, so the shader cannot pick "texture i"; it
// can pick one of a fixed number of arrays (constant bindings) and a layer. Images are
// resampled to power-of-two squares from 128 to 4096 texels (kTextureClassCount classes);
// uv space is [0,1]^2 whatever the size, so stretching changes resolution, not mapping.
// Mips are made here, not by GPU blits: sRGB-encoded images are averaged in linear light
// (an 8-bit sRGB blit would average encoded values), data images as stored, and the
// result is the same bits on every driver.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "penumbra/scene.h"

namespace penumbra::precompute {

constexpr uint32_t kTextureClassCount = 6; // sides 128, 256, ..., 4096
constexpr uint32_t kTextureMinSideLog2 = 7;

// Size class for an image: the power-of-two side covering its larger dimension, clamped.
uint32_t textureClass(uint32_t width, uint32_t height);
constexpr uint32_t classSide(uint32_t c) {
    return 1u << (c + kTextureMinSideLog2);
}
constexpr uint32_t classLevels(uint32_t c) {
    return c + kTextureMinSideLog2 + 1;
} // down to 1x1

// Which images a material reads as sRGB (baseColor, emissive, specularColor).
std::vector<bool> srgbUsage(const Scene& scene);
// Which images some material samples with nearest magnification: they are enlarged to their
// class by replicating texels (exact for nearest sampling), others bilinearly.
std::vector<bool> nearestUsage(const Scene& scene);

// One array: `layers` images of side x side, each with `levels` mips, all mips of a layer
// stored one after another (level 0 first), RGBA8.
struct TextureArrayData {
    uint32_t side = 0;
    uint32_t levels = 0;
    std::vector<std::vector<uint8_t>> layers;
};

struct PreparedTextures {
    std::array<TextureArrayData, kTextureClassCount> arrays;
    std::vector<uint32_t> location; // per scene image: (class << 16) | layer
};

PreparedTextures prepareTextures(const Scene& scene);

// Resampling and mips, exposed for tests. `srgb` selects linear-light filtering.
std::vector<uint8_t> resampleRgba8(const Image& image, uint32_t side, bool srgb, bool nearest = false);
std::vector<uint8_t> halveRgba8(const std::vector<uint8_t>& level, uint32_t side, bool srgb); // side -> side/2
float srgbToLinear(uint8_t v);
uint8_t linearToSrgb(float v);

} // namespace penumbra::precompute
