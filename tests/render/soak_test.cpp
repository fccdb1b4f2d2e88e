// Long runs, shortened for ctest (`penumbra-bench soak` runs the full counts: 2000 frames, 200
// loads): 300 accumulated 1-sample frames keep resident memory flat, count spp and path
// counters consistently, keep GPU timings sane, and end bit-equal to one frame of 300 samples;
// 30 loads and unloads of the demo scene and a small glTF keep memory flat and render the same
// image every time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/process_memory.h"
#include "gpu_test.h"
#include "penumbra/gltf.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

constexpr double kMiB = 1024.0 * 1024.0;
// Growth allowed after the warm-up: 1% of a process of about 200 MiB (the validation layer
// included) is 2 MiB, well above what repeated readings of a flat run differ by (0 to 0.8 MiB).
constexpr double kMaxGrowthPercent = 1.0;

// The least of the `window` readings up to `last` (1-based, inclusive). Lavapipe holds a
// transient block (about 17 MiB in raster quality) for a few frames at a time, which one
// reading may or may not catch; a leak raises the floor as well.
double floorOf(const std::vector<double>& readings, size_t last, size_t window) {
    const size_t first = last > window ? last - window : 0;
    return *std::min_element(readings.begin() + ptrdiff_t(first), readings.begin() + ptrdiff_t(last));
}

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer keeps freed blocks resident in its quarantine (256 MB by default), so the
// resident set grows with every allocation however flat the program's own use is (measured:
// +27% over 250 accumulated frames). The asan build checks leaks with LeakSanitizer instead;
// the release build checks the resident set.
constexpr bool kResidentSetMeaningful = false;
#else
constexpr bool kResidentSetMeaningful = true;
#endif

::testing::AssertionResult flat(double warm, double end) {
    const double pct = 100.0 * (end - warm) / warm;
    auto r = pct < kMaxGrowthPercent || !kResidentSetMeaningful ? ::testing::AssertionSuccess()
                                                                : ::testing::AssertionFailure();
    if (!kResidentSetMeaningful) r << "(not checked under AddressSanitizer) ";
    return r << "RSS floor " << warm / kMiB << " MiB after the warm-up, " << end / kMiB
             << " MiB at the end: " << (end - warm) / kMiB << " MiB (" << pct << "%; bound " << kMaxGrowthPercent
             << "%)";
}

bool sameBits(const ImageF& a, const ImageF& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

bool timingsSane(const FrameTimings& t) {
    auto ok = [](double ms) { return std::isfinite(ms) && ms >= 0.0 && ms < 60000.0; }; // a wrapped tick is not
    bool sane = ok(t.gpuTotalMs) && ok(t.renderMs) && ok(t.readbackMs) && ok(t.uploadMs);
    for (const PassTiming& p : t.passes)
        sane = sane && ok(p.gpuMs) && p.count > 0;
    return sane;
}

class Soak : public test::GpuTest {};

// Loads `scene` and renders one frame `loads` times; returns RSS after each load and counts
// the frames that differ from the first load's.
void loadRepeatedly(uint32_t loads, Quality quality, std::vector<double>& rss, uint32_t& differing) {
    Renderer& r = test::renderer();
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.quality = quality;
    s.readBackRadiance = false;
    // A pinhole: with the demo's open lens hybrid paths leave the camera (as in reference quality),
    // not the G-buffer.
    if (quality == Quality::Hybrid) s.apertureRadius = 0.0f;
    std::vector<uint8_t> firstDemo, firstGltf;
    for (uint32_t i = 0; i < loads; ++i) {
        auto gltf = loadGltf(PENUMBRA_TEST_DATA_DIR "/gltf/emissive_quad.gltf");
        ASSERT_TRUE(gltf) << gltf.error().message;
        const Scene scenes[] = {makeDemoScene(), std::move(*gltf)};
        std::vector<uint8_t>* firsts[] = {&firstDemo, &firstGltf};
        for (size_t k = 0; k < 2; ++k) {
            auto prepared = r.prepare(scenes[k]);
            ASSERT_TRUE(prepared) << prepared.error().message;
            auto out = r.render(*prepared, s);
            ASSERT_TRUE(out) << out.error().message;
            if (firsts[k]->empty()) *firsts[k] = out->display.pixels;
            differing += *firsts[k] == out->display.pixels ? 0 : 1;
        } // the PreparedScene is destroyed here
        rss.push_back(residentBytes());
    }
}

constexpr uint32_t kLoads = 30, kLoadWarmup = 10, kLoadWindow = 5;

void expectLoadsFlat(Quality quality) {
    std::vector<double> rss;
    uint32_t differing = 0;
    ASSERT_NO_FATAL_FAILURE(loadRepeatedly(kLoads, quality, rss, differing));
    EXPECT_EQ(differing, 0u) << "a load rendered another image than the first";
    const double warm = floorOf(rss, kLoadWarmup, kLoadWindow), end = floorOf(rss, kLoads, kLoadWindow);
    std::printf("%s: RSS floor %.2f MiB after %u loads, %.2f MiB after %u (%+.1f KiB per load)\n",
                std::string(toString(quality)).c_str(), warm / kMiB, kLoadWarmup, end / kMiB, kLoads,
                (end - warm) / 1024.0 / (kLoads - kLoadWarmup));
    EXPECT_TRUE(flat(warm, end)) << "over " << kLoads - kLoadWarmup << " loads of two scenes";
}

} // namespace

