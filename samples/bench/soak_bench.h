// penumbra-bench soak: long runs through the public API. Accumulation: one PreparedScene of the
// demo, thousands of 1-sample frames folded into one running mean, with resident memory flat
// after a warm-up, spp, path counters and GPU timings consistent on every frame, and the final
// mean bit-equal to one frame of all the samples (no drift) and within a few standard errors of
// an independent render. Loads: the demo scene (and a small glTF) prepared, rendered once and
// destroyed hundreds of times, memory flat. Prints every figure and a PASS/FAIL line per check.
#pragma once

#include <cstdint>
#include <string>

#include "penumbra/error.h"
#include "penumbra/settings.h"

namespace penumbra::bench {

struct SoakBenchOptions {
    uint32_t frames = 2000; // accumulated 1-sample frames; 0 skips the accumulation phase
    uint32_t loads = 200;   // prepare, render, destroy; 0 skips the load phase
    uint32_t width = 64;    // small: 2000 path-traced frames in a few minutes on lavapipe
    uint32_t height = 48;
    Quality quality = Quality::Reference; // the path tracer's counters are the ones that can overflow
    std::string gltf;                     // loaded too in the load phase; empty: tests/data/gltf/emissive_quad.gltf
    std::string device;
};

// 0 when every check passed, 1 when one failed; an Error when rendering itself failed.
Result<int> runSoakBench(const SoakBenchOptions& o);

} // namespace penumbra::bench
