// libFuzzer target for the EXR path: the bytes become input.exr in a per-process scratch
// folder, and penumbra::loadLatLongMap (readExr, then the non-finite texel repair) reads them.
// A crash, leak, UB or an error message that is not one line is a finding (README.md).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    penumbra::fuzz::requireCleanResult(penumbra::fuzz::loadExrInput(penumbra::fuzz::targetScratchDir(), data, size));
    return 0;
}