// 300 frames of 1 sample into one running mean: spp counts every frame (read-backs at frame 50
// and 300 keep the accumulation going), the path counters only grow and stay consistent, the
// timings stay finite, memory stays flat, and the result is one frame of 300 samples to the bit.
TEST_F(Soak, AccumulatedFramesKeepMemoryFlatAndEqualOneFrame) {
    constexpr uint32_t kFrames = 300, kWarmup = 50;
    constexpr size_t kWindow = 25;
    Renderer& r = test::renderer();
    auto scene = r.prepare(makeDemoScene());
    ASSERT_TRUE(scene) << scene.error().message;
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.quality = Quality::Reference;
    s.seed = 3;
    s.accumulate = true;
    const uint64_t pixels = uint64_t(s.width) * s.height;
    std::vector<double> rss;
    RenderOutput last;
    PathStats prev;
    for (uint32_t f = 1; f <= kFrames; ++f) {
        s.readBackRadiance = f == kWarmup || f == kFrames;
        auto out = r.render(*scene, s);
        ASSERT_TRUE(out) << out.error().message;
        rss.push_back(residentBytes());
        ASSERT_EQ(out->spp, f) << "accumulation restarted";
        ASSERT_TRUE(timingsSane(out->timings)) << "frame " << f << ": GPU total " << out->timings.gpuTotalMs << " ms";
        const PathStats& p = out->paths;
        ASSERT_EQ(p.paths, pixels * f);
        ASSERT_GE(p.rays, prev.rays + pixels) << "frame " << f << ": every path traces its camera ray";
        ASSERT_GE(p.nodeVisits, prev.nodeVisits) << "frame " << f;
        ASSERT_GE(p.interactions, prev.interactions) << "frame " << f;
        ASSERT_LE(p.interactions, p.paths * s.maxDepth) << "frame " << f;
        ASSERT_EQ(p.rejected, 0u) << "frame " << f;
        prev = p;
        if (f == kFrames) last = std::move(*out);
    }
    const double warm = floorOf(rss, kWarmup, kWindow), end = floorOf(rss, kFrames, kWindow);
    std::printf("RSS floor %.2f MiB after %u frames, %.2f MiB after %u\n", warm / kMiB, kWarmup, end / kMiB, kFrames);
    EXPECT_TRUE(flat(warm, end)) << "over " << kFrames - kWarmup << " accumulated frames";

    auto other = r.prepare(makeDemoScene()); // its own running mean
    ASSERT_TRUE(other) << other.error().message;
    s.spp = kFrames;
    s.readBackRadiance = true;
    auto whole = r.render(*other, s);
    ASSERT_TRUE(whole) << whole.error().message;
    EXPECT_EQ(whole->spp, kFrames);
    EXPECT_TRUE(sameBits(last.mean, whole->mean)) << kFrames << " x 1 sample differ from 1 x " << kFrames;
    EXPECT_TRUE(sameBits(last.variance, whole->variance));
    EXPECT_EQ(last.display.pixels, whole->display.pixels);
    EXPECT_EQ(last.paths.rays, whole->paths.rays);
    EXPECT_EQ(last.paths.nodeVisits, whole->paths.nodeVisits);
    EXPECT_EQ(last.paths.interactions, whole->paths.interactions);
}

TEST_F(Soak, LoadsAndUnloadsKeepMemoryFlat) {
    expectLoadsFlat(Quality::Reference);
}

TEST_F(Soak, HybridLoadsAndUnloadsKeepMemoryFlat) {
    expectLoadsFlat(Quality::Hybrid);
}

// Raster quality pushes no uniform buffers: lavapipe (Mesa 22.3) inlined a pushed uniform
// buffer's values, compiled the shader again and kept the variant, about 357 KiB per
// EnvCubePass dispatch and 457 KiB per deferred pass pushed another scene's SceneUniforms, some
// 1.1 MiB a load of these two scenes (+105% over 200 loads) before they became storage buffers.
TEST_F(Soak, RasterLoadsAndUnloadsKeepMemoryFlat) {
    expectLoadsFlat(Quality::Raster);
}
