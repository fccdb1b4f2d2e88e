// File helpers shared by the image readers and writers: bounded whole-file reads and
// atomic writes (temporary file in the same folder, then rename).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "penumbra/error.h"

namespace penumbra::io {

Result<std::vector<uint8_t>> readFile(const std::filesystem::path& path, uint64_t maxBytes);
// Calls `write(tempPath)`, then renames tempPath to `path`; removes tempPath on any failure.
Result<void> writeAtomically(const std::filesystem::path& path,
                             const std::function<Result<void>(const std::filesystem::path&)>& write);
Result<void> writeBytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);

} // namespace penumbra::io
