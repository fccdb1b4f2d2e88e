// penumbra-bench soak (see soak_bench.h): the accumulation phase, the load phase, and the
// checks each prints as a PASS/FAIL line.
#include "soak_bench.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <vector>

#include "bench_util.h"
#include "core/process_memory.h"
#include "penumbra/gltf.h"
#include "penumbra/renderer.h"
#include "vk/context.h"

namespace penumbra::bench {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kMaxGrowthPercent = 1.0;  // resident-set growth allowed after the warm-up
constexpr uint32_t kCheckpointEvery = 250; // frames between radiance read-backs (and RSS lines)
constexpr uint32_t kLoadLineEvery = 50;    // loads between RSS lines
// RSS is compared by its floor, the least reading over a window: lavapipe holds a transient
// block (about 17 MiB in raster quality) for several frames at a time, which a single reading
// may or may not catch; a leak raises the floor too.
constexpr size_t kFrameWindow = 25;       // frames
constexpr size_t kLoadWindow = 5;         // loads
constexpr uint32_t kIndependentSpp = 256; // the independent render the running mean is compared with
constexpr double kMaxZ = 4.0;             // standard errors the two image means may differ by
// A pass's GPU time lies inside the render call that waited for it; a wrapped or garbage
// timestamp difference would not. Slack for the two clocks' granularity, ms.
constexpr double kTimingSlackMs = 1.0;

// Bytes malloc has handed out and not had back (main arena and mmapped blocks; the driver's
// worker threads use other arenas): a diagnostic beside the RSS, which pages already touched hide.
double heapBytes() {
#if defined(__GLIBC__)
    const struct mallinfo2 m = mallinfo2();
    return double(m.uordblks) + double(m.hblkhd);
#else
    return 0.0;
#endif
}

// PASS/FAIL lines; any FAIL makes the exit code 1.
class Checks {
public:
    __attribute__((format(printf, 4, 5))) void expect(bool ok, const char* what, const char* format, ...) {
        char detail[512];
        va_list args;
        va_start(args, format);
        std::vsnprintf(detail, sizeof detail, format, args);
        va_end(args);
        std::printf("  %s  %s: %s\n", ok ? "PASS" : "FAIL", what, detail);
        ++m_count;
        m_failures += ok ? 0 : 1;
    }
    int count() const { return m_count; }
    int failures() const { return m_failures; }

private:
    int m_count = 0;
    int m_failures = 0;
};

// The least of the `window` readings up to `last` (1-based, inclusive).
double floorOf(const std::vector<double>& readings, size_t last, size_t window) {
    const size_t first = last > window ? last - window : 0;
    return *std::min_element(readings.begin() + ptrdiff_t(first), readings.begin() + ptrdiff_t(last));
}

void expectFlat(Checks& c, const char* what, double warm, double end, size_t window, const char* unit) {
    const double pct = 100.0 * (end - warm) / warm;
    c.expect(pct < kMaxGrowthPercent, what,
             "RSS floor (least of %zu %s) %.2f MiB after the warm-up, %.2f MiB at the end: %+.3f MiB (%+.3f%%; "
             "bound %.0f%%)",
             window, unit, warm / kMiB, end / kMiB, (end - warm) / kMiB, pct, kMaxGrowthPercent);
}

// The image mean of (r + g + b) / 3 over all pixels, and its standard error from the variance of
// one sample (RenderOutput::variance) over `spp` samples. A pixel's channels are correlated, so
// the variance of their mean is bounded by the square of their standard deviations' mean.
struct ImageMean {
    double mean = 0.0, standardError = 0.0;
};

ImageMean imageMean(const ImageF& mean, const ImageF& variance, uint32_t spp) {
    double sum = 0.0, var = 0.0;
    for (size_t i = 0; i < mean.pixelCount(); ++i) {
        const float* m = &mean.pixels[i * 4];
        sum += (double(m[0]) + m[1] + m[2]) / 3.0;
        if (variance.pixels.empty()) continue;
        const float* v = &variance.pixels[i * 4];
        const double sd = (std::sqrt(double(v[0])) + std::sqrt(double(v[1])) + std::sqrt(double(v[2]))) / 3.0;
        var += sd * sd / spp;
    }
    const double n = double(mean.pixelCount());
    return {sum / n, std::sqrt(var) / n};
}

bool sameBits(const ImageF& a, const ImageF& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// Per pass over all frames: GPU ms per frame (its runs summed) and runs per frame.
struct PassSpread {
    double minMs = std::numeric_limits<double>::infinity(), maxMs = 0.0, sumMs = 0.0;
    unsigned minRuns = ~0u, maxRuns = 0;
    uint32_t frames = 0;
};

// What the accumulation frames showed, frame by frame.
struct FrameLog {
    std::map<std::string, PassSpread> passes;
    double maxGpuOverWallMs = -1e30; // the largest GPU total minus the frame's wall time
    double wallMs = 0.0, maxFrameMs = 0.0;
    uint32_t badTimings = 0, firstBadTiming = 0; // non-finite, negative or outside the frame
    uint32_t badSpp = 0, firstBadSpp = 0;
    uint32_t badCounters = 0, firstBadCounter = 0; // not monotone, or inconsistent with paths
    uint64_t minRayStep = ~0ull, maxRayStep = 0;   // rays one frame (one sample per pixel) added
    PathStats paths;                               // the last frame's
    std::vector<double> rss;                       // after each frame, bytes
    double warmHeap = 0.0;
};

bool timingsValid(const FrameTimings& t, double wallMs) {
    auto ok = [&](double ms) { return std::isfinite(ms) && ms >= 0.0 && ms <= wallMs + kTimingSlackMs; };
    bool valid = ok(t.gpuTotalMs) && ok(t.renderMs) && ok(t.readbackMs) && ok(t.uploadMs);
    for (const PassTiming& p : t.passes)
        valid = valid && ok(p.gpuMs) && p.count > 0;
    return valid;
}

// A frame's counters `p` after the previous frame's `prev`: monotone, one path per pixel and sample, every
// reference-quality path at least its camera ray, at most maxDepth interactions, none rejected.
bool countersValid(const PathStats& p, const PathStats& prev, uint64_t paths, uint64_t pixels,
                   const RenderSettings& s) {
    bool ok = p.paths == paths && p.rays >= prev.rays && p.nodeVisits >= prev.nodeVisits &&
              p.interactions >= prev.interactions && p.interactions <= p.paths * s.maxDepth && p.rejected == 0;
    if (s.quality == Quality::Reference) ok = ok && p.rays - prev.rays >= pixels && p.rays >= p.paths;
    return ok;
}

void logFrame(FrameLog& log, const RenderOutput& out, uint32_t frame, double wallMs, const RenderSettings& s) {
    log.wallMs += wallMs;
    log.maxFrameMs = std::max(log.maxFrameMs, wallMs);
    if (!timingsValid(out.timings, wallMs) && log.badTimings++ == 0) log.firstBadTiming = frame;
    log.maxGpuOverWallMs = std::max(log.maxGpuOverWallMs, out.timings.gpuTotalMs - wallMs);
    for (const PassTiming& p : out.timings.passes) {
        PassSpread& spread = log.passes[p.name];
        spread.minMs = std::min(spread.minMs, p.gpuMs);
        spread.maxMs = std::max(spread.maxMs, p.gpuMs);
        spread.sumMs += p.gpuMs;
        spread.minRuns = std::min(spread.minRuns, p.count);
        spread.maxRuns = std::max(spread.maxRuns, p.count);
        ++spread.frames;
    }
    if (out.spp != frame && log.badSpp++ == 0) log.firstBadSpp = frame;
    if (s.quality == Quality::Raster) return;
    const uint64_t pixels = uint64_t(s.width) * s.height;
    if (!countersValid(out.paths, log.paths, pixels * frame, pixels, s) && log.badCounters++ == 0)
        log.firstBadCounter = frame;
    if (out.paths.rays >= log.paths.rays) {
        log.minRayStep = std::min(log.minRayStep, out.paths.rays - log.paths.rays);
        log.maxRayStep = std::max(log.maxRayStep, out.paths.rays - log.paths.rays);
    }
    log.paths = out.paths;
}

// `frames` 1-sample frames into one running mean; the radiance read back at the warm-up, every
// kCheckpointEvery frames and the last (read-backs keep the accumulation going). Returns the last.
Result<RenderOutput> accumulateFrames(Renderer& r, const PreparedScene& scene, RenderSettings s, uint32_t frames,
                                      uint32_t warmup, FrameLog& log) {
    std::printf("  %6s %6s %10s %10s %12s %9s %10s %14s\n", "frame", "spp", "RSS MiB", "heap MiB", "image mean",
                "frame ms", "GPU ms", "rays");
    RenderOutput last;
    for (uint32_t f = 1; f <= frames; ++f) {
        const bool checkpoint = f == warmup || f % kCheckpointEvery == 0 || f == frames;
        s.readBackRadiance = checkpoint;
        const auto t0 = std::chrono::steady_clock::now();
        auto out = r.render(scene, s);
        PENUMBRA_TRY(out);
        const double ms = msSince(t0);
        logFrame(log, *out, f, ms, s);
        log.rss.push_back(residentBytes());
        if (!checkpoint) continue;
        const double heap = heapBytes();
        if (f == warmup) log.warmHeap = heap;
        std::printf("  %6u %6u %10.2f %10.2f %12.6f %9.2f %10.3f %14llu%s\n", f, out->spp, log.rss.back() / kMiB,
                    heap / kMiB, imageMean(out->mean, {}, 1).mean, ms, out->timings.gpuTotalMs,
                    (unsigned long long)out->paths.rays, f == warmup ? "  (warm-up)" : "");
        if (f == frames) last = std::move(*out);
    }
    return last;
}

void reportTimings(Checks& c, const FrameLog& log, uint32_t frames) {
    std::printf("\n  GPU time per frame (each pass's runs summed), over %u frames:\n", frames);
    std::printf("  %-12s %10s %10s %10s %6s\n", "pass", "min ms", "mean ms", "max ms", "runs");
    for (const auto& [name, p] : log.passes)
        std::printf("  %-12s %10.4f %10.4f %10.4f %3u-%u\n", name.c_str(), p.minMs, p.sumMs / std::max(p.frames, 1u),
                    p.maxMs, p.minRuns, p.maxRuns);
    std::printf("  frame wall time: mean %.2f ms, max %.2f ms; total %.1f s\n", log.wallMs / frames, log.maxFrameMs,
                log.wallMs / 1000.0);
    c.expect(log.badTimings == 0, "timings finite, non-negative, inside the frame",
             "%u bad frame(s)%s; GPU total exceeds the frame's wall time by at most %+.3f ms (slack %.1f ms)",
             log.badTimings, log.badTimings ? (", first " + std::to_string(log.firstBadTiming)).c_str() : "",
             log.maxGpuOverWallMs, kTimingSlackMs);
}

void reportCounters(Checks& c, const FrameLog& log, const RenderSettings& s, uint32_t frames) {
    c.expect(log.badSpp == 0, "spp counts every frame", "%u frame(s) with spp != frame number%s", log.badSpp,
             log.badSpp ? (", first " + std::to_string(log.firstBadSpp)).c_str() : "");
    if (s.quality == Quality::Raster) return;
    const PathStats& p = log.paths;
    const uint64_t expected = uint64_t(s.width) * s.height * frames;
    std::printf("  paths %llu (%ux%u x %u), rays %llu, node visits %llu, interactions %llu, rejected %llu\n",
                (unsigned long long)p.paths, s.width, s.height, frames, (unsigned long long)p.rays,
                (unsigned long long)p.nodeVisits, (unsigned long long)p.interactions, (unsigned long long)p.rejected);
    std::printf("  per path: %.3f rays, %.2f node visits, %.3f interactions; rays per frame %llu..%llu\n",
                double(p.rays) / double(p.paths), double(p.nodeVisits) / double(p.paths),
                double(p.interactions) / double(p.paths), (unsigned long long)log.minRayStep,
                (unsigned long long)log.maxRayStep);
    // The per-pixel GPU counters are 32-bit: how many samples until a mean pixel's node visits wrap.
    const double visitsPerPixelSample = double(p.nodeVisits) / double(p.paths);
    std::printf("  a pixel's 32-bit node-visit counter wraps after about %.3g samples at this mean rate\n",
                4294967296.0 / visitsPerPixelSample);
    c.expect(log.badCounters == 0 && p.paths == expected, "path counters monotone and consistent",
             "paths %llu == %llu; %u inconsistent frame(s)%s", (unsigned long long)p.paths,
             (unsigned long long)expected, log.badCounters,
             log.badCounters ? (", first " + std::to_string(log.firstBadCounter)).c_str() : "");
}

// No drift: the accumulated mean against one frame of all its samples (the same bits, by
// RenderSettings::accumulate's contract) and against an independent render with another seed.
Result<void> compareFresh(Checks& c, Renderer& r, const RenderSettings& s, const RenderOutput& acc, uint32_t frames) {
    auto other = r.prepare(makeDemoScene()); // another PreparedScene: starts its own mean
    PENUMBRA_TRY(other);
    RenderSettings whole = s;
    whole.spp = frames;
    whole.readBackRadiance = true;
    auto t0 = std::chrono::steady_clock::now();
    auto one = r.render(*other, whole);
    PENUMBRA_TRY(one);
    std::printf("\n  one frame of %u samples: %.1f s\n", frames, msSince(t0) / 1000.0);
    const bool counters = one->paths.rays == acc.paths.rays && one->paths.nodeVisits == acc.paths.nodeVisits &&
                          one->paths.interactions == acc.paths.interactions && one->paths.paths == acc.paths.paths;
    const bool mean = sameBits(one->mean, acc.mean), variance = sameBits(one->variance, acc.variance),
               display = one->display.pixels == acc.display.pixels;
    c.expect(mean && variance && display, "no drift: frames of 1 sample == one frame of all",
             "%u x 1 sample against 1 x %u: mean %s, variance %s, display %s", frames, frames,
             mean ? "bit-equal" : "differs", variance ? "bit-equal" : "differs", display ? "equal" : "differs");
    c.expect(counters && one->spp == acc.spp, "counters equal one frame's", "spp %u / %u, rays %llu / %llu", acc.spp,
             one->spp, (unsigned long long)acc.paths.rays, (unsigned long long)one->paths.rays);

    RenderSettings independent = s;
    independent.accumulate = false;
    independent.spp = kIndependentSpp;
    independent.seed = s.seed + 1000;
    independent.readBackRadiance = true;
    auto ind = r.render(*other, independent);
    PENUMBRA_TRY(ind);
    const ImageMean a = imageMean(acc.mean, acc.variance, acc.spp);
    const ImageMean b = imageMean(ind->mean, ind->variance, kIndependentSpp);
    const double se = std::hypot(a.standardError, b.standardError), z = (a.mean - b.mean) / se;
    c.expect(std::abs(z) < kMaxZ, "running mean against an independent render",
             "%u spp %.6f +- %.6f, %u spp (seed %llu) %.6f +- %.6f: relative difference %+.4f%%, %.2f standard "
             "errors (bound %.0f, %.3f%% relative)",
             acc.spp, a.mean, a.standardError, kIndependentSpp, (unsigned long long)independent.seed, b.mean,
             b.standardError, 100.0 * (a.mean - b.mean) / b.mean, z, kMaxZ, 100.0 * kMaxZ * se / b.mean);
    return {};
}

// The frame both phases render: the options' size and quality, 1 sample. Hybrid quality goes
// through a pinhole: with the demo's open lens its paths would leave the camera as in reference
// quality, and the G-buffer they otherwise start from would not run.
RenderSettings soakSettings(const SoakBenchOptions& o) {
    RenderSettings s;
    s.width = o.width;
    s.height = o.height;
    s.quality = o.quality;
    s.spp = 1;
    if (o.quality == Quality::Hybrid) s.apertureRadius = 0.0f;
    return s;
}

Result<void> accumulationPhase(Checks& c, Renderer& r, const SoakBenchOptions& o) {
    auto scene = r.prepare(makeDemoScene());
    PENUMBRA_TRY(scene);
    RenderSettings s = soakSettings(o);
    s.seed = 1;
    s.accumulate = true;
    const uint32_t warmup = std::min(50u, std::max(1u, o.frames / 5));
    std::printf("\nAccumulation: %u frames of 1 sample, the demo scene at %ux%u, %s quality, depth %u; warm-up %u "
                "frames (scene prepared in %.1f ms)\n",
                o.frames, o.width, o.height, std::string(toString(o.quality)).c_str(), s.maxDepth, warmup,
                scene->prepareMs());
    FrameLog log;
    auto last = accumulateFrames(r, *scene, s, o.frames, warmup, log);
    PENUMBRA_TRY(last);
    const double endHeap = heapBytes();
    reportTimings(c, log, o.frames);
    reportCounters(c, log, s, o.frames);
    std::printf("  heap in use (main arena): %.2f MiB after the warm-up, %.2f MiB at the end (%+.3f MiB)\n",
                log.warmHeap / kMiB, endHeap / kMiB, (endHeap - log.warmHeap) / kMiB);
    const auto peak = std::max_element(log.rss.begin(), log.rss.end());
    std::printf("  RSS peak %.2f MiB at frame %td\n", *peak / kMiB, peak - log.rss.begin() + 1);
    expectFlat(c, "resident memory flat over the frames", floorOf(log.rss, warmup, kFrameWindow),
               floorOf(log.rss, o.frames, kFrameWindow), kFrameWindow, "frames");
    return compareFresh(c, r, s, *last, o.frames);
}

// One load: prepare `scene`, render one frame, destroy it. The display image goes to `first`
// on the first load; later loads must give the same bits.
Result<bool> loadOnce(Renderer& r, const Scene& scene, const RenderSettings& s, Image8& first, double& prepareMs,
                      double& renderMs) {
    auto prepared = r.prepare(scene);
    PENUMBRA_TRY(prepared);
    prepareMs += prepared->prepareMs();
    const auto t0 = std::chrono::steady_clock::now();
    auto out = r.render(*prepared, s);
    PENUMBRA_TRY(out);
    renderMs += msSince(t0);
    if (first.pixels.empty()) first = out->display;
    return first.pixels == out->display.pixels;
}

std::filesystem::path gltfPath(const SoakBenchOptions& o) {
#ifdef PENUMBRA_SOAK_GLTF
    if (o.gltf.empty()) return PENUMBRA_SOAK_GLTF;
#endif
    return o.gltf;
}

Result<void> loadPhase(Checks& c, Renderer& r, const SoakBenchOptions& o) {
    const std::filesystem::path gltf = gltfPath(o);
    const bool withGltf = !gltf.empty() && (!o.gltf.empty() || std::filesystem::exists(gltf));
    const uint32_t warmup = std::min(20u, std::max(1u, o.loads / 5));
    std::printf("\nLoads: %u times the demo scene%s%s prepared, rendered once at %ux%u (%s quality) and destroyed; "
                "warm-up %u loads\n",
                o.loads, withGltf ? " and " : " (no glTF found)", withGltf ? gltf.string().c_str() : "", o.width,
                o.height, std::string(toString(o.quality)).c_str(), warmup);
    RenderSettings s = soakSettings(o);
    s.readBackRadiance = false;
    Image8 firstDemo, firstGltf;
    double prepareMs = 0.0, renderMs = 0.0, gltfMs = 0.0;
    uint32_t differing = 0;
    std::vector<double> rss;
    const auto t0 = std::chrono::steady_clock::now();
    std::printf("  %6s %10s %10s %10s\n", "load", "RSS MiB", "heap MiB", "wall s");
    for (uint32_t i = 1; i <= o.loads; ++i) {
        auto same = loadOnce(r, makeDemoScene(), s, firstDemo, prepareMs, renderMs);
        PENUMBRA_TRY(same);
        differing += *same ? 0 : 1;
        if (withGltf) {
            const auto t1 = std::chrono::steady_clock::now();
            auto scene = loadGltf(gltf);
            PENUMBRA_TRY(scene);
            gltfMs += msSince(t1);
            auto sameGltf = loadOnce(r, *scene, s, firstGltf, prepareMs, renderMs);
            PENUMBRA_TRY(sameGltf);
            differing += *sameGltf ? 0 : 1;
        }
        rss.push_back(residentBytes());
        if (i == warmup || i % kLoadLineEvery == 0 || i == o.loads)
            std::printf("  %6u %10.2f %10.2f %10.1f%s\n", i, rss.back() / kMiB, heapBytes() / kMiB,
                        msSince(t0) / 1000.0, i == warmup ? "  (warm-up)" : "");
    }
    const double scenes = double(o.loads) * (withGltf ? 2 : 1);
    std::printf("  per scene: prepare %.2f ms, first frame %.2f ms", prepareMs / scenes, renderMs / scenes);
    if (withGltf) std::printf(", glTF parse %.3f ms", gltfMs / o.loads);
    std::printf("; total %.1f s\n", msSince(t0) / 1000.0);
    c.expect(differing == 0, "every load renders the first load's image", "%u differing frame(s)", differing);
    const double warm = floorOf(rss, warmup, kLoadWindow), end = floorOf(rss, o.loads, kLoadWindow);
    if (o.loads > warmup)
        std::printf("  RSS floor after the warm-up: %+.1f KiB per load\n", (end - warm) / 1024.0 / (o.loads - warmup));
    expectFlat(c, "resident memory flat over the loads", warm, end, kLoadWindow, "loads");
    return {};
}

} // namespace

Result<int> runSoakBench(const SoakBenchOptions& o) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0); // a long run's lines as they come, into a file or a pipe too
    const auto t0 = std::chrono::steady_clock::now();
    Checks c;
    bool validation = false;
    {
        auto renderer = Renderer::create({false, o.device});
        PENUMBRA_TRY(renderer);
        validation = renderer->validationEnabled();
        std::printf("penumbra-bench soak: device %s (%s); validation %s; RSS %.1f MiB at start\n",
                    renderer->device().name.c_str(), renderer->device().driver.c_str(), validation ? "on" : "off",
                    residentBytes() / kMiB);
        if (o.frames > 0) PENUMBRA_TRY(accumulationPhase(c, *renderer, o));
        if (o.loads > 0) PENUMBRA_TRY(loadPhase(c, *renderer, o));
        std::printf("\n");
    }
    // After the renderer has gone: destroying the device reports any object left behind.
    if (validation)
        c.expect(vk::processValidationMessageCount() == 0, "no validation messages, device shutdown included", "%zu",
                 vk::processValidationMessageCount());
    std::printf("\nsoak: %d checks, %d failed; wall time %.1f s\n", c.count(), c.failures(), msSince(t0) / 1000.0);
    return c.failures() == 0 ? 0 : 1;
}

} // namespace penumbra::bench
