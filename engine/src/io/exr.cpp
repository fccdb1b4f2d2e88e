// EXR read and write through OpenEXR 3.1. Linear data, RGBA; errors (OpenEXR throws, the
// core library returns codes) become Results naming the file. Reads are guarded in layers:
// library-wide size limits, a header-only parse checked against the caller's limits, then
// OpenEXR's own file check, and only then the decode.
#include <algorithm>
#include <cstdint>
#include <fstream>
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

// OpenEXR's messages quote bytes of the file (attribute and channel names): keep them to one
// printable line, line breaks as spaces and other control or non-ASCII bytes as '?'.
std::string oneLine(std::string text) {
    constexpr size_t kMaxLength = 240;
    for (char& c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7f) c = u == '\n' || u == '\r' || u == '\t' ? ' ' : '?';
    }
    while (!text.empty() && text.back() == ' ')
        text.pop_back();
    if (text.size() > kMaxLength) text = text.substr(0, kMaxLength) + "...";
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
    // OpenEXR 3.1.5's core reports some damage through the handler and still succeeds: an
    // attribute whose declared size is out of range, or whose type name is empty, is dropped
    // and the header read goes on. The C++ layer that reads the file next does not drop it: it
    // allocates the declared size first (a string attribute up to 2 GiB, zero-filled, for a
    // file of a few hundred bytes). So any report refuses the file.
    if (rv == EXR_ERR_SUCCESS && !t_coreError.empty()) rv = EXR_ERR_INVALID_ATTR;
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

// OpenEXR 3.1.5's C++ layer (Imf::Header::readFrom, behind checkOpenEXRFile and InputFile)
// reads each attribute as its type says, not as its declared size says, and allocates what a
// value declares before reading it: a string, an unknown (opaque) type, a string vector's
// entries. Where the two disagree (a channel list one byte longer than declared), it reads
// the next attribute from the wrong place and may take any four bytes as a size, up to 2 GiB,
// where the core library (preflight) saw a good header. This walks the header(s) the way the
// C++ layer does and refuses, before it runs, any value that does not take exactly its
// declared size or declares more than the file holds.
class HeaderWalk {
public:
    explicit HeaderWalk(const fs::path& path) : m_in(path, std::ios::binary) {
        std::error_code ec;
        m_left = fs::file_size(path, ec);
        if (ec || !m_in) m_left = 0;
    }
    Result<void> check(const std::string& file) {
        int32_t magic = 0, version = 0;
        if (!readInt(magic) || !readInt(version)) return fail(file, "its header is truncated");
        const bool multiPart = version & 0x1000;
        for (;;) {
            uint32_t attributes = 0;
            for (std::string name, type;; ++attributes) {
                if (!readName(name)) return fail(file, "its header is truncated or has a name over 255 bytes");
                if (name.empty()) break;
                int32_t size = 0;
                if (!readName(type) || type.empty() || !readInt(size))
                    return fail(file, "attribute '" + name + "' is truncated or has no type");
                if (size < 0 || uint64_t(size) > m_left)
                    return fail(file, "attribute '" + name + "' declares " + std::to_string(size) + " bytes, " +
                                          std::to_string(m_left) + " are left in the file");
                if (!value(type, uint64_t(size)))
                    return fail(file, "attribute '" + name + "' (" + type + ") does not take its declared " +
                                          std::to_string(size) + " bytes");
            }
            if (!multiPart || attributes == 0) return {};
        }
    }

private:
    std::ifstream m_in;
    uint64_t m_left = 0;

