// The resident set of this process (Linux /proc/self/statm's second field, in pages of the
// kernel's page size): what the soak benchmark and the memory tests watch.
#pragma once

#include <cstdio>

#include <unistd.h>

namespace penumbra {

// Bytes resident now; 0 where /proc is not readable.
inline double residentBytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0.0;
    unsigned long pages = 0, resident = 0;
    const int n = std::fscanf(f, "%lu %lu", &pages, &resident);
    std::fclose(f);
    return n == 2 ? double(resident) * double(sysconf(_SC_PAGESIZE)) : 0.0;
}

} // namespace penumbra
