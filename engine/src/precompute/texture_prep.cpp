// Texture preparation: size classes, separable resampling, sRGB-correct mip chains.
#include "precompute/texture_prep.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace penumbra::precompute {

namespace {

// 256-entry decode table: exact IEC 61966-2-1 sRGB to linear.
const std::array<float, 256>& decodeTable() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) {
            const double c = i / 255.0;
            t[i] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
        }
        return t;
    }();
    return table;
}

uint8_t toByte(float v) {
    return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

// Texels as floats in filtering space: linear light for sRGB colour channels, stored value
// otherwise; alpha is always linear.
std::vector<float> toFloat(const uint8_t* p, size_t texels, bool srgb) {
    std::vector<float> f(texels * 4);
    for (size_t i = 0; i < texels * 4; ++i)
        f[i] = (srgb && i % 4 != 3) ? decodeTable()[p[i]] : float(p[i]) / 255.0f;
    return f;
}

std::vector<uint8_t> toBytes(const std::vector<float>& f, bool srgb) {
    std::vector<uint8_t> b(f.size());
    for (size_t i = 0; i < f.size(); ++i)
        b[i] = (srgb && i % 4 != 3) ? linearToSrgb(f[i]) : toByte(f[i]);
    return b;
}

// Resamples one axis: n source texels to m. Magnifying: replication (`nearest`) or linear
// interpolation between texel centres; minifying: a box over each destination texel's footprint. `stride` steps along
// the axis, `lines`/`lineStride` iterate over the other axis.
std::vector<float> resampleAxis(const std::vector<float>& src, uint32_t n, uint32_t m, uint32_t lines, size_t stride,
                                size_t lineStride, size_t dstStride, size_t dstLineStride, bool nearest) {
    std::vector<float> dst(size_t(m) * lines * 4);
    const double scale = double(n) / double(m);
    for (uint32_t l = 0; l < lines; ++l)
        for (uint32_t j = 0; j < m; ++j) {
            float acc[4] = {0, 0, 0, 0};
            double weight = 0;
            auto add = [&](int64_t i, double w) {
                const size_t at = l * lineStride + size_t(std::clamp<int64_t>(i, 0, n - 1)) * stride;
                for (int c = 0; c < 4; ++c)
                    acc[c] += float(w) * src[at * 4 + c];
                weight += w;
            };
            if (scale <= 1.0 && nearest) { // magnify by replication: the texel under the centre
                add(int64_t(std::floor((j + 0.5) * scale)), 1.0);
            } else if (scale <= 1.0) { // magnify: linear between the two nearest texel centres
                const double x = (j + 0.5) * scale - 0.5;
                const int64_t i0 = int64_t(std::floor(x));
                add(i0, 1.0 - (x - double(i0)));
                add(i0 + 1, x - double(i0));
            } else { // minify: box over [j, j+1) * scale
                const double a = j * scale, b = (j + 1) * scale;
                for (int64_t i = int64_t(std::floor(a)); double(i) < b; ++i)
                    add(i, std::min(b, double(i + 1)) - std::max(a, double(i)));
            }
            for (int c = 0; c < 4; ++c)
                dst[(l * dstLineStride + j * dstStride) * 4 + c] = acc[c] / float(weight);
        }
    return dst;
}

} // namespace

float srgbToLinear(uint8_t v) {
    return decodeTable()[v];
}

uint8_t linearToSrgb(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    const float e = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return toByte(e);
}

uint32_t textureClass(uint32_t width, uint32_t height) {
    const uint32_t side = std::bit_ceil(std::max({width, height, 1u}));
    const uint32_t log2 = uint32_t(std::countr_zero(side));
    return std::min(std::max(log2, kTextureMinSideLog2), kTextureMinSideLog2 + kTextureClassCount - 1) -
           kTextureMinSideLog2;
}

std::vector<uint8_t> resampleRgba8(const Image& image, uint32_t side, bool srgb, bool nearest) {
    if (image.width == side && image.height == side) return image.rgba8;
    const std::vector<float> src = toFloat(image.rgba8.data(), size_t(image.width) * image.height, srgb);
    // Rows first (width -> side), then columns (height -> side).
    const std::vector<float> rows =
        resampleAxis(src, image.width, side, image.height, 1, image.width, 1, side, nearest);
    const std::vector<float> both = resampleAxis(rows, image.height, side, side, side, 1, side, 1, nearest);
    return toBytes(both, srgb);
}

std::vector<uint8_t> halveRgba8(const std::vector<uint8_t>& level, uint32_t side, bool srgb) {
    const uint32_t half = std::max(side / 2, 1u);
    const std::vector<float> f = toFloat(level.data(), size_t(side) * side, srgb);
    std::vector<float> out(size_t(half) * half * 4);
    for (uint32_t y = 0; y < half; ++y)
        for (uint32_t x = 0; x < half; ++x)
            for (int c = 0; c < 4; ++c) {
                float s = 0;
                for (uint32_t dy = 0; dy < 2; ++dy)
                    for (uint32_t dx = 0; dx < 2; ++dx)
                        s += f[((std::min(2 * y + dy, side - 1)) * size_t(side) + std::min(2 * x + dx, side - 1)) * 4 +
                               c];
                out[(size_t(y) * half + x) * 4 + c] = 0.25f * s;
            }
    return toBytes(out, srgb);
}

std::vector<bool> srgbUsage(const Scene& scene) {
    std::vector<bool> srgb(scene.images.size(), false);
    for (const Material& m : scene.materials)
        for (const TextureRef* t : {&m.baseColorTexture, &m.emissiveTexture, &m.specularColorTexture})
            if (t->present() && size_t(t->image) < srgb.size()) srgb[size_t(t->image)] = true;
    return srgb;
}

std::vector<bool> nearestUsage(const Scene& scene) {
    std::vector<bool> nearest(scene.images.size(), false);
    for (const Material& m : scene.materials)
        for (const TextureRef* t : m.textureRefs())
            if (t->present() && size_t(t->image) < nearest.size() && t->sampler < scene.samplers.size() &&
                scene.samplers[t->sampler].magFilter == FilterMode::Nearest)
                nearest[size_t(t->image)] = true;
    return nearest;
}

PreparedTextures prepareTextures(const Scene& scene) {
    PreparedTextures p;
    for (uint32_t c = 0; c < kTextureClassCount; ++c) {
        p.arrays[c].side = classSide(c);
        p.arrays[c].levels = classLevels(c);
    }
    const std::vector<bool> srgb = srgbUsage(scene), nearest = nearestUsage(scene);
    for (size_t i = 0; i < scene.images.size(); ++i) {
        const Image& img = scene.images[i];
        const uint32_t c = textureClass(img.width, img.height);
        TextureArrayData& a = p.arrays[c];
        std::vector<uint8_t> level = resampleRgba8(img, a.side, srgb[i], nearest[i]);
        std::vector<uint8_t> all = level;
        for (uint32_t side = a.side; side > 1; side /= 2) {
            level = halveRgba8(level, side, srgb[i]);
            all.insert(all.end(), level.begin(), level.end());
        }
        p.location.push_back(c << 16 | uint32_t(a.layers.size()));
        a.layers.push_back(std::move(all));
    }
    return p;
}

} // namespace penumbra::precompute
