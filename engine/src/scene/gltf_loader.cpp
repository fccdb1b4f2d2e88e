// loadGltf: reads the file (bounded), checks a .glb's container before tinygltf sees it,
// parses with tinygltf through Penumbra's own file and image callbacks, checks extensions,
// then converts images, samplers, materials, meshes and nodes, and validates the Scene.
#include <cstdio>
#include <cstring>
#include <exception>

#include "penumbra/gltf.h"
#include "scene/gltf_internal.h"

namespace penumbra {

namespace gltf {

void Context::warn(const std::string& problem) const {
    std::fprintf(stderr, "penumbra: warning: %s: %s\n", file.c_str(), problem.c_str());
}

namespace {

// Extensions Penumbra reads; any other is ignored when optional and refused when required.
constexpr const char* kSupported[] = {"KHR_lights_punctual", "KHR_materials_emissive_strength",
                                      "KHR_materials_specular", "KHR_texture_transform"};

bool supported(const std::string& name) {
    for (const char* s : kSupported)
        if (name == s) return true;
    return false;
}

uint32_t le32(const uint8_t* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// GLB container (glTF 2.0 section 4.4): 12-byte header, JSON chunk, optional BIN chunk.
// Checked here in full because tinygltf 2.7 lets a BIN chunk's length reach 8 bytes past
// the end of the data.
Result<void> checkGlb(const std::string& file, const std::vector<uint8_t>& b) {
    const auto fail = [&](const std::string& p) { return badInput(file + ": " + p); };
    if (b.size() < 20) return fail("GLB is " + std::to_string(b.size()) + " bytes, shorter than its 20-byte header");
    const uint32_t version = le32(&b[4]), length = le32(&b[8]);
    if (version != 2) return fail("GLB version " + std::to_string(version) + " (only 2 is supported)");
    if (length > b.size())
        return fail("GLB header declares " + std::to_string(length) + " bytes but the file has " +
                    std::to_string(b.size()) + " (truncated)");
    const uint64_t jsonLength = le32(&b[12]);
    if (le32(&b[16]) != 0x4E4F534Au) return fail("GLB's first chunk is not JSON");
    if (jsonLength == 0 || 20 + jsonLength > length)
        return fail("GLB JSON chunk of " + std::to_string(jsonLength) + " bytes exceeds the declared length " +
                    std::to_string(length));
    // Chunks end on 4-byte boundaries; tinygltf would look for BIN at an unpadded offset.
    if (jsonLength % 4) return fail("GLB JSON chunk length " + std::to_string(jsonLength) + " is not a multiple of 4");
    const uint64_t bin = 20 + jsonLength;
    if (bin + 8 <= length) {
        const uint64_t binLength = le32(&b[bin]);
        if (bin + 8 + binLength > length)
            return fail("GLB BIN chunk of " + std::to_string(binLength) + " bytes exceeds the declared length " +
                        std::to_string(length));
    }
    return {};
}

// tinygltf's messages are multi-line and may quote a whole data URI; keep the start of
// the first line.
std::string firstLine(const std::string& s) {
    constexpr size_t kMaxLength = 240;
    std::string line = s.substr(0, s.find('\n'));
    for (char& c : line) // a quoted URI may hold a carriage return or another control byte
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
        line.pop_back();
    if (line.size() > kMaxLength) line = line.substr(0, kMaxLength) + "...";
    return line.empty() ? "could not be parsed" : line;
}

Result<void> checkExtensions(const Context& ctx) {
    for (const std::string& e : ctx.model.extensionsRequired)
        if (!supported(e)) return ctx.fail("requires extension " + e + ", which Penumbra does not support");
    for (const std::string& e : ctx.model.extensionsUsed)
        if (!supported(e)) ctx.warn("extension " + e + " is not supported; ignored");
    return {};
}

// Every data: URI in the JSON, measured before tinygltf decodes any: a JSON string cannot
// hold an unescaped quote, so each runs from `"data:` to the next `"`.
Result<void> checkDataUris(const FileAccess& access, std::string_view json) {
    constexpr std::string_view kStart = "\"data:";
    for (size_t at = json.find(kStart); at != std::string_view::npos; at = json.find(kStart, at + 1)) {
        const size_t end = json.find('"', at + 1);
        const uint64_t length = (end == std::string_view::npos ? json.size() : end) - at - 1;
        if (length > access.limits.dataUriBytes)
            return badInput(access.file + ": a data: URI of " + std::to_string(length) + " bytes," +
                            overLimit("data-uri-bytes", access.limits.dataUriBytes));
    }
    return {};
}

Result<void> parse(FileAccess& access, const std::vector<uint8_t>& bytes, tinygltf::Model& model) {
    const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    if (glb) PENUMBRA_TRY(checkGlb(access.file, bytes));
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    PENUMBRA_TRY(checkDataUris(access, glb ? text.substr(20, le32(&bytes[12])) : text));
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks(fsCallbacks(access));
    loader.SetImageLoader(captureImage, &access);
    std::string err, warn;
    const std::string base = access.baseDir.string();
    const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base)
                        : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                     unsigned(bytes.size()), base);
    if (!access.firstError.empty()) return badInput(access.file + ": " + access.firstError);
    if (!ok) return badInput(access.file + ": " + firstLine(err));
    return {};
}

// glTF cameras carry no focus distance: focus on the scene's centre, which matters only
// when an aperture is set.
void focusCameras(Scene& scene) {
    const Bounds b = sceneBounds(scene);
    const glm::vec3 centre = 0.5f * (b.min + b.max);
    for (Camera& c : scene.cameras) {
        const float d = glm::dot(centre - c.position, glm::normalize(c.target - c.position));
        if (d > c.zNear) c.focusDistance = d;
    }
}

Result<Scene> convert(const Context& ctx, const FileAccess& access) {
    PENUMBRA_TRY(checkExtensions(ctx));
    Scene scene;
    auto images = decodeImages(ctx, access.encodedImages);
    if (!images) return images.error();
    scene.images = std::move(images.value());
    PENUMBRA_TRY(loadSamplers(ctx, scene));
    PENUMBRA_TRY(loadMaterials(ctx, scene));
    std::vector<uint32_t> firstMesh;
    PENUMBRA_TRY(loadMeshes(ctx, scene, firstMesh));
    PENUMBRA_TRY(loadNodes(ctx, scene, firstMesh));
    if (scene.instances.empty()) return ctx.fail("the scene has no meshes to render");
    uint64_t triangles = 0;
    for (const Instance& inst : scene.instances)
        triangles += scene.meshes[inst.mesh].indices.size() / 3;
    if (triangles > ctx.limits.triangles)
        return ctx.fail(std::to_string(triangles) + " triangles over all instances," +
                        overLimit("triangles", ctx.limits.triangles));
    focusCameras(scene);
    if (scene.cameras.empty()) scene.cameras.push_back(framingCamera(scene));
    auto valid = validateScene(scene);
    if (!valid) return ctx.fail(valid.error().message);
    return scene;
}

} // namespace

} // namespace gltf

