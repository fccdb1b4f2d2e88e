// EXR read and write through OpenEXR 3.1. Linear data, RGBA; errors (OpenEXR throws, the
// core library returns codes) become Results naming the file. Reads are guarded in layers:
// library-wide size limits, a header-only parse checked against the caller's limits, then
// OpenEXR's own file check, and only then the decode.
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfCheckFile.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <half.h>
#include <openexr.h>

#include "io/file_util.h"
#include "penumbra/image_io.h"

namespace penumbra {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxTileDimension = 4096; // per side of one tile
constexpr int kCoreImageGuard = 4 * int(kMaxImageDimension);
constexpr int32_t kMaxChunks = int32_t(1) << 22; // 32 MiB of chunk offsets

// A header may ask for any size; these make both OpenEXR layers refuse absurd ones while
// parsing it, before they allocate for it: the C++ layer's Header limits (InputFile and the
// file check) and the core layer's default maximum image and tile size (the header-only
// preflight). The core's image limit is looser (kCoreImageGuard) so that sizes between it and
// the caller's limits reach checkSize, whose message names both sides and the limit.
void setExrLimits() {
    static std::once_flag once;
    std::call_once(once, [] {
        Imf::Header::setMaxImageSize(int(kMaxImageDimension), int(kMaxImageDimension));
        Imf::Header::setMaxTileSize(kMaxTileDimension, kMaxTileDimension);
        exr_set_default_maximum_image_size(kCoreImageGuard, kCoreImageGuard);
        exr_set_default_maximum_tile_size(kMaxTileDimension, kMaxTileDimension);
    });
}

// The core library reports errors through a callback (by default printed to stderr); keep
// the last one of this thread for the error message instead.
thread_local std::string t_coreError;
void keepCoreError(exr_const_context_t, exr_result_t code, const char* message) {
    t_coreError = std::string(exr_get_error_code_as_string(code)) + ": " + (message ? message : "");
}

std::string oneLine(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && text.back() == ' ')
        text.pop_back();
    return text;
}

struct ExrSize {
    int64_t width = 0, height = 0;
};

Result<ExrSize> checkSize(const fs::path& path, const exr_attr_box2i_t& dw, const ExrReadLimits& limits) {
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    const int64_t maxSide = std::min<int64_t>(limits.maxDimension, kMaxImageDimension);
    if (w <= 0 || h <= 0) return badInput(path.string() + ": empty or inverted data window (" + size + ")");
    if (w > maxSide || h > maxSide)
        return badInput(path.string() + ": image is " + size + ", over the limit of " + std::to_string(maxSide) +
                        " pixels per side");
    if (uint64_t(w) * uint64_t(h) > limits.maxPixels)
        return badInput(path.string() + ": image is " + size + " (" + std::to_string(w * h) +
                        " pixels), over the limit of " + std::to_string(limits.maxPixels) + " pixels");
    return ExrSize{w, h};
}

// Parses the header alone (the core library reads no pixel data and no offset table here)
// and checks what the reader supports and the caller allows, before anything is allocated
// for pixels. The offset table the C++ layer reads next has one entry per chunk, so the
// chunk count is bounded too (tiny tiles could otherwise ask for gigabytes of offsets).
Result<ExrSize> preflight(const fs::path& path, const ExrReadLimits& limits) {
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = keepCoreError;
    exr_context_t ctx = nullptr;
    t_coreError.clear();
    exr_result_t rv = exr_start_read(&ctx, path.c_str(), &init);
    exr_storage_t storage = EXR_STORAGE_LAST_TYPE;
    exr_attr_box2i_t dw{};
    int32_t chunks = 0;
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_storage(ctx, 0, &storage);
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_data_window(ctx, 0, &dw);
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_chunk_count(ctx, 0, &chunks);
    exr_finish(&ctx);
    if (rv != EXR_ERR_SUCCESS) {
        const std::string why = t_coreError.empty() ? exr_get_default_error_message(rv) : t_coreError;
        return badInput(path.string() + ": not a readable EXR (" + oneLine(why) + ")");
    }
    if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
        return badInput(path.string() + ": deep EXR data is not supported; expected a flat scanline or tiled image");
    if (chunks <= 0 || chunks > kMaxChunks)
        return badInput(path.string() + ": " + std::to_string(chunks) + " chunks (tiles or scanline blocks), " +
                        "over the limit of " + std::to_string(kMaxChunks));
    return checkSize(path, dw, limits);
}

