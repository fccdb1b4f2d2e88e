// Radiance RGBE (.hdr) read through stb_image. stb decodes whatever it is given: a header
// that asks for any size, and pixel data that ends early (its reader then yields zeros, and
// a run-length count of zero read past the end never advances, so it would loop for ever).
// So the reads are guarded in layers, as the EXR reader's are: the header parsed here and
// checked against the caller's limits (and against stbi_info) before pixel memory is
// allocated, a file size bound from the header's size, a walk over the scanlines that proves
// the data complete and well formed, and only then stb's decode.
#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <stb/stb_image.h>

#include "io/file_util.h"
#include "penumbra/image_io.h"

namespace penumbra {

namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxHeaderBytes = size_t(64) << 10; // magic, variables, blank line, resolution
constexpr size_t kMaxToken = 1023;                   // stb keeps the first 1023 bytes of a line

// Header bytes quoted in a message: one printable line, short.
std::string quote(const std::string& text) {
    constexpr size_t kMaxLength = 60;
    std::string out;
    for (char c : text.substr(0, kMaxLength)) {
        const auto u = static_cast<unsigned char>(c);
        out += u < 0x20 || u >= 0x7f ? '?' : c;
    }
    return "'" + out + (text.size() > kMaxLength ? "...'" : "'");
}

struct HdrHeader {
    size_t bytes = 0; // up to and including the resolution line's line end
    int64_t width = 0, height = 0;
};

// The header as stb's reader takes it: lines up to '\n', the first "#?RADIANCE" or
// "#?RGBE", then variables up to a blank line (one of them FORMAT=32-bit_rle_rgbe), then the
// resolution line "-Y H +X W" (stb reads no other orientation). `head` is the file's first
// bytes, `whole` whether that is all of the file.
Result<HdrHeader> parseHeader(const std::string& file, const std::vector<uint8_t>& head, bool whole) {
    auto fail = [&](const std::string& problem) {
        return badInput(file + ": not a readable Radiance HDR (" + problem + ")");
    };
    size_t pos = 0;
    std::string line;
    auto nextLine = [&]() {
        const auto end = std::find(head.begin() + std::ptrdiff_t(pos), head.end(), uint8_t('\n'));
        if (end == head.end()) return false;
        const size_t n = size_t(end - head.begin()) - pos;
        line.assign(reinterpret_cast<const char*>(head.data()) + pos, std::min(n, kMaxToken));
        pos += n + 1;
        return true;
    };
    auto cutShort = [&](const char* where) {
        return fail(whole ? std::string("its header ends ") + where
                          : "its header is over " + std::to_string(kMaxHeaderBytes >> 10) + " KiB");
    };
    if (head.size() < 2 || head[0] != '#' || head[1] != '?') return fail("it does not start with #?RADIANCE or #?RGBE");
    if (!nextLine()) return cutShort("in its first line");
    if (!line.empty() && line.back() == '\r')
        return fail("its lines end in CR LF; Radiance header lines end in LF alone");
    if (line != "#?RADIANCE" && line != "#?RGBE")
        return fail("its first line is " + quote(line) + ", not #?RADIANCE or #?RGBE");
    bool rgbe = false;
    std::string format;
    for (;;) {
        if (!nextLine()) return cutShort("before the blank line that closes it");
        if (line.empty()) break;
        if (line.rfind("FORMAT=", 0) == 0) format = line;
        rgbe = rgbe || line == "FORMAT=32-bit_rle_rgbe";
    }
    if (!rgbe)
        return fail(format.empty() ? "its header has no FORMAT=32-bit_rle_rgbe line"
                                   : "its header says " + quote(format) + "; only FORMAT=32-bit_rle_rgbe is supported");
    if (!nextLine()) return cutShort("before its resolution line");
    // As stb reads it: "-Y ", a number (strtol), spaces, "+X ", a number. Read here as 64-bit
    // numbers, so a huge one is refused by the limits rather than wrapped.
    const std::string resolution = line;
    auto notSupported = [&] {
        return fail("its resolution line is " + quote(resolution) +
                    "; only -Y H +X W (top row first, left to right) is supported");
    };
    if (line.rfind("-Y ", 0) != 0) return notSupported();
    const char* p = line.c_str() + 3;
    char* after = nullptr;
    const long long height = std::strtoll(p, &after, 10);
    if (after == p) return notSupported();
    p = after;
    while (*p == ' ')
        ++p;
    if (std::string_view(p).rfind("+X ", 0) != 0) return notSupported();
    p += 3;
    const long long width = std::strtoll(p, &after, 10);
    if (after == p) return notSupported();
    return HdrHeader{pos, int64_t(width), int64_t(height)};
}

// The same checks and words as the EXR reader's, so loadLatLongMap names the --limit.
Result<void> checkSize(const std::string& file, int64_t w, int64_t h, const ExrReadLimits& limits) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    const int64_t maxSide = std::min<int64_t>(limits.maxDimension, kMaxImageDimension);
    if (w <= 0 || h <= 0) return badInput(file + ": empty or negative image size (" + size + ")");
    if (w > maxSide || h > maxSide)
        return badInput(file + ": image is " + size + ", over the limit of " + std::to_string(maxSide) +
                        " pixels per side");
    if (uint64_t(w) * uint64_t(h) > limits.maxPixels)
        return badInput(file + ": image is " + size + " (" + std::to_string(w * h) + " pixels), over the limit of " +
                        std::to_string(limits.maxPixels) + " pixels");
    return {};
}

