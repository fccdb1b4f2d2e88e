// penumbra-image-diff: compares two 8-bit PNGs with the raster golden tolerance (at most
// `--levels` per channel on all but `--fraction` of the pixels) and fails on an image
// without content (a uniform image passes no comparison: a test on a black frame is broken).
//   penumbra-image-diff ACTUAL.png EXPECTED.png [--levels 5] [--fraction 0.001]
//   penumbra-image-diff ACTUAL.png --size WxH    (only the size and the content check)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "image_compare.h"
#include "penumbra/image_io.h"

namespace {

int fail(const std::string& what) {
    std::fprintf(stderr, "penumbra-image-diff: %s\n", what.c_str());
    return 1;
}

// Luminance spread in levels: a frame with content has edges and shading.
double spread(const penumbra::Image8& img) {
    double sum = 0, sum2 = 0;
    for (size_t i = 0; i < img.pixelCount(); ++i) {
        const uint8_t* p = &img.pixels[i * 4];
        const double y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        sum += y, sum2 += y * y;
    }
    const double n = double(std::max<size_t>(img.pixelCount(), 1));
    return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 3)
        return fail("usage: penumbra-image-diff ACTUAL.png (EXPECTED.png | --size WxH) [--levels N] [--fraction F]");
    penumbra::test::GoldenTolerance tol;
    std::string expected, size;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--levels" && i + 1 < argc)
            tol.maxAbs = std::atoi(argv[++i]);
        else if (a == "--fraction" && i + 1 < argc)
            tol.maxFractionOver = std::atof(argv[++i]);
        else if (a == "--size" && i + 1 < argc)
            size = argv[++i];
        else
            expected = a;
    }
    auto actual = penumbra::readPng(argv[1]);
    if (!actual) return fail(actual.error().message);
    const double s = spread(*actual);
    if (s < 2.0)
        return fail(std::string(argv[1]) + " has no content (luminance spread " + std::to_string(s) + " levels)");
    const std::string got = std::to_string(actual->width) + "x" + std::to_string(actual->height);
    if (!size.empty() && got != size) return fail(std::string(argv[1]) + " is " + got + ", expected " + size);
    if (expected.empty()) {
        std::printf("%s: %s, luminance spread %.1f levels\n", argv[1], got.c_str(), s);
        return 0;
    }
    auto want = penumbra::readPng(expected);
    if (!want) return fail(want.error().message);
    if (!actual->sameSize(*want))
        return fail(got + " against " + std::to_string(want->width) + "x" + std::to_string(want->height));
    size_t over = 0, differ = 0;
    int maxDiff = 0;
    for (size_t i = 0; i < actual->pixelCount(); ++i) {
        int d = 0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::abs(int(actual->pixels[i * 4 + c]) - int(want->pixels[i * 4 + c])));
        maxDiff = std::max(maxDiff, d);
        differ += d > 0;
        over += d > tol.maxAbs;
    }
    const double fraction = double(over) / double(actual->pixelCount());
    std::printf("%s vs %s: %zu of %zu pixels differ (max %d levels), %zu beyond %d levels (%.4f%%, allowed %.4f%%)\n",
                argv[1], expected.c_str(), differ, actual->pixelCount(), maxDiff, over, tol.maxAbs, 100.0 * fraction,
                100.0 * tol.maxFractionOver);
    return fraction <= tol.maxFractionOver ? 0 : 1;
}
