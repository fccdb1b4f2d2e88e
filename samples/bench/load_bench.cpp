// penumbra-bench load (see load_bench.h).
#include "load_bench.h"

#include <chrono>
#include <cstdio>
#include <sys/resource.h>

#include "accel/bvh.h"
#include "accel/bvh_flatten.h"
#include "penumbra/gltf.h"
#include "scene/world_triangles.h"

namespace penumbra::bench {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double peakRssMiB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
}

} // namespace

Result<void> runLoadBench(const std::string& path) {
    auto t0 = std::chrono::steady_clock::now();
    auto scene = loadGltf(path);
    PENUMBRA_TRY(scene);
    const double loadMs = msSince(t0);
    const double loadRss = peakRssMiB();
    t0 = std::chrono::steady_clock::now();
    const WorldTriangles w = flattenTriangles(*scene);
    const double flattenMs = msSince(t0);
    t0 = std::chrono::steady_clock::now();
    auto bvh = accel::buildBvh(w.positions, w.indices);
    PENUMBRA_TRY(bvh);
    const double buildMs = msSince(t0);
    t0 = std::chrono::steady_clock::now();
    auto flat = accel::flattenBvh(*bvh, w.positions, w.indices);
    PENUMBRA_TRY(flat);
    const double gpuLayoutMs = msSince(t0);
    const size_t triangles = w.indices.size() / 3;
    std::printf("%s: %zu triangles, %zu vertices\n", path.c_str(), triangles, w.positions.size());
    std::printf("  load + validate   %8.1f ms   (peak RSS after load %.0f MiB)\n", loadMs, loadRss);
    std::printf("  world triangles   %8.1f ms\n", flattenMs);
    std::printf("  BVH build         %8.1f ms   (%.2f Mtris/s, SAH %.3f, %u nodes, depth %u)\n", buildMs,
                double(triangles) / buildMs * 1e-3, bvh->stats.sahCost, bvh->stats.nodeCount, bvh->stats.maxDepth);
    std::printf("  GPU layout        %8.1f ms\n", gpuLayoutMs);
    std::printf("  total             %8.1f ms   peak RSS %.0f MiB\n", loadMs + flattenMs + buildMs + gpuLayoutMs,
                peakRssMiB());
    return {};
}

} // namespace penumbra::bench
