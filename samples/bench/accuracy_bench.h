// penumbra-bench accuracy: what accuracy costs in time. Renders a converged reference of a
// scene (reference quality, many samples), then sweeps each knob: spp for every quality
// level, light sampling (material samples, light samples, MIS) and environment strategy
// (uniform, table, sphere); max depth 1..8 (bias against time); depth of field (thin lens,
// circle-of-confusion gather); BRDF model; normal strategy; BVH quality. Each point is
// averaged over several seeds: wall time, GPU time per pass, rays traced, RMSE and relMSE
// against the reference (with their spread), efficiency 1 / (relMSE x seconds). Then what
// each skipped effect saves: the same frame with it forced on over neutral input.
// Writes accuracy.csv, accuracy.json and SVG charts (error against time, time to relMSE
// 1e-2, per-effect cost) to --out. --vs-mitsuba DIR compares with Mitsuba 3's renders of the
// shared-material scenes (scripts/mitsuba-reference.sh writes DIR).
#pragma once

#include <cstdint>
#include <string>

#include "penumbra/error.h"

namespace penumbra::bench {

struct AccuracyBenchOptions {
    std::string scene; // a glTF file; empty: the built-in demo scene
    std::string out = "out/accuracy";
    bool shortMode = false; // tiny image, few points: the ctest run
    bool check = false;     // exit 1 unless every spp curve is monotone within noise
    uint32_t seeds = 0;     // per point; 0: 3 (2 in short mode)
    std::string vsMitsuba;  // a folder of <scene>/mitsuba.json
    std::string device;
};

// 0 when everything ran (and, with check, the curves are monotone), 1 when a check failed.
Result<int> runAccuracyBench(const AccuracyBenchOptions& o);

} // namespace penumbra::bench
