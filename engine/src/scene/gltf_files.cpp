// File access for the glTF loader: bounded reads, URIs confined to the glTF file's folder,
// and image decoding with bounded dimensions (stb_image). tinygltf calls the callbacks
// here; they never throw and record the first refusal so the loader can report it.
#include <algorithm>
#include <climits>
#include <fstream>
#include <system_error>

#include <stb/stb_image.h>

#include "penumbra/image_io.h"
#include "scene/gltf_internal.h"

namespace penumbra::gltf {

namespace fs = std::filesystem;

std::string overLimit(const char* name, uint64_t value) {
    return std::string(" over the limit ") + name + " = " + std::to_string(value) + " (--limit " + name +
           "=N raises it)";
}

Result<std::vector<uint8_t>> readFileLimited(const fs::path& path, const std::string& name, uint64_t maxBytes) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return badInput(name + ": file not found or not a regular file");
    const uintmax_t size = fs::file_size(path, ec);
    if (ec) return badInput(name + ": cannot read its size (" + ec.message() + ")");
    if (size > maxBytes)
        return badInput(name + ": " + std::to_string(size) + " bytes," + overLimit("file-bytes", maxBytes));
    std::ifstream in(path, std::ios::binary);
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
        return badInput(name + ": cannot be read");
    return bytes;
}

namespace {

// A URI as messages quote it. Percent-decoding (tinygltf's turns an invalid escape such as
// "%YA" into any byte) and JSON escapes can put a line break or another control byte in it:
// those become %XX again, so the message stays one line. Long ones are cut.
std::string shownUri(const std::string& uri) {
    constexpr size_t kMaxShown = 160;
    static const char* kHex = "0123456789ABCDEF";
    std::string out = "URI '";
    for (size_t i = 0; i < uri.size() && i < kMaxShown; ++i) {
        const auto c = static_cast<unsigned char>(uri[i]);
        if (c < 0x20 || c == 0x7f)
            out += {'%', kHex[c >> 4], kHex[c & 15]};
        else
            out += char(c);
    }
    return out + (uri.size() > kMaxShown ? "...'" : "'");
}

// The URI as written (after tinygltf's percent-decoding): it arrives joined to baseDir.
// Refuses schemes, and what could leave the folder: absolute paths, "..", and symbolic links
// that resolve outside (glTF 2.0 section 2.8 only defines relative references), unless
// GltfLimits::urisOutsideFolder allows them.
std::string refusal(const FileAccess& access, const std::string& joined, fs::path& resolved) {
    const std::string prefix = access.baseDir.string() + "/";
    const bool inside = joined.compare(0, prefix.size(), prefix) == 0;
    const std::string uri = inside ? joined.substr(prefix.size()) : joined;
    const std::string shown = shownUri(uri);
    if (uri.empty()) return "an empty URI";
    if (uri.find("://") != std::string::npos) return shown + " names a scheme; only relative file URIs are allowed";
    if (access.limits.urisOutsideFolder) {
        std::error_code ec;
        resolved = fs::weakly_canonical(inside ? access.baseDir / uri : fs::path(uri), ec);
        return ec ? shown + ": " + ec.message() : std::string();
    }
    if (!inside) return shown + " is outside the file's folder (--allow-outside-uris allows it)";
    if (uri[0] == '/' || uri[0] == '\\' || (uri.size() > 1 && uri[1] == ':'))
        return shown + " is absolute; only relative URIs are allowed (--allow-outside-uris allows it)";
    for (const fs::path& part : fs::path(uri))
        if (part == "..") return shown + " contains '..'; URIs may not leave the file's folder (--allow-outside-uris)";
    if (uri.find("\\..") != std::string::npos || uri.find("..\\") != std::string::npos)
        return shown + " contains '..'; URIs may not leave the file's folder (--allow-outside-uris)";
    std::error_code ec;
    const fs::path base = fs::weakly_canonical(access.baseDir, ec);
    resolved = fs::weakly_canonical(access.baseDir / uri, ec);
    if (ec) return shown + ": " + ec.message();
    const auto [b, r] = std::mismatch(base.begin(), base.end(), resolved.begin(), resolved.end());
    if (b != base.end()) return shown + " resolves outside the file's folder (--allow-outside-uris allows it)";
    return {};
}

bool fileExists(const std::string&, void*) {
    return true; // ReadWholeFile decides, so that its error names the URI
}

std::string expandFilePath(const std::string& path, void*) {
    return path; // no '~' or variable expansion: URIs are data, not shell words
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& joined, void* user) {
    auto& access = *static_cast<FileAccess*>(user);
    try {
        fs::path resolved;
        std::string problem = refusal(access, joined, resolved);
        if (problem.empty()) {
            auto bytes = readFileLimited(
                resolved, shownUri(joined.substr(std::min(joined.size(), access.baseDir.string().size() + 1))),
                access.limits.fileBytes);
            if (bytes) {
                *out = std::move(bytes.value());
                return true;
            }
            problem = bytes.error().message;
        }
        if (access.firstError.empty()) access.firstError = problem;
        if (err) *err += problem;
    } catch (const std::exception& e) {
        if (access.firstError.empty()) access.firstError = std::string("reading a URI failed: ") + e.what();
    }
    return false;
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing is not supported";
    return false;
}

} // namespace

