// The fuzz targets' bodies (fuzz_support.h): scratch folders, input files, the loaders, and
// the one-line error contract. Plain C++: the regression test (GCC build) links it too.
#include "fuzz_support.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <vector>

#include "penumbra/environment.h"
#include "penumbra/gltf.h"

namespace penumbra::fuzz {

namespace fs = std::filesystem;

namespace {

fs::path writeInput(const fs::path& dir, const char* name, const uint8_t* data, size_t size) {
    const fs::path path = dir / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    out.close();
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort(); // the harness, not the loader, failed: stop rather than fuzz nothing
    }
    return path;
}

} // namespace

fs::path makeScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/penumbra-fuzz-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (!mkdtemp(buffer.data())) {
        std::fprintf(stderr, "fuzz: cannot create %s: %s\n", pattern.c_str(), std::strerror(errno));
        std::abort();
    }
    return fs::path(buffer.data());
}

void removeScratchDir(const fs::path& dir) {
    std::error_code ec;
    fs::remove_all(dir, ec);
}

const char* gltfInputName(const uint8_t* data, size_t size) {
    return size >= 4 && std::memcmp(data, "glTF", 4) == 0 ? "input.glb" : "input.gltf";
}

Result<void> loadGltfInput(const fs::path& dir, const uint8_t* data, size_t size) {
    // Only this input in the folder: a URI naming the previous one would make runs differ.
    std::error_code ec;
    for (const char* name : {"input.glb", "input.gltf"})
        fs::remove(dir / name, ec);
    auto scene = loadGltf(writeInput(dir, gltfInputName(data, size), data, size));
    if (!scene) return scene.error();
    return {};
}

Result<void> loadExrInput(const fs::path& dir, const uint8_t* data, size_t size) {
    LatLongLimits limits;
    limits.maxTexels = kFuzzMaxTexels;
    auto map = loadLatLongMap(writeInput(dir, "input.exr", data, size), limits);
    if (!map) return map.error();
    return {};
}

Result<void> loadHdrInput(const fs::path& dir, const uint8_t* data, size_t size) {
    LatLongLimits limits;
    limits.maxTexels = kFuzzMaxTexels;
    auto map = loadLatLongMap(writeInput(dir, "input.hdr", data, size), limits);
    if (!map) return map.error();
    return {};
}

std::string errorContractViolation(const std::string& message) {
    if (message.empty()) return "the error message is empty";
    const size_t newline = message.find_first_of("\r\n");
    if (newline != std::string::npos)
        return "the error message has a line break at byte " + std::to_string(newline) + " of " +
               std::to_string(message.size());
    return {};
}

} // namespace penumbra::fuzz
