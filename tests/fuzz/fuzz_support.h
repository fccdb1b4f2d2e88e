// The fuzz targets' bodies, shared with the regression test (fuzz_inputs_test.cpp) so that a
// committed input takes exactly the path it took under the fuzzer: the bytes are written to
// a file in a scratch folder (the loaders read files, not memory), then loaded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "penumbra/error.h"

namespace penumbra::fuzz {

// A fresh folder <$TMPDIR or /tmp>/penumbra-fuzz-XXXXXX for one process's inputs.
std::filesystem::path makeScratchDir();
void removeScratchDir(const std::filesystem::path& dir);
// The fuzz targets' scratch folder, made at LLVMFuzzerInitialize (fuzz_target.cpp).
const std::filesystem::path& targetScratchDir();

// "input.glb" when the bytes start with the GLB magic "glTF", else "input.gltf": the loader
// decides by the magic too, but a name with the right extension keeps messages honest.
const char* gltfInputName(const uint8_t* data, size_t size);

// Writes the bytes into `dir` and loads them with penumbra::loadGltf.
Result<void> loadGltfInput(const std::filesystem::path& dir, const uint8_t* data, size_t size);

// Writes the bytes to `dir`/input.exr and loads them with penumbra::loadLatLongMap, whose
// texel limit is lowered to kFuzzMaxTexels: the default (2 GiB as float RGBA) is a legitimate
// allocation over libFuzzer's RSS limit, and the limit check itself is the same code.
constexpr uint64_t kFuzzMaxTexels = uint64_t(1) << 24; // 256 MiB as float RGBA
Result<void> loadExrInput(const std::filesystem::path& dir, const uint8_t* data, size_t size);
// The same for a Radiance HDR: `dir`/input.hdr, the same limits.
Result<void> loadHdrInput(const std::filesystem::path& dir, const uint8_t* data, size_t size);

// The loaders' contract for an error: a non-empty message on one line. Returns what breaks
// it ("" when it holds).
std::string errorContractViolation(const std::string& message);

// For the fuzz targets: a loader's result that breaks the contract is a finding (abort, so
// libFuzzer saves the input). With PENUMBRA_FUZZ_VERBOSE set, prints every result. Defined in
// fuzz_target.cpp, which only the fuzz targets link.
void requireCleanResult(const Result<void>& result);

} // namespace penumbra::fuzz
