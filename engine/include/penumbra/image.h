// CPU images exchanged with Penumbra: linear float RGBA (radiance, variance) and 8-bit RGBA
// (display-encoded). Row-major, top row first, 4 interleaved channels per pixel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace penumbra {

template <typename T> struct ImageRgba {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<T> pixels; // width * height * 4

    ImageRgba() = default;
    ImageRgba(uint32_t w, uint32_t h) : width(w), height(h), pixels(size_t(w) * h * 4, T{}) {}

    size_t pixelCount() const { return size_t(width) * height; }
    T* at(uint32_t x, uint32_t y) { return &pixels[(size_t(y) * width + x) * 4]; }
    const T* at(uint32_t x, uint32_t y) const { return &pixels[(size_t(y) * width + x) * 4]; }
    bool sameSize(const ImageRgba& o) const { return width == o.width && height == o.height; }
};

using ImageF = ImageRgba<float>;      // linear values (radiance in scene units, or variances)
using Image8 = ImageRgba<uint8_t>;    // display-encoded values, 0..255
using ImageU32 = ImageRgba<uint32_t>; // integer data (the G-buffer's hit channel)

} // namespace penumbra
