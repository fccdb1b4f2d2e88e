// Image files and image metrics.
// PNG: 8-bit RGBA, display-encoded values, as they are. EXR: linear float data (half or
// float channels), RGBA. Radiance HDR (RGBE, read only): linear float RGB. Writes are atomic: the data goes to a
// temporary file in the same folder that is renamed over the target only when complete, so a failure never leaves a
// half-written file. Reads bound their memory (size limits below) and report a damaged
// file as an error naming it, never by crashing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "penumbra/error.h"
#include "penumbra/image.h"

namespace penumbra {

constexpr uint32_t kMaxImageDimension = 16384;          // per side, for every image read
constexpr uint64_t kMaxImagePixels = uint64_t(1) << 26; // 64 Mpixel: at most 1 GiB as float RGBA

Result<void> writePng(const std::filesystem::path& path, const Image8& image);
Result<Image8> readPng(const std::filesystem::path& path);

// The channel type writeExr stores: 16-bit half or 32-bit float.
enum class ExrPixelType { Half, Float };
Result<void> writeExr(const std::filesystem::path& path, const ImageF& image, ExrPixelType type = ExrPixelType::Float);

// Size limits for readExr and readHdr, checked against the header before pixel memory is allocated.
// Larger values than kMaxImageDimension per side are capped there (the library's own limit).
struct ExrReadLimits {
    uint32_t maxDimension = kMaxImageDimension; // per side
    uint64_t maxPixels = kMaxImagePixels;       // width * height
};
// What a reader made an image from, for the line that reports a loaded file.
struct ImageReadInfo {
    std::string format;   // "EXR" or "Radiance HDR"
    std::string channels; // the file's channels used and what the others became, e.g.
                          // "G (R, B = 0; A = 1)" or "Y (grey: R = G = B = Y; A = 1)"
};

// RGBA from the channels R, G, B, A and Y, as OpenEXR's RGBA interface (Imf::RgbaInputFile)
// reads them: a file with a Y channel is grey (R = G = B = Y, its R, G and B unused), else
// missing colour channels are 0; missing alpha is 1. A file with none of R, G, B and Y is
// refused, the error naming the channels it has; so is one with chroma (RY, BY). Scanline
// or tiled; mip-mapped and rip-mapped files are read at level 0; the first part of a
// multi-part file. Half, float and uint channels all become float. In order, before any
// pixel is decoded: the header is parsed on its own (OpenEXR's core library) and checked
// against `limits`, then OpenEXR's file check (checkOpenEXRFile, reduced memory and time)
// reads the file once, so a damaged file is refused quickly, as one line naming it.
// `info`, when given, receives the channels used.
Result<ImageF> readExr(const std::filesystem::path& path, const ExrReadLimits& limits = {},
                       ImageReadInfo* info = nullptr);

// A Radiance RGBE file (.hdr: "#?RADIANCE" or "#?RGBE", FORMAT=32-bit_rle_rgbe, -Y H +X W,
// flat or run-length encoded scanlines) as RGB with alpha 1, through stb_image. Under the
// same `limits` as readExr, checked from the header (stbi_info) before pixel memory is
// allocated; the file may be no larger than its header plus the largest encoding of
// W x H texels. Before stb decodes it, the scanlines are walked once, so a truncated or
// damaged file is refused as one line naming it (stb itself reads missing bytes as zeros).
// stb decodes a mantissa m with exponent e as m 2^(e - 136), without Radiance's half-step
// offset.
Result<ImageF> readHdr(const std::filesystem::path& path, const ExrReadLimits& limits = {},
                       ImageReadInfo* info = nullptr);

// Checks that `path` can be written before work starts: a known extension, an existing
// folder, not a folder itself. Returns the same errors a failed write would.
Result<void> checkOutputPath(const std::filesystem::path& path, const char* const* extensions);

// Differences between `test` and `reference` over the RGB channels (alpha ignored).
struct ImageMetrics {
    double mse = 0;
    double rmse = 0;
    double relMse = 0; // mean of (t - r)^2 / (r^2 + epsilon)
    double maxAbs = 0;
    double percentileAbs = 0; // the `percentile`-th percentile of |t - r|
};
// How computeMetrics weighs and summarises the differences.
struct MetricsOptions {
    double epsilon = 1e-2;    // keeps relMSE finite where the reference is black
    double percentile = 99.0; // 0..100
};
Result<ImageMetrics> computeMetrics(const ImageF& test, const ImageF& reference, const MetricsOptions& options = {});

} // namespace penumbra
