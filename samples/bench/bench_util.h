// Small helpers the benchmarks share: wall-clock milliseconds and a pass's GPU time.
#pragma once

#include <chrono>

#include "penumbra/timings.h"

namespace penumbra::bench {

inline double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The GPU milliseconds of the pass called `name` in `t` (0 when it did not run).
inline double passMs(const FrameTimings& t, const char* name) {
    for (const PassTiming& p : t.passes)
        if (p.name == name) return p.gpuMs;
    return 0.0;
}

} // namespace penumbra::bench
