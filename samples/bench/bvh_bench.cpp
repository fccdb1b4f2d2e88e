// The BVH benchmark (see bvh_bench.h). Every time is wall clock, the fastest of `repeat`
// runs: the machine may be shared, and the fastest run is the one least disturbed.
#include "bvh_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>

#include <sys/resource.h>

#include "accel/bvh_flatten.h"
#include "bench_scene.h"
#include "bvh_trace.comp.spv.h"
#include "embree_reference.h"
#include "render/bvh_trace_kernel.h"
#include "vk/context.h"

namespace penumbra::bench {

namespace {

struct Row {
    uint32_t triangles = 0;
    accel::BvhStats ours, embree;
    double flattenMs = 0.0, bytesPerTriangle = 0.0, commitMs = 0.0;
    std::string skipped;                                     // why there is no device traversal
    size_t rays[2] = {0, 0};                                 // coherent, incoherent
    double deviceMs[2] = {0, 0}, embreeMs[2] = {0, 0};       // fastest run, wall clock
    double deviceCpuMs[2] = {0, 0}, embreeCpuMs[2] = {0, 0}; // least CPU time (all threads) of a run
    double agreement[2] = {0, 0};                            // fraction of rays with the same hit as Embree
};

struct Device {
    std::unique_ptr<vk::Context> ctx;
    std::unique_ptr<vk::MemoryAllocator> alloc;
    vk::Submitter submitter;
    render::BvhTraceKernel kernel;
};

Result<std::unique_ptr<Device>> createDevice(const std::string& override) {
    auto d = std::make_unique<Device>();
    auto ctx = vk::Context::create({vk::validationRequestedByEnvironment(), override});
    PENUMBRA_TRY(ctx);
    d->ctx = std::move(*ctx);
    d->alloc = std::make_unique<vk::MemoryAllocator>(d->ctx->physicalDevice(), d->ctx->device());
    PENUMBRA_ASSIGN(d->submitter, vk::Submitter::create(*d->ctx));
    PENUMBRA_ASSIGN(d->kernel, render::BvhTraceKernel::create(*d->ctx, PENUMBRA_SPIRV(kSpirv_bvh_trace_comp)));
    return d;
}

double processCpuMs();
void keepLeast(double& best, double value, uint32_t run);

// Same hit or miss as Embree, at the same distance (1e-4 relative: the two triangle tests differ).
double agreement(const std::vector<gpu::BvhHitGpu>& a, const std::vector<gpu::BvhHitGpu>& b) {
    size_t same = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        const bool hitA = a[i].triangle != gpu::kBvhNoHit, hitB = b[i].triangle != gpu::kBvhNoHit;
        same += hitA == hitB && (!hitA || std::abs(a[i].t - b[i].t) <= 1e-4f * b[i].t);
    }
    return a.empty() ? 1.0 : double(same) / double(a.size());
}

Result<void> buildBoth(const scene::TriangleMesh& mesh, const BvhBenchOptions& o, const EmbreeDevice* embree, Row& row,
                       accel::Bvh& ours) {
    accel::BvhBuildOptions build;
    build.threads = o.threads;
    for (uint32_t r = 0; r < o.repeat; ++r) {
        auto bvh = accel::buildBvh(mesh.positions, mesh.indices, build);
        PENUMBRA_TRY(bvh);
        if (r == 0 || bvh->stats.buildMs < ours.stats.buildMs) ours = std::move(*bvh);
        if (!embree) continue;
        auto e = embreeBuildBvh(*embree, mesh, build);
        PENUMBRA_TRY(e);
        if (r == 0 || e->tree.stats.buildMs < row.embree.buildMs) row.embree = e->tree.stats;
    }
    row.ours = ours.stats;
    return {};
}

// Fastest of `repeat` traces on the device and with Embree (unless `scene` is null); keeps the device's hits.
Result<std::vector<gpu::BvhHitGpu>> traceBoth(Device& d, const render::GpuBvh& gpuBvh, const EmbreeScene* scene,
                                              const std::vector<gpu::BvhRayGpu>& rays, uint32_t threads,
                                              uint32_t repeat, Row& row, int kind) {
    std::vector<gpu::BvhHitGpu> deviceHits, embreeHits(rays.size());
    row.rays[kind] = rays.size();
    for (uint32_t r = 0; r < repeat; ++r) {
        double cpu0 = processCpuMs();
        auto t = d.kernel.run(*d.ctx, *d.alloc, d.submitter, gpuBvh, rays, false);
        PENUMBRA_TRY(t);
        keepLeast(row.deviceCpuMs[kind], processCpuMs() - cpu0, r);
        if (t->stackOverflows) return renderFailure("BVH trace reported a stack overflow");
        keepLeast(row.deviceMs[kind], t->ms, r);
        deviceHits = std::move(t->hits);
        if (!scene) continue;
        cpu0 = processCpuMs();
        keepLeast(row.embreeMs[kind], scene->intersect(rays, embreeHits, threads), r);
        keepLeast(row.embreeCpuMs[kind], processCpuMs() - cpu0, r);
    }
    if (scene) row.agreement[kind] = agreement(deviceHits, embreeHits);
    return deviceHits;
}

Result<Row> benchSize(uint32_t triangles, const BvhBenchOptions& o, Device& d, const EmbreeDevice* embree,
                      std::FILE* hitsOut) {
    Row row;
    const scene::TriangleMesh mesh = makeBenchMesh(triangles);
    row.triangles = mesh.triangleCount();
    accel::Bvh bvh;
    PENUMBRA_TRY(buildBoth(mesh, o, embree, row, bvh));
    const accel::FlatBvhBytes bytes = accel::flatBytes(bvh);
    row.bytesPerTriangle = double(bytes.total()) / row.triangles;
    if (auto fits = render::checkBvhFits(*d.ctx, bytes); !fits) {
        row.skipped = fits.error().message;
        return row;
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto flat = accel::flattenBvh(bvh, mesh.positions, mesh.indices);
    PENUMBRA_TRY(flat);
    row.flattenMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    auto gpuBvh = render::GpuBvh::upload(*d.ctx, *d.alloc, d.submitter, *flat);
    PENUMBRA_TRY(gpuBvh);
    std::optional<EmbreeScene> scene;
    if (embree) {
        auto created = EmbreeScene::create(*embree, mesh);
        PENUMBRA_TRY(created);
        row.commitMs = created->commitMs;
        scene.emplace(std::move(*created));
    }
    const EmbreeScene* reference = scene ? &*scene : nullptr;
    const std::vector<gpu::BvhRayGpu> primary = primaryRays(o.width, o.height);
    auto hits = traceBoth(d, *gpuBvh, reference, primary, o.threads, o.repeat, row, 0);
    PENUMBRA_TRY(hits);
    const std::vector<gpu::BvhRayGpu> bounces = bounceRays(mesh, primary, *hits, 99);
    auto bounceHits = traceBoth(d, *gpuBvh, reference, bounces, o.threads, o.repeat, row, 1);
    PENUMBRA_TRY(bounceHits);
    if (hitsOut) {
        std::fwrite(hits->data(), sizeof(gpu::BvhHitGpu), hits->size(), hitsOut);
        std::fwrite(bounceHits->data(), sizeof(gpu::BvhHitGpu), bounceHits->size(), hitsOut);
    }
    return row;
}

// CPU time of all this process's threads (lavapipe's workers included), milliseconds.
double processCpuMs() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return (double(u.ru_utime.tv_sec) + double(u.ru_stime.tv_sec)) * 1e3 +
           (double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_usec)) * 1e-3;
}