    static Result<void> fail(const std::string& file, const std::string& problem) {
        return badInput(file + ": not a readable EXR (" + oneLine(problem) + ")");
    }
    bool read(void* out, uint64_t n) {
        if (n > m_left || !m_in.read(static_cast<char*>(out), std::streamsize(n))) return false;
        m_left -= n;
        return true;
    }
    bool skip(uint64_t n) {
        if (n > m_left || !m_in.seekg(std::streamoff(n), std::ios::cur)) return false;
        m_left -= n;
        return true;
    }
    bool readInt(int32_t& v) {
        uint8_t b[4];
        if (!read(b, 4)) return false;
        v = int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24);
        return true;
    }
    // Imf::Xdr::read(is, Name::MAX_LENGTH, name): up to 256 bytes up to a NUL; without one, throws.
    bool readName(std::string& name) {
        name.clear();
        for (char c = 0; name.size() < 256;) {
            if (!read(&c, 1)) return false;
            if (c == 0) return true;
            name += c;
        }
        return false;
    }
    // Reads one value of `type` as the C++ layer does; true when it takes exactly `size` bytes.
    bool value(const std::string& type, uint64_t size) {
        // clang-format off
        static const std::pair<const char*, uint64_t> kFixed[] = {
            {"box2i", 16}, {"box2f", 16}, {"compression", 1}, {"lineOrder", 1}, {"envmap", 1},
            {"deepImageState", 1}, {"int", 4}, {"float", 4}, {"double", 8}, {"v2i", 8}, {"v2f", 8},
            {"v2d", 16}, {"v3i", 12}, {"v3f", 12}, {"v3d", 24}, {"m33f", 36}, {"m33d", 72}, {"m44f", 64},
            {"m44d", 128}, {"rational", 8}, {"timecode", 8}, {"keycode", 28}, {"chromaticities", 32},
            {"tiledesc", 9}};
        // clang-format on
        for (const auto& [name, bytes] : kFixed)
            if (type == name) return size == bytes && skip(size);
        if (type == "chlist") {                 // entries of a name and 16 bytes, then an empty name
            const uint64_t end = m_left - size; // left in the file after the value
            for (std::string channel;;) {
                if (!readName(channel)) return false;
                if (channel.empty()) return m_left == end;
                if (!skip(16) || m_left < end) return false;
            }
        }
        if (type == "preview") { // width, height, then 4 bytes a pixel
            int32_t w = 0, h = 0;
            return size >= 8 && readInt(w) && readInt(h) && 8 + 4 * uint64_t(uint32_t(w)) * uint32_t(h) == size &&
                   skip(size - 8);
        }
        if (type == "stringvector") { // strings of a 4-byte length and the bytes, within `size`
            for (uint64_t used = 0; used < size;) {
                int32_t length = 0;
                if (size - used < 4 || !readInt(length) || length < 0 || uint64_t(length) > size - used - 4 ||
                    !skip(uint64_t(length)))
                    return false;
                used += 4 + uint64_t(length);
            }
            return true;
        }
        if (type == "floatvector") return size % 4 == 0 && skip(size);
        if (type == "idmanifest") return size >= 4 && skip(size);
        return skip(size); // string and unknown (opaque) types read `size` bytes
    }
};

// The file's channel names for a message: the first few, then how many more.
std::string channelNames(const Imf::ChannelList& channels) {
    constexpr size_t kMaxNamed = 12;
    std::string list;
    size_t count = 0;
    for (auto c = channels.begin(); c != channels.end(); ++c, ++count)
        if (count < kMaxNamed) list += (list.empty() ? "" : ", ") + std::string(c.name());
    if (count == 0) return "none";
    if (count > kMaxNamed) list += " and " + std::to_string(count - kMaxNamed) + " more";
    return list;
}

// Which channels make the RGBA image: OpenEXR's RGBA interface's choice (Imf::RgbaInputFile).
// With a Y channel it reads luminance (and chroma, RY and BY, which Penumbra does not
// decode), and never R, G or B; without one, R, G and B as present, each missing one 0.
// Missing alpha is 1 either way. A file with none of R, G, B and Y would read as black.
struct ChannelChoice {
    bool luminance = false; // Y to R, G and B
    std::string used;       // for ImageReadInfo::channels
};