// stb reads scanlines of 8 to 32767 texels as run-length encoded (unless the first one is
// not, when it reads the whole image flat), any other width flat: 4 bytes a texel.
bool runLengthWidth(int64_t w) {
    return w >= 8 && w < 32768;
}

// The most bytes W x H texels can take: flat, 4 a texel; run-length encoded, a 4-byte
// scanline start and at worst every byte of the four component planes a run of one (2 bytes).
uint64_t maxPixelBytes(int64_t w, int64_t h) {
    return runLengthWidth(w) ? uint64_t(h) * (4 + 8 * uint64_t(w)) : 4 * uint64_t(w) * uint64_t(h);
}

// Walks the pixel data as stb's decoder reads it, without decoding: every scanline must be
// complete and its runs within the scanline, so stb never reads past the end.
Result<void> walkScanlines(const std::string& file, const std::vector<uint8_t>& data, size_t start, int64_t w,
                           int64_t h) {
    const size_t end = data.size();
    size_t p = start;
    auto truncated = [&](int64_t row) {
        return badInput(file + ": truncated Radiance HDR: its pixel data ends in scanline " + std::to_string(row + 1) +
                        " of " + std::to_string(h));
    };
    auto damaged = [&](int64_t row, const std::string& problem) {
        return badInput(file + ": damaged Radiance HDR: scanline " + std::to_string(row + 1) + " of " +
                        std::to_string(h) + " " + problem);
    };
    auto flat = [&]() -> Result<void> { // from p, 4 bytes a texel for the whole image
        const uint64_t need = 4 * uint64_t(w) * uint64_t(h);
        if (end - p < need) return truncated(int64_t((end - p) / (4 * uint64_t(w))));
        return {};
    };
    if (!runLengthWidth(w)) return flat();
    for (int64_t row = 0; row < h; ++row) {
        if (end - p < 4) return truncated(row);
        if (data[p] != 2 || data[p + 1] != 2 || (data[p + 2] & 0x80)) {
            if (row == 0) return flat(); // a flat image; stb reads these 4 bytes as texel 0
            return damaged(row, "is flat where the ones before it are run-length encoded");
        }
        const int64_t length = int64_t(data[p + 2]) << 8 | data[p + 3];
        p += 4;
        if (length != w)
            return damaged(row, "says it is " + std::to_string(length) + " texels wide, not " + std::to_string(w));
        for (int component = 0; component < 4; ++component)
            for (int64_t i = 0; i < w;) {
                if (p >= end) return truncated(row);
                int64_t count = data[p++];
                const bool run = count > 128; // one byte, repeated count - 128 times
                if (run) count -= 128;        // else count bytes as they are
                if (count > w - i) return damaged(row, "has a run past its end");
                if ((run ? 1 : count) > int64_t(end - p)) return truncated(row);
                p += size_t(run ? 1 : count);
                i += count;
            }
    }
    return {};
}