void keepLeast(double& best, double value, uint32_t run) {
    if (run == 0 || value < best) best = value;
}

double mrays(size_t rays, double ms) {
    return ms > 0.0 ? double(rays) / ms / 1e3 : 0.0;
}

// a / b, 0 without a b (Embree skipped).
double ratio(double a, double b) {
    return b > 0.0 ? a / b : 0.0;
}

void printTables(const std::vector<Row>& rows, const std::string& device, uint32_t threads) {
    std::printf("\nBuild (binary BVH, binned SAH, leaves <= 4, traversal:intersection cost 1:1; %u CPU threads; "
                "fastest run)\n",
                threads);
    std::printf("%10s | %9s %8s %7s %9s %5s %6s | %9s %8s %7s %9s %5s | %7s %7s\n", "triangles", "build ms", "Mtris/s",
                "SAH", "nodes", "depth", "B/tri", "Embree ms", "Mtris/s", "SAH", "nodes", "depth", "build x", "SAH x");
    for (const Row& r : rows)
        std::printf("%10u | %9.1f %8.2f %7.3f %9u %5u %6.1f | %9.1f %8.2f %7.3f %9u %5u | %7.2f %7.3f\n", r.triangles,
                    r.ours.buildMs, r.triangles / r.ours.buildMs / 1e3, r.ours.sahCost, r.ours.nodeCount,
                    r.ours.maxDepth, r.bytesPerTriangle, r.embree.buildMs, ratio(r.triangles, r.embree.buildMs) / 1e3,
                    r.embree.sahCost, r.embree.nodeCount, r.embree.maxDepth, ratio(r.ours.buildMs, r.embree.buildMs),
                    ratio(r.ours.sahCost, r.embree.sahCost));
    std::printf("\nClosest-hit traversal, Mrays/s: %s vs Embree rtcIntersect1 on %u CPU threads (fastest run)\n",
                device.c_str(), threads);
    std::printf("%10s | %8s %8s | %9s %9s | %9s %9s | %7s %7s | %7s %7s\n", "triangles", "coh rays", "inc rays",
                "dev coh", "dev inc", "Embree coh", "Embree inc", "coh x", "inc x", "agree c", "agree i");
    for (const Row& r : rows) {
        if (!r.skipped.empty()) {
            std::printf("%10u | not traced: %s\n", r.triangles, r.skipped.c_str());
            continue;
        }
        const double dc = mrays(r.rays[0], r.deviceMs[0]), di = mrays(r.rays[1], r.deviceMs[1]);
        const double ec = mrays(r.rays[0], r.embreeMs[0]), ei = mrays(r.rays[1], r.embreeMs[1]);
        std::printf("%10u | %8zu %8zu | %9.2f %9.2f | %9.2f %9.2f | %7.3f %7.3f | %6.2f%% %6.2f%%\n", r.triangles,
                    r.rays[0], r.rays[1], dc, di, ec, ei, ratio(dc, ec), ratio(di, ei), 100.0 * r.agreement[0],
                    100.0 * r.agreement[1]);
    }
    std::printf("\nThe same per CPU-second (all threads: robust when other work shares the cores)\n");
    std::printf("%10s | %9s %9s | %9s %9s | %7s %7s\n", "triangles", "dev coh", "dev inc", "Embree coh", "Embree inc",
                "coh x", "inc x");
    for (const Row& r : rows) {
        if (!r.skipped.empty()) continue;
        const double dc = mrays(r.rays[0], r.deviceCpuMs[0]), di = mrays(r.rays[1], r.deviceCpuMs[1]);
        const double ec = mrays(r.rays[0], r.embreeCpuMs[0]), ei = mrays(r.rays[1], r.embreeCpuMs[1]);
        std::printf("%10u | %9.2f %9.2f | %9.2f %9.2f | %7.3f %7.3f\n", r.triangles, dc, di, ec, ei, ratio(dc, ec),
                    ratio(di, ei));
    }
    std::printf("\nTargets: build x <= 1.5, SAH x <= 1.05, traversal x >= 0.3 (device rate / Embree rate)\n");
}

} // namespace