Result<ChannelChoice> chooseChannels(const fs::path& path, const Imf::ChannelList& channels) {
    auto has = [&](const char* name) { return channels.findChannel(name) != nullptr; };
    if (has("RY") || has("BY"))
        return badInput(path.string() + ": luminance/chroma (Y, RY, BY) EXR is not supported; expected R, G, B or Y");
    // "R, G" of the colour channels present (or absent), in this order.
    auto list = [&](bool present) {
        std::string names;
        for (const char* name : {"R", "G", "B"})
            if (has(name) == present) names += (names.empty() ? "" : ", ") + std::string(name);
        return names;
    };
    const bool alpha = has("A");
    if (has("Y")) {
        const std::string unused = list(true);
        return ChannelChoice{
            true, std::string(alpha ? "Y, A" : "Y") + " (grey: R = G = B = Y" + (alpha ? "" : "; A = 1") +
                      (unused.empty() ? "" : "; the file's " + unused + " unused, as in OpenEXR's RGBA interface") +
                      ")"};
    }
    const std::string used = list(true), zero = list(false);
    if (used.empty())
        return badInput(path.string() + ": has none of the colour channels R, G, B and Y; its channels are " +
                        oneLine(channelNames(channels)));
    std::string filled = zero.empty() ? "" : zero + " = 0";
    if (!alpha) filled += (filled.empty() ? "" : "; ") + std::string("A = 1");
    return ChannelChoice{false, used + (alpha ? ", A" : "") + (filled.empty() ? "" : " (" + filled + ")")};
}

// Reads level 0 into RGBA float. For tiled files InputFile reads level (0, 0), the full
// resolution of a mip-mapped or rip-mapped file. Throws (OpenEXR's exceptions) on damage.
Result<ImageF> decodeLevel0(const fs::path& path, const ExrSize& size, ImageReadInfo* info) {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    if (int64_t(dw.max.x) - dw.min.x + 1 != size.width || int64_t(dw.max.y) - dw.min.y + 1 != size.height)
        return badInput(path.string() + ": the file changed while it was read");
    auto choice = chooseChannels(path, file.header().channels());
    PENUMBRA_TRY(choice);
    const bool luminance = choice->luminance;

    ImageF img{uint32_t(size.width), uint32_t(size.height)};
    // Slices address pixel (x, y) of the data window as base + x * xStride + y * yStride.
    // Integer arithmetic: base may lie outside the buffer (a data window far from 0), and
    // forming such a pointer by pointer arithmetic would be undefined behaviour.
    const size_t xs = 4 * sizeof(float), ys = xs * size_t(size.width);
    const intptr_t origin = reinterpret_cast<intptr_t>(img.pixels.data()) - intptr_t(dw.min.x) * intptr_t(xs) -
                            intptr_t(dw.min.y) * intptr_t(ys);
    auto at = [&](size_t channel) { return reinterpret_cast<char*>(origin + intptr_t(channel * sizeof(float))); };
    // One slice per channel name (FrameBuffer::insert replaces a name already there): Y goes
    // to R and is copied to G and B afterwards. A slice whose channel the file lacks is
    // filled with its fill value: 0 for colour, 1 for alpha.
    Imf::FrameBuffer fb;
    const char* names[] = {"R", "G", "B"};
    for (size_t c = 0; c < (luminance ? 1u : 3u); ++c)
        fb.insert(luminance ? "Y" : names[c], Imf::Slice(Imf::FLOAT, at(c), xs, ys, 1, 1, 0.0));
    fb.insert("A", Imf::Slice(Imf::FLOAT, at(3), xs, ys, 1, 1, 1.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (luminance)
        for (size_t i = 0; i < img.pixels.size(); i += 4)
            img.pixels[i + 1] = img.pixels[i + 2] = img.pixels[i];
    if (info) *info = ImageReadInfo{"EXR", choice->used};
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

Result<ImageF> readExr(const fs::path& path, const ExrReadLimits& limits, ImageReadInfo* info) {
    setExrLimits();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return badInput(path.string() + ": no such file");
    auto size = preflight(path, limits);
    if (!size) return size.error();
    PENUMBRA_TRY(HeaderWalk(path).check(path.string()));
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
        return decodeLevel0(path, *size, info);
    } catch (const std::exception& e) {
        return badInput(path.string() + ": not a readable EXR (" + oneLine(e.what()) + ")");
    }
}

} // namespace penumbra
