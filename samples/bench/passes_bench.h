// penumbra-bench passes: what a frame of the demo scene costs in raster quality, per pass on
// the GPU (timestamp queries) and as CPU wall clock, at 640x360 and 1280x720, one sample per
// pixel; the fastest of several frames. The renderer still prepares the scene (upload and
// environment cubes) on every render() call, so that cost is shown apart from the frame.
#pragma once

#include <cstdint>
#include <string>

#include "penumbra/error.h"

namespace penumbra::bench {

struct PassesBenchOptions {
    uint32_t frames = 5;
    std::string device;
};

Result<void> runPassesBench(const PassesBenchOptions& o);

} // namespace penumbra::bench