Result<std::vector<uint8_t>> readHead(const fs::path& path, size_t bytes) {
    std::vector<uint8_t> head(bytes);
    std::ifstream in(path, std::ios::binary);
    if (!in.read(reinterpret_cast<char*>(head.data()), std::streamsize(bytes)))
        return badInput(path.string() + ": read error");
    return head;
}

} // namespace

Result<ImageF> readHdr(const fs::path& path, const ExrReadLimits& limits, ImageReadInfo* info) {
    const std::string file = path.string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return badInput(file + ": no such file");
    const uint64_t fileBytes = fs::file_size(path, ec);
    if (ec) return badInput(file + ": cannot read its size (" + ec.message() + ")");

    auto head = readHead(path, size_t(std::min<uint64_t>(fileBytes, kMaxHeaderBytes)));
    PENUMBRA_TRY(head);
    auto header = parseHeader(file, *head, fileBytes <= kMaxHeaderBytes);
    PENUMBRA_TRY(header);
    PENUMBRA_TRY(checkSize(file, header->width, header->height, limits));
    // stb's own reading of the header must agree with this one before it decodes anything.
    int w = 0, h = 0, components = 0;
    if (!stbi_info_from_memory(head->data(), int(header->bytes), &w, &h, &components))
        return badInput(file + ": not a readable Radiance HDR (stb_image: " + stbi_failure_reason() + ")");
    if (w != header->width || h != header->height)
        return badInput(file + ": not a readable Radiance HDR (stb_image reads its size as " + std::to_string(w) + "x" +
                        std::to_string(h) + ")");

    const uint64_t maxBytes = header->bytes + maxPixelBytes(w, h);
    if (fileBytes > maxBytes)
        return badInput(file + ": is " + std::to_string(fileBytes) + " bytes, more than a " + std::to_string(w) + "x" +
                        std::to_string(h) + " Radiance HDR can take (" + std::to_string(maxBytes) + ")");
    if (fileBytes > uint64_t(INT_MAX)) // stb reads from memory through an int length
        return badInput(file + ": is " + std::to_string(fileBytes) + " bytes, over stb_image's limit of 2 GiB");
    auto bytes = io::readFile(path, maxBytes);
    PENUMBRA_TRY(bytes);
    PENUMBRA_TRY(walkScanlines(file, *bytes, header->bytes, w, h));

    float* rgb = stbi_loadf_from_memory(bytes->data(), int(bytes->size()), &w, &h, &components, 3);
    if (!rgb) return badInput(file + ": damaged Radiance HDR (stb_image: " + stbi_failure_reason() + ")");
    bytes->clear();
    bytes->shrink_to_fit();
    if (w != header->width || h != header->height) {
        stbi_image_free(rgb);
        return badInput(file + ": the file changed while it was read");
    }
    ImageF img{uint32_t(w), uint32_t(h)};
    for (size_t i = 0, n = img.pixelCount(); i < n; ++i) {
        float* px = &img.pixels[4 * i];
        px[0] = rgb[3 * i], px[1] = rgb[3 * i + 1], px[2] = rgb[3 * i + 2], px[3] = 1.0f;
    }
    stbi_image_free(rgb);
    if (info) *info = ImageReadInfo{"Radiance HDR", "R, G, B from RGBE (A = 1)"};
    return img;
}

} // namespace penumbra
