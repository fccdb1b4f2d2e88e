// penumbra-bench pt (see pt_bench.h).
#include "pt_bench.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_util.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"

namespace penumbra::bench {

namespace {

constexpr uint32_t kMaxConvergeSpp = 1024;

// For each strategy, the smallest power-of-two spp whose image is within relMSE 1e-2 of `ref`.
template <typename Strategies>
Result<void> convergeStrategies(Renderer& renderer, const PreparedScene& scene, const RenderSettings& r,
                                const ImageF& refMean, const Strategies& strategies) {
    for (const auto& st : strategies) {
        RenderSettings s = r;
        s.quality = st.quality;
        s.sampling = st.sampling;
        s.environmentSampling = st.environment;
        s.seed = r.seed + 1; // independent of the reference's samples
        double rel = 1e30, ms = 0.0;
        for (s.spp = 1; s.spp <= kMaxConvergeSpp; s.spp *= 2) {
            const auto t1 = std::chrono::steady_clock::now();
            auto out = renderer.render(scene, s);
            PENUMBRA_TRY(out);
            ms = msSince(t1);
            auto m = computeMetrics(out->mean, refMean);
            PENUMBRA_TRY(m);
            rel = m->relMse;
            if (rel < 1e-2) break;
        }
        std::printf("  %-32s %6u %10.4f %12.1f%s\n", st.name, std::min(s.spp, kMaxConvergeSpp), rel, ms,
                    rel < 1e-2 ? "" : "  (not reached)");
    }
    return {};
}

// Depth of field both ways at 320x180: the thin lens traced (reference quality) and the
// gather on a pinhole hybrid image, each against a 512-sample thin-lens image, with their
// frame times: what the approximation saves and what it gets wrong.
Result<void> depthOfField(Renderer& renderer, const PreparedScene& scene) {
    RenderSettings r;
    r.width = 320;
    r.height = 180;
    r.maxDepth = 4;
    r.quality = Quality::Reference;
    r.apertureRadius = 0.2f;
    r.focusAt = glm::uvec2(100, 113); // the blue sphere, as in make demo
    r.spp = 512;
    r.seed = 777;
    const auto t0 = std::chrono::steady_clock::now();
    auto ref = renderer.render(scene, r);
    PENUMBRA_TRY(ref);
    std::printf("\nDepth of field at 320x180, aperture 0.2 m focused on the blue sphere, depth 4 (against 512 spp "
                "of the thin lens, %.1f s):\n",
                msSince(t0) / 1000.0);
    std::printf("  %-40s %5s %10s %10s %9s\n", "method", "spp", "relMSE", "wall ms", "dof ms");
    const struct {
        const char* name;
        Quality quality;
        DepthOfField dof;
    } methods[] = {{"thin lens (reference quality)", Quality::Reference, DepthOfField::ThinLens},
                   {"gather on hybrid (pinhole from G-buffer)", Quality::Hybrid, DepthOfField::Gather},
                   {"gather on raster", Quality::Raster, DepthOfField::Gather}};
    for (const auto& m : methods) {
        for (uint32_t spp : {1u, 4u, 16u, 64u}) {
            if (m.quality == Quality::Raster && spp > 4) break;
            RenderSettings s = r;
            s.quality = m.quality;
            s.depthOfField = m.dof;
            s.spp = spp;
            s.seed = 1;
            const auto t1 = std::chrono::steady_clock::now();
            auto out = renderer.render(scene, s);
            PENUMBRA_TRY(out);
            const double ms = msSince(t1);
            auto metrics = computeMetrics(out->mean, ref->mean);
            PENUMBRA_TRY(metrics);
            std::printf("  %-40s %5u %10.4f %10.1f %9.1f\n", m.name, spp, metrics->relMse, ms,
                        passMs(out->timings, "dof"));
        }
    }
    return {};
}

// What each material and normal-mapping choice costs: the demo scene at 320x180, 4 samples
// per pixel, reference quality, depth 4, the fastest of `frames` frames after one that
// compiles the pipeline, as a ratio to the default (GGX, Keller bend, no compensation).
Result<void> materialCosts(Renderer& renderer, const PreparedScene& scene, uint32_t frames) {
    std::printf("\nMaterial and normal-mapping costs at 320x180, 4 spp, reference quality, depth 4 (fastest of %u "
                "frames after a warm-up):\n",
                frames);
    std::printf("  %-36s %10s %8s %12s\n", "variant", "frame ms", "ratio", "image mean");
    struct Variant {
        const char* name;
        BrdfModel brdf;
        NormalStrategy normals;
        bool compensation;
    };
    const Variant variants[] = {{"ggx, keller (default)", BrdfModel::Ggx, NormalStrategy::Keller, false},
                                {"ggx-correlated", BrdfModel::GgxCorrelated, NormalStrategy::Keller, false},
                                {"beckmann", BrdfModel::Beckmann, NormalStrategy::Keller, false},
                                {"blinn-phong", BrdfModel::BlinnPhong, NormalStrategy::Keller, false},
                                {"energy compensation", BrdfModel::Ggx, NormalStrategy::Keller, true},
                                {"normal strategy none", BrdfModel::Ggx, NormalStrategy::None, false},
                                {"normal strategy flip", BrdfModel::Ggx, NormalStrategy::Flip, false},
                                {"normal strategy switch", BrdfModel::Ggx, NormalStrategy::Switch, false},
                                {"normal strategy microfacet", BrdfModel::Ggx, NormalStrategy::Microfacet, false}};
    double baseline = 0.0;
    for (const Variant& v : variants) {
        RenderSettings s;
        s.width = 320;
        s.height = 180;
        s.spp = 4;
        s.maxDepth = 4;
        s.quality = Quality::Reference;
        s.brdf = v.brdf;
        s.normalStrategy = v.normals;
        s.energyCompensation = v.compensation;
        s.seed = 5;
        double best = 1e30, mean = 0.0;
        for (uint32_t f = 0; f <= frames; ++f) {
            const auto t1 = std::chrono::steady_clock::now();
            auto out = renderer.render(scene, s);
            PENUMBRA_TRY(out);
            const double ms = msSince(t1);
            if (f > 0) best = std::min(best, ms); // frame 0 compiles the variant's pipeline
            double sum = 0.0;
            for (size_t i = 0; i < out->mean.pixels.size(); ++i)
                if (i % 4 != 3) sum += out->mean.pixels[i];
            mean = sum / double(out->mean.pixelCount() * 3);
        }
        if (baseline == 0.0) baseline = best;
        std::printf("  %-36s %10.1f %8.2f %12.4f\n", v.name, best, best / baseline, mean);
    }
    return {};
}

} // namespace

Result<void> runPtBench(const PtBenchOptions& o) {
    auto renderer = Renderer::create({false, o.device});
    PENUMBRA_TRY(renderer);
    Scene lens = makeDemoScene(), pinhole = makeDemoScene();
    for (Camera& c : pinhole.cameras)
        c.apertureRadius = 0.0f;
    auto lensScene = renderer->prepare(lens);
    PENUMBRA_TRY(lensScene);
    auto pinholeScene = renderer->prepare(pinhole);
    PENUMBRA_TRY(pinholeScene);
    std::printf("penumbra-bench pt: device %s, the demo scene, 640x360, 1 sample per pixel, depth 4, MIS; fastest "
                "of %u frames\n\n",
                renderer->device().name.c_str(), o.frames);
    std::printf("  %-46s %9s %8s %8s %11s %11s %9s %8s\n", "quality, path kernel", "frame ms", "gbuffer", "path",
                "samples/s", "rays/s", "visits/ray", "length");
    const struct {
        const char* name;
        Quality quality;
        const PreparedScene* scene;
    } runs[] = {{"hybrid (pinhole: from the G-buffer)", Quality::Hybrid, &*pinholeScene},
                {"reference (the demo's lens)", Quality::Reference, &*lensScene}};
    // Each quality with both path kernels, their frames interleaved so that a busy machine
    // slows both alike; the fastest frame of each.
    const PathKernel kernels[] = {PathKernel::Megakernel, PathKernel::Wavefront};
    double hybridMs = 0.0;
    std::vector<std::string> ratios;
    std::vector<KernelStats> wavefrontKernels;
    for (const auto& run : runs) {
        RenderSettings s;
        s.width = 640;
        s.height = 360;
        s.spp = 1;
        s.maxDepth = 4;
        s.quality = run.quality;
        s.readBackRadiance = false;
        double best[2] = {1e30, 1e30};
        FrameTimings bestTimings[2];
        PathStats bestPaths[2];
        for (uint32_t f = 0; f < o.frames; ++f)
            for (int k = 0; k < 2; ++k) {
                s.seed = f;
                s.pathKernel = kernels[k];
                auto out = renderer->render(*run.scene, s);
                PENUMBRA_TRY(out);
                const double ms = out->timings.renderMs + out->timings.readbackMs;
                if (ms < best[k]) best[k] = ms, bestTimings[k] = out->timings, bestPaths[k] = out->paths;
            }
        for (int k = 0; k < 2; ++k) {
            const double paths = double(bestPaths[k].paths);
            const std::string name = std::string(run.name) + ", " + std::string(toString(kernels[k]));
            std::printf("  %-46s %9.1f %8.1f %8.1f %11.0f %11.0f %9.1f %8.2f\n", name.c_str(), best[k],
                        passMs(bestTimings[k], "gbuffer"), passMs(bestTimings[k], "path"), paths / (best[k] / 1000.0),
                        double(bestPaths[k].rays) / (best[k] / 1000.0),
                        double(bestPaths[k].nodeVisits) / double(bestPaths[k].rays),
                        double(bestPaths[k].interactions) / paths);
        }
        char line[160];
        std::snprintf(line, sizeof line, "  %-36s path pass, megakernel / wavefront: %.2fx", run.name,
                      passMs(bestTimings[0], "path") / std::max(passMs(bestTimings[1], "path"), 1e-9));
        ratios.push_back(line);
        if (run.quality == Quality::Hybrid) hybridMs = std::min(best[0], best[1]);
        if (run.quality == Quality::Reference) wavefrontKernels = bestPaths[1].kernels;
    }
    std::printf("\nThe wavefront against the megakernel (same frames, interleaved; target 3x):\n");
    for (const std::string& r : ratios)
        std::printf("%s\n", r.c_str());
    std::printf("\nThe wavefront's kernels, reference quality (one frame): what each ran\n");
    std::printf("  %-8s %-28s %10s %12s %12s %9s\n", "kernel", "shade key", "dispatches", "paths", "lanes",
                "occupancy");
    for (const KernelStats& k : wavefrontKernels)
        std::printf("  %-8s %-28s %10llu %12llu %12llu %9.3f\n", k.name.c_str(), k.key.c_str(),
                    static_cast<unsigned long long>(k.dispatches), static_cast<unsigned long long>(k.items),
                    static_cast<unsigned long long>(k.lanes), k.occupancy());
    std::printf("\nTarget: hybrid 1 spp at 640x360 in at most 200 ms: %.1f ms (%s).\n", hybridMs,
                hybridMs <= 200.0 ? "met" : "not met");
    PENUMBRA_TRY(materialCosts(*renderer, *pinholeScene, o.frames));
    if (!o.converge) return {};

    // Convergence at 160x90 against a 4096-sample reference-quality image: its own error
    // (relMSE of about 7 / spp here, the sun's caustics) must stay well below 1e-2.
    RenderSettings r;
    r.width = 160;
    r.height = 90;
    r.maxDepth = 4;
    r.quality = Quality::Reference;
    r.spp = 4096;
    r.seed = 12345;
    auto t0 = std::chrono::steady_clock::now();
    auto ref = renderer->render(*pinholeScene, r);
    PENUMBRA_TRY(ref);
    std::printf("\nTime to relMSE < 1e-2 at 160x90, depth 4 (reference: 4096 spp, reference quality, %.1f s; at most "
                "%u spp):\n",
                msSince(t0) / 1000.0, kMaxConvergeSpp);
    std::printf("  %-32s %6s %10s %12s\n", "strategy", "spp", "relMSE", "wall ms");
    const struct {
        const char* name;
        Quality quality;
        LightSampling sampling;
        EnvironmentSampling environment;
    } strategies[] = {
        {"hybrid, MIS", Quality::Hybrid, LightSampling::Mis, EnvironmentSampling::Table},
        {"reference, MIS", Quality::Reference, LightSampling::Mis, EnvironmentSampling::Table},
        {"reference, MIS, sphere", Quality::Reference, LightSampling::Mis, EnvironmentSampling::Sphere},
        {"reference, material samples only", Quality::Reference, LightSampling::Brdf, EnvironmentSampling::Table},
        {"reference, light samples only", Quality::Reference, LightSampling::Nee, EnvironmentSampling::Table},
        {"reference, light samples, sphere", Quality::Reference, LightSampling::Nee, EnvironmentSampling::Sphere}};
    PENUMBRA_TRY(convergeStrategies(*renderer, *pinholeScene, r, ref->mean, strategies));
    return depthOfField(*renderer, *lensScene);
}

} // namespace penumbra::bench
