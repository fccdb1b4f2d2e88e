// penumbra-bench passes: what a frame of the demo scene costs in raster quality, per pass on
// the GPU (timestamp queries) and as CPU wall clock, at 640x360 and 1280x720, one sample per
// pixel; the fastest of several frames of one PreparedScene, the display image read back (an
// interactive frame); the one-time scene preparation is shown apart.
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
