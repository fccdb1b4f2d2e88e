// EXR read and write through OpenEXR 3.1. Linear data, RGBA; errors (OpenEXR throws)
// become Results naming the file. Header size limits are set before any file is opened,
// so a hostile header cannot make the library allocate gigabytes.
#include <algorithm>
#include <mutex>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfTiledInputFile.h>
#include <half.h>

#include "io/file_util.h"
#include "penumbra/image_io.h"

namespace penumbra {

namespace fs = std::filesystem;

namespace {

void setExrLimits() {
    static std::once_flag once;
    std::call_once(once, [] {
        Imf::Header::setMaxImageSize(int(kMaxImageDimension), int(kMaxImageDimension));
        Imf::Header::setMaxTileSize(4096, 4096);
    });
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

Result<ImageF> readExr(const fs::path& path) {
    setExrLimits();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return badInput(path.string() + ": no such file");
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        if (w <= 0 || h <= 0 || w > kMaxImageDimension || h > kMaxImageDimension || uint64_t(w * h) > kMaxImagePixels)
            return badInput(path.string() + ": image size " + std::to_string(w) + "x" + std::to_string(h) +
                            " is outside the limits");
        const Imf::ChannelList& channels = file.header().channels();
        const bool rgb = channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
        const bool luminance = !rgb && channels.findChannel("Y");
        if (!rgb && !luminance) return badInput(path.string() + ": has neither R, G, B nor Y channels");

        ImageF img{uint32_t(w), uint32_t(h)};
        std::fill(img.pixels.begin(), img.pixels.end(), 0.0f);
        // Slices address pixel (x, y) of the data window as base + x * xStride + y * yStride.
        const size_t xs = 4 * sizeof(float), ys = xs * size_t(w);
        char* base = reinterpret_cast<char*>(img.pixels.data()) - dw.min.x * ptrdiff_t(xs) - dw.min.y * ptrdiff_t(ys);
        Imf::FrameBuffer fb;
        const char* names[] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c)
            fb.insert(rgb ? names[c] : "Y", Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys, 1, 1, 0.0));
        fb.insert("A", Imf::Slice(Imf::FLOAT, base + 3 * sizeof(float), xs, ys, 1, 1, 1.0)); // 1 where absent
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        return img;
    } catch (const std::exception& e) {
        std::string what = e.what();
        std::replace(what.begin(), what.end(), '\n', ' ');
        return badInput(path.string() + ": not a readable EXR (" + what + ")");
    }
}

} // namespace penumbra