// Reads level 0 into RGBA float. For tiled files InputFile reads level (0, 0), the full
// resolution of a mip-mapped or rip-mapped file. Throws (OpenEXR's exceptions) on damage.
Result<ImageF> decodeLevel0(const fs::path& path, const ExrSize& size) {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    if (int64_t(dw.max.x) - dw.min.x + 1 != size.width || int64_t(dw.max.y) - dw.min.y + 1 != size.height)
        return badInput(path.string() + ": the file changed while it was read");
    const Imf::ChannelList& channels = file.header().channels();
    const bool rgb = channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
    const bool luminance = !rgb && channels.findChannel("Y");
    if (!rgb && !luminance) return badInput(path.string() + ": has neither R, G, B nor Y channels");
    if (luminance && (channels.findChannel("RY") || channels.findChannel("BY")))
        return badInput(path.string() + ": luminance/chroma (Y, RY, BY) EXR is not supported; expected R, G, B or Y");

    ImageF img{uint32_t(size.width), uint32_t(size.height)};
    // Slices address pixel (x, y) of the data window as base + x * xStride + y * yStride.
    // Integer arithmetic: base may lie outside the buffer (a data window far from 0), and
    // forming such a pointer by pointer arithmetic would be undefined behaviour.
    const size_t xs = 4 * sizeof(float), ys = xs * size_t(size.width);
    const intptr_t origin = reinterpret_cast<intptr_t>(img.pixels.data()) - intptr_t(dw.min.x) * intptr_t(xs) -
                            intptr_t(dw.min.y) * intptr_t(ys);
    auto at = [&](size_t channel) { return reinterpret_cast<char*>(origin + intptr_t(channel * sizeof(float))); };
    // One slice per channel name (FrameBuffer::insert replaces a name already there): Y goes
    // to R and is copied to G and B afterwards.
    Imf::FrameBuffer fb;
    const char* names[] = {"R", "G", "B"};
    for (size_t c = 0; c < (rgb ? 3u : 1u); ++c)
        fb.insert(rgb ? names[c] : "Y", Imf::Slice(Imf::FLOAT, at(c), xs, ys, 1, 1, 0.0));
    fb.insert("A", Imf::Slice(Imf::FLOAT, at(3), xs, ys, 1, 1, 1.0)); // 1 where absent
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (luminance)
        for (size_t i = 0; i < img.pixels.size(); i += 4)
            img.pixels[i + 1] = img.pixels[i + 2] = img.pixels[i];
    return img;
}

} // namespace

Result<void> writeExr(const fs::path& path, const ImageF& image, ExrPixelType type) {
    if (image.width == 0 || image.height == 0 || image.pixels.size() != image.pixelCount() * 4)
        return renderFailure(path.string() + ": refusing to write an empty or malformed image");
    return io::writeAtomically(path, [&](const fs::path& temp) -> Result<void> {
        try {
            const Imf::PixelType pt = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
            Imf::Header header(int(image.width), int(image.height));
            header.compression() = Imf::ZIP_COMPRESSION;
            const char* names[] = {"R", "G", "B", "A"};
            for (const char* n : names)
                header.channels().insert(n, Imf::Channel(pt));
            // Slices must match the file's channel type: convert to half here when asked.
            std::vector<half> halves;
            char* base = reinterpret_cast<char*>(const_cast<float*>(image.pixels.data()));
            size_t bytes = sizeof(float);
            if (pt == Imf::HALF) {
                halves.assign(image.pixels.begin(), image.pixels.end());
                base = reinterpret_cast<char*>(halves.data());
                bytes = sizeof(half);
            }
            Imf::FrameBuffer fb;
            for (int c = 0; c < 4; ++c)
                fb.insert(names[c], Imf::Slice(pt, base + c * bytes, 4 * bytes, 4 * bytes * image.width));
            Imf::OutputFile file(temp.c_str(), header);
            file.setFrameBuffer(fb);
            file.writePixels(int(image.height));
        } catch (const std::exception& e) {
            return renderFailure(path.string() + ": EXR write failed (" + e.what() + ")");
        }
        return {};
    });
}

Result<ImageF> readExr(const fs::path& path, const ExrReadLimits& limits) {
    setExrLimits();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return badInput(path.string() + ": no such file");
    auto size = preflight(path, limits);
    if (!size) return size.error();
    // checkOpenEXRFile reads the file through OpenEXR's read paths with bounded memory and
    // stops at the first error. In 3.1.5 it returns true when it found a problem (the
    // header's comment says the opposite; the source returns "threw"). Its optional core
    // check is left off: in 3.1.5 it rejects valid tiled mip-mapped files.
    try {
        if (Imf::checkOpenEXRFile(path.c_str(), /*reduceMemory=*/true, /*reduceTime=*/true))
            return badInput(path.string() + ": damaged EXR (OpenEXR's file check failed reading its pixels)");
    } catch (const std::exception& e) {
        return badInput(path.string() + ": damaged EXR (" + oneLine(e.what()) + ")");
    }
    try {
        return decodeLevel0(path, *size);
    } catch (const std::exception& e) {
        return badInput(path.string() + ": not a readable EXR (" + oneLine(e.what()) + ")");
    }
}

} // namespace penumbra