Result<void> runBvhBench(const BvhBenchOptions& options) {
    BvhBenchOptions o = options;
    if (o.threads == 0) o.threads = std::max(1u, std::thread::hardware_concurrency());
    auto device = createDevice(o.device);
    PENUMBRA_TRY(device);
    std::optional<EmbreeDevice> embreeDevice;
    if (!o.deviceOnly) {
        embreeDevice.emplace(o.threads);
        PENUMBRA_TRY(embreeDevice->check("rtcNewDevice"));
    }
    const EmbreeDevice* embree = embreeDevice ? &*embreeDevice : nullptr;
    const std::string deviceName = (*device)->ctx->deviceInfo().name;
    std::printf("penumbra-bench bvh: device %s, %u CPU threads, Embree %d.%d.%d, %ux%u primary rays\n",
                deviceName.c_str(), o.threads, RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, o.width,
                o.height);
    std::FILE* hitsOut = nullptr;
    if (!o.hitsFile.empty() && !(hitsOut = std::fopen(o.hitsFile.c_str(), "wb")))
        return badInput("penumbra-bench bvh: cannot write " + o.hitsFile);
    std::vector<Row> rows;
    for (uint32_t n : o.sizes) {
        auto row = benchSize(n, o, **device, embree, hitsOut);
        PENUMBRA_TRY(row);
        std::printf("  %u triangles: built in %.1f ms (Embree %.1f ms, scene commit %.1f ms), flattened in %.1f ms\n",
                    row->triangles, row->ours.buildMs, row->embree.buildMs, row->commitMs, row->flattenMs);
        std::fflush(stdout);
        rows.push_back(std::move(*row));
    }
    if (hitsOut && std::fclose(hitsOut) != 0) return renderFailure("penumbra-bench bvh: cannot write " + o.hitsFile);
    printTables(rows, deviceName, o.threads);
    return {};
}

} // namespace penumbra::bench
