// penumbra-bench pt: what path tracing the demo scene costs. Frame time and samples per
// second at 640x360, one sample per pixel, depth 4, in hybrid quality (the demo's camera as a
// pinhole, so paths start at the G-buffer) and in reference quality (its lens: camera rays
// traced); then, at 160x90 against a 1024-sample reference-quality image, the wall time each
// sampling strategy needs to bring the relMSE under 1e-2 (samples doubled until it does).
#pragma once

#include <cstdint>
#include <string>

#include "penumbra/error.h"

namespace penumbra::bench {

struct PtBenchOptions {
    uint32_t frames = 3;
    bool converge = true; // the relMSE part (about half a minute on 2 cores)
    std::string device;
};

Result<void> runPtBench(const PtBenchOptions& o);

} // namespace penumbra::bench