Result<void> GltfLimits::set(std::string_view name, uint64_t value) {
    const auto to32 = [&](uint32_t& field, uint64_t max) -> Result<void> {
        if (value == 0 || value > max)
            return badInput("limit " + std::string(name) + " must be in 1.." + std::to_string(max));
        field = uint32_t(value);
        return {};
    };
    if (name == "image-side") return to32(imageSide, UINT32_MAX);
    if (name == "node-depth") return to32(nodeDepth, kMaxNodeDepth);
    uint64_t* field = name == "file-bytes"       ? &fileBytes
                      : name == "data-uri-bytes" ? &dataUriBytes
                      : name == "image-pixels"   ? &imagePixels
                      : name == "triangles"      ? &triangles
                      : name == "zero-elements"  ? &zeroElements
                                                 : nullptr;
    if (!field) {
        std::string known;
        for (std::string_view n : names())
            known += (known.empty() ? "" : ", ") + std::string(n);
        return badInput("unknown limit '" + std::string(name) + "' (known: " + known + ")");
    }
    if (value == 0) return badInput("limit " + std::string(name) + " must be at least 1");
    *field = value;
    return {};
}

std::vector<std::string_view> GltfLimits::names() {
    return {"file-bytes", "data-uri-bytes", "image-side", "image-pixels", "triangles", "node-depth", "zero-elements"};
}

Result<Scene> loadGltf(const std::filesystem::path& path, const GltfLimits& limits) {
    gltf::FileAccess access;
    access.limits = limits;
    access.file = path.string();
    try {
        auto bytes = gltf::readFileLimited(path, access.file, limits.fileBytes);
        if (!bytes) return bytes.error();
        if (bytes->empty()) return badInput(access.file + ": file is empty");
        if (bytes->size() > UINT32_MAX) return badInput(access.file + ": larger than 4 GiB");
        access.baseDir = std::filesystem::absolute(path).lexically_normal().parent_path();
        tinygltf::Model model;
        PENUMBRA_TRY(gltf::parse(access, bytes.value(), model));
        return gltf::convert(gltf::Context{access.file, model, access.limits}, access);
    } catch (const std::exception& e) {
        // tinygltf and nlohmann::json may throw (bad_alloc, type errors); none escapes.
        return badInput(access.file + ": " + e.what());
    }
}

} // namespace penumbra
