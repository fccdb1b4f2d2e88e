// PNG read and write through stb (Debian's libstb).
#include <cstring>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include "io/file_util.h"
#include "penumbra/image_io.h"

namespace penumbra {

namespace fs = std::filesystem;

Result<void> writePng(const fs::path& path, const Image8& image) {
    if (image.width == 0 || image.height == 0 || image.pixels.size() != image.pixelCount() * 4)
        return renderFailure(path.string() + ": refusing to write an empty or malformed image");
    std::vector<uint8_t> encoded;
    auto sink = [](void* ctx, void* data, int size) {
        auto* out = static_cast<std::vector<uint8_t>*>(ctx);
        out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(sink, &encoded, int(image.width), int(image.height), 4, image.pixels.data(),
                                int(image.width * 4)))
        return renderFailure(path.string() + ": PNG encoding failed");
    return io::writeAtomically(path, [&](const fs::path& temp) { return io::writeBytes(temp, encoded); });
}

Result<Image8> readPng(const fs::path& path) {
    auto bytes = io::readFile(path, uint64_t(1) << 30);
    PENUMBRA_TRY(bytes);
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes->data(), int(bytes->size()), &w, &h, &channels))
        return badInput(path.string() + ": not a readable PNG (" + stbi_failure_reason() + ")");
    if (w <= 0 || h <= 0 || uint32_t(w) > kMaxImageDimension || uint32_t(h) > kMaxImageDimension ||
        uint64_t(w) * uint64_t(h) > kMaxImagePixels)
        return badInput(path.string() + ": image size " + std::to_string(w) + "x" + std::to_string(h) +
                        " exceeds the limits");
    stbi_uc* data = stbi_load_from_memory(bytes->data(), int(bytes->size()), &w, &h, &channels, 4);
    if (!data) return badInput(path.string() + ": damaged PNG (" + stbi_failure_reason() + ")");
    Image8 img{uint32_t(w), uint32_t(h)};
    std::memcpy(img.pixels.data(), data, img.pixels.size());
    stbi_image_free(data);
    return img;
}

Result<void> checkOutputPath(const fs::path& path, const char* const* extensions) {
    if (path.empty()) return badInput("output path is empty");
    bool known = false;
    std::string ext = path.extension().string();
    for (auto& c : ext)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    std::string list;
    for (const char* const* e = extensions; *e; ++e) {
        known = known || ext == *e;
        list += (list.empty() ? "" : ", ") + std::string(*e);
    }
    if (!known) return badInput(path.string() + ": unknown output format '" + ext + "' (expected " + list + ")");
    std::error_code ec;
    if (fs::is_directory(path, ec)) return badInput(path.string() + ": is a folder");
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec)) return badInput(path.string() + ": folder " + dir.string() + " does not exist");
    return {};
}

} // namespace penumbra
