// penumbra-bench passes: what a raster-quality frame costs, per pass on the GPU (timestamp
// queries) and as CPU wall clock, one sample per pixel; the fastest of several frames of one
// PreparedScene, the display image read back (an interactive frame); the one-time scene
// preparation is shown apart. By default the demo scene at 640x360 and 1280x720; --scene,
// --env, --width and --height make it any glTF scene, environment and size.
//
// --vs-filament DIR: the same frame against Google Filament's, as scripts/filament-reference.sh
// recorded it in DIR/filament.json (scene, environment, size, camera, tone mapping, frame
// times): Penumbra's frame time, Filament's and their ratio, and the two images side by side
// (DIR/penumbra_vs_filament.png) for a person to compare.
#pragma once

#include <cstdint>
#include <string>

#include "penumbra/error.h"

namespace penumbra::bench {

struct PassesBenchOptions {
    uint32_t frames = 5;
    bool framesGiven = false; // --vs-filament: else as many frames as Filament's run timed
    std::string device;
    std::string scene;              // a glTF file; empty: the demo scene
    std::string env;                // a lat-long map replacing the scene's environment; empty: the scene's
    uint32_t width = 0, height = 0; // 0: 640x360 and 1280x720
    std::string vsFilament;         // a folder written by scripts/filament-reference.sh
    // Callgrind's instrumentation on for the timed frames only (after one untimed frame per
    // size): instruction counts that do not depend on the machine's load.
    bool callgrind = false;
};

Result<void> runPassesBench(const PassesBenchOptions& o);

} // namespace penumbra::bench
