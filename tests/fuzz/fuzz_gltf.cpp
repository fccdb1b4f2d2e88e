// libFuzzer target for the glTF path: the bytes become input.glb (GLB magic "glTF") or
// input.gltf (JSON) in a per-process scratch folder, and penumbra::loadGltf reads them.
// A crash, leak, UB or an error message that is not one line is a finding (README.md).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    penumbra::fuzz::requireCleanResult(penumbra::fuzz::loadGltfInput(penumbra::fuzz::targetScratchDir(), data, size));
    return 0;
}
