// Bounded reads and atomic writes.
#include "io/file_util.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>

namespace penumbra::io {

namespace fs = std::filesystem;

Result<std::vector<uint8_t>> readFile(const fs::path& path, uint64_t maxBytes) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return badInput(path.string() + ": is a folder, not a file");
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return badInput(path.string() + ": cannot open (" + std::strerror(errno) + ")");
    std::vector<uint8_t> data;
    uint8_t chunk[1 << 16];
    size_t n;
    while ((n = std::fread(chunk, 1, sizeof(chunk), f)) > 0) {
        if (data.size() + n > maxBytes) {
            std::fclose(f);
            return badInput(path.string() + ": larger than the limit of " + std::to_string(maxBytes >> 20) + " MiB");
        }
        data.insert(data.end(), chunk, chunk + n);
    }
    const bool failed = std::ferror(f);
    std::fclose(f);
    if (failed) return badInput(path.string() + ": read error");
    return data;
}

Result<void> writeAtomically(const fs::path& path, const std::function<Result<void>(const fs::path&)>& write) {
    fs::path temp = path;
    temp += ".tmp-" + std::to_string(::getpid());
    Result<void> r = write(temp);
    std::error_code ec;
    if (r.ok()) {
        fs::rename(temp, path, ec);
        if (ec) r = renderFailure(path.string() + ": cannot write (" + ec.message() + ")");
    }
    if (!r.ok()) fs::remove(temp, ec);
    return r;
}

Result<void> writeBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return badInput(path.string() + ": cannot create (" + std::strerror(errno) + ")");
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) return renderFailure(path.string() + ": write failed (disk full?)");
    return {};
}

} // namespace penumbra::io
