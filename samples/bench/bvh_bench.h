// `penumbra-bench bvh`: for each mesh size, build time, SAH cost, nodes and bytes per
// triangle of accel::buildBvh and of Embree's rtcBuildBVH (same kind of tree), then closest-
// hit traversal of coherent and incoherent rays on the Vulkan device against Embree's
// rtcIntersect1 on the CPU, and the ratios against the targets. Prints tables.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "penumbra/error.h"

namespace penumbra::bench {

struct BvhBenchOptions {
    std::vector<uint32_t> sizes{10000, 100000, 1000000, 4000000}; // triangles per mesh
    uint32_t width = 512, height = 512;                           // primary rays
    uint32_t repeat = 3;                                          // runs per measurement; the fastest counts
    uint32_t threads = 0;                                         // CPU threads, both sides; 0: all cores
    std::string device;                                           // Vulkan device override
    std::string hitsFile;    // if set: every device hit (BvhHitGpu, sizes then coherent, incoherent), to compare builds
    bool deviceOnly = false; // no Embree: the device's build and traces alone (instruction counts under callgrind)
};

Result<void> runBvhBench(const BvhBenchOptions& options);

} // namespace penumbra::bench