tinygltf::FsCallbacks fsCallbacks(FileAccess& access) {
    return {fileExists, expandFilePath, readWholeFile, writeWholeFile, &access};
}

// Keeps the encoded bytes of URI images; buffer-view images are decoded later, once their
// range has been checked (tinygltf 2.7 passes a pointer into the buffer without checking it).
bool captureImage(tinygltf::Image* image, int index, std::string*, std::string*, int, int, const unsigned char* bytes,
                  int size, void* user) {
    auto& access = *static_cast<FileAccess*>(user);
    if (image->bufferView >= 0 || index < 0 || size <= 0) return true;
    if (access.encodedImages.size() <= size_t(index)) access.encodedImages.resize(size_t(index) + 1);
    access.encodedImages[size_t(index)].assign(bytes, bytes + size);
    return true;
}

namespace {
// stb_image's reason for an unknown PNG chunk quotes the chunk's four type bytes as the file
// has them (any byte, a line break too): keep it one printable line.
std::string stbReason() {
    const char* r = stbi_failure_reason();
    std::string reason = r ? r : "unknown error";
    for (char& c : reason)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return reason;
}
} // namespace

Result<Image> decodeImage(const std::string& where, const uint8_t* bytes, size_t size, const GltfLimits& limits) {
    if (size == 0 || size > size_t(INT_MAX)) return badInput(where + ": image data size " + std::to_string(size));
    int w = 0, h = 0, comp = 0;
    const int len = int(size);
    // Dimensions first, so a header declaring a huge image allocates nothing.
    if (!stbi_info_from_memory(bytes, len, &w, &h, &comp))
        return badInput(where + ": cannot decode (" + stbReason() + ")");
    const std::string size2 = where + ": " + std::to_string(w) + "x" + std::to_string(h);
    if (w <= 0 || h <= 0) return badInput(size2 + " is not an image size");
    if (uint32_t(w) > limits.imageSide || uint32_t(h) > limits.imageSide)
        return badInput(size2 + "," + overLimit("image-side", limits.imageSide));
    if (uint64_t(w) * uint64_t(h) > limits.imagePixels)
        return badInput(size2 + "," + overLimit("image-pixels", limits.imagePixels));
    // 8-bit RGBA always; stb_image reduces 16-bit PNGs to 8 bits (keeping the high byte),
    // which is all the 8-bit texture path stores.
    stbi_uc* texels = stbi_load_from_memory(bytes, len, &w, &h, &comp, 4);
    if (!texels) return badInput(where + ": cannot decode (" + stbReason() + ")");
    Image img;
    img.width = uint32_t(w);
    img.height = uint32_t(h);
    img.rgba8.assign(texels, texels + size_t(w) * size_t(h) * 4);
    stbi_image_free(texels);
    return img;
}

Result<std::vector<Image>> decodeImages(const Context& ctx, const std::vector<std::vector<uint8_t>>& encoded) {
    std::vector<Image> images;
    const auto& m = ctx.model;
    for (size_t i = 0; i < m.images.size(); ++i) {
        const tinygltf::Image& src = m.images[i];
        const std::string where = ctx.file + ": image " + std::to_string(i);
        Result<Image> img = badInput(where + ": no data (a URI that could not be read or decoded)");
        if (src.bufferView >= 0) {
            auto bv = checkedBufferView(ctx, src.bufferView);
            if (!bv) return bv.error();
            const auto& data = m.buffers[size_t(bv.value()->buffer)].data;
            img = decodeImage(where, data.data() + bv.value()->byteOffset, bv.value()->byteLength, ctx.limits);
        } else if (i < encoded.size() && !encoded[i].empty()) {
            img = decodeImage(where, encoded[i].data(), encoded[i].size(), ctx.limits);
        }
        if (!img) return img.error();
        img->name =
            src.name.empty() ? (src.uri.rfind("data:", 0) == 0 ? "image " + std::to_string(i) : src.uri) : src.name;
        images.push_back(std::move(img.value()));
    }
    return images;
}

} // namespace penumbra::gltf
