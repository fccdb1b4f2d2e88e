// libFuzzer target for the glTF path: the bytes become input.glb (GLB magic "glTF") or
// input.gltf (JSON) in a per-process scratch folder, and penumbra::loadGltf reads them.
// A crash, leak, UB or an error message that is not one line is a finding (README.md).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>

#include "fuzz_support.h"

namespace {
std::filesystem::path g_dir;
void removeDir() {
    penumbra::fuzz::removeScratchDir(g_dir);
}
} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    g_dir = penumbra::fuzz::makeScratchDir();
    std::atexit(removeDir);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    penumbra::fuzz::requireCleanResult(penumbra::fuzz::loadGltfInput(g_dir, data, size));
    return 0;
}
