// penumbra-bench accuracy (see accuracy_bench.h).
#include "accuracy_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "io/file_util.h"
#include "penumbra/environment.h"
#include "penumbra/gltf.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "svg_chart.h"

namespace penumbra::bench {

namespace {

namespace fs = std::filesystem;

struct Stat {
    double mean = 0, sd = 0;
};
Stat stat(const std::vector<double>& v) {
    Stat s;
    for (double x : v)
        s.mean += x;
    s.mean /= double(std::max<size_t>(v.size(), 1));
    for (double x : v)
        s.sd += (x - s.mean) * (x - s.mean);
    s.sd = v.size() > 1 ? std::sqrt(s.sd / double(v.size() - 1)) : 0.0;
    return s;
}

// relMSE with the largest 0.1% of the per-pixel errors left out (at least one pixel): the
// path-guiding literature's robust form. A converged reference of a scene with caustics
// (the sun through the polished spheres onto the ground) still holds a few pixels whose rare
// paths have not averaged out; they would put the same floor under every curve.
double trimmedRelMse(const ImageF& test, const ImageF& ref) {
    const size_t n = ref.pixelCount();
    std::vector<double> e(n);
    for (size_t i = 0; i < n; ++i) {
        double sum = 0;
        for (int c = 0; c < 3; ++c) {
            const double r = ref.pixels[4 * i + c], d = double(test.pixels[4 * i + c]) - r;
            sum += d * d / (r * r + 1e-2);
        }
        e[i] = sum / 3.0;
    }
    const size_t drop = std::max<size_t>(1, n / 1000);
    std::nth_element(e.begin(), e.end() - drop, e.end());
    double total = 0;
    for (size_t i = 0; i + drop < n; ++i)
        total += e[i];
    return total / double(n - drop);
}

// One knob setting of one sweep: its settings and the spp it is measured at.
struct Strategy {
    std::string series; // the sweep it belongs to: "quality", "sampling", "environment", ...
    std::string name;
    RenderSettings settings;
    std::vector<uint32_t> spps;
    bool unbiased = true; // converges to the reference: its error must fall with spp
    // Its error must not rise with spp. Every path-traced curve; not raster's, whose jittered
    // samples of the sun's highlight on the polished spheres (no clamp there) are heavy-tailed.
    bool monotone = true;
};

// A measured point: averages over the seeds.
struct Point {
    const Strategy* strategy = nullptr;
    uint32_t spp = 0;
    Stat wallMs, relMse, fullRelMse, rmse; // relMse: trimmedRelMse; fullRelMse: every pixel
    double gbufferMs = 0, deferredMs = 0, pathMs = 0, dofMs = 0, encodeMs = 0;
    double rays = 0;
    double efficiency() const { return relMse.mean > 0 ? 1.0 / (relMse.mean * wallMs.mean / 1000.0) : 0.0; }
};

Result<std::vector<Point>> measure(Renderer& renderer, const PreparedScene& scene, const Strategy& st,
                                   const ImageF& reference, uint32_t seeds) {
    RenderSettings s = st.settings;
    s.spp = 1;
    s.seed = 999; // warm-up: the pipelines are compiled, lazily built data made, before timing
    PENUMBRA_TRY(renderer.render(scene, s));
    std::vector<Point> points;
    for (uint32_t spp : st.spps) {
        Point p;
        p.strategy = &st;
        p.spp = spp;
        std::vector<double> wall, rel, full, rmse;
        for (uint32_t k = 0; k < seeds; ++k) {
            s.spp = spp;
            s.seed = 1 + k; // the reference's seed is apart
            const auto t0 = std::chrono::steady_clock::now();
            auto out = renderer.render(scene, s);
            PENUMBRA_TRY(out);
            wall.push_back(msSince(t0));
            auto m = computeMetrics(out->mean, reference);
            PENUMBRA_TRY(m);
            rel.push_back(trimmedRelMse(out->mean, reference));
            full.push_back(m->relMse);
            rmse.push_back(m->rmse);
            const double w = 1.0 / double(seeds);
            p.gbufferMs += w * passMs(out->timings, "gbuffer");
            p.deferredMs += w * passMs(out->timings, "deferred");
            p.pathMs += w * passMs(out->timings, "path");
            p.dofMs += w * passMs(out->timings, "dof");
            p.encodeMs += w * passMs(out->timings, "encode");
            p.rays += w * double(out->paths.rays);
        }
        p.wallMs = stat(wall);
        p.relMse = stat(rel);
        p.fullRelMse = stat(full);
        p.rmse = stat(rmse);
        std::printf("  %-12s %-30s %5u spp %10.2f ms  relMSE %.3e +- %.1e (every pixel: %.3e)\n", st.series.c_str(),
                    st.name.c_str(), spp, p.wallMs.mean, p.relMse.mean, p.relMse.sd, p.fullRelMse.mean);
        std::fflush(stdout);
        points.push_back(p);
    }
    return points;
}

std::vector<const Point*> pointsOf(const std::vector<Point>& all, const Strategy& st) {
    std::vector<const Point*> out;
    for (const Point& p : all)
        if (p.strategy == &st) out.push_back(&p);
    return out;
}

// The wall time at which the error first falls to `target`, interpolated log-log between
// the points around it.
std::optional<double> timeToError(const std::vector<const Point*>& pts, double target) {
    for (size_t i = 0; i < pts.size(); ++i) {
        if (pts[i]->relMse.mean > target) continue;
        if (i == 0) return pts[0]->wallMs.mean;
        const double e0 = std::log(pts[i - 1]->relMse.mean), e1 = std::log(pts[i]->relMse.mean);
        const double t0 = std::log(pts[i - 1]->wallMs.mean), t1 = std::log(pts[i]->wallMs.mean);
        const double f = e1 == e0 ? 1.0 : (std::log(target) - e0) / (e1 - e0);
        return std::exp(t0 + f * (t1 - t0));
    }
    return std::nullopt;
}

// The error at wall time `ms`, interpolated log-log; nothing outside the measured times.
std::optional<double> errorAtTime(const std::vector<const Point*>& pts, double ms) {
    for (size_t i = 1; i < pts.size(); ++i) {
        const double t0 = pts[i - 1]->wallMs.mean, t1 = pts[i]->wallMs.mean;
        if (ms < std::min(t0, t1) || ms > std::max(t0, t1)) continue;
        const double f = t1 == t0 ? 0.0 : (std::log(ms) - std::log(t0)) / (std::log(t1) - std::log(t0));
        return std::exp(std::log(pts[i - 1]->relMse.mean) +
                        f * (std::log(pts[i]->relMse.mean) - std::log(pts[i - 1]->relMse.mean)));
    }
    return std::nullopt;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// Atomically (io/file_util.h): a failed run leaves no half-written report.
Result<void> writeText(const fs::path& path, const std::string& text) {
    const std::vector<uint8_t> bytes(text.begin(), text.end());
    return io::writeAtomically(path, [&](const fs::path& tmp) { return io::writeBytes(tmp, bytes); });
}

// The default strategy every other is compared with: reference quality, MIS, Sobol.
const Strategy* mainStrategyOf(const std::vector<Strategy>& strategies) {
    for (const Strategy& st : strategies)
        if (st.series == "quality" && st.settings.quality == Quality::Reference) return &st;
    return &strategies.front();
}

// What forcing one skipped effect on costs, on a scene that does not call for it.
struct EffectCost {
    std::string effect, quality;
    double skippedMs = 0, forcedMs = 0;
    bool identical = false;
};

Result<EffectCost> effectCost(Renderer& renderer, const PreparedScene& prepared, RenderSettings s, Effect effect,
                              uint32_t repeats, bool expectIdentical) {
    EffectCost c;
    c.effect = std::string(toString(effect));
    c.quality = std::string(toString(s.quality));
    RenderOutput images[2];
    for (int forced = 0; forced < 2; ++forced) {
        s.forcedEffects = forced ? effectBit(effect) : 0;
        PENUMBRA_TRY(renderer.render(prepared, s)); // warm-up
        double best = 1e30;
        for (uint32_t r = 0; r < repeats; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            auto out = renderer.render(prepared, s);
            PENUMBRA_TRY(out);
            best = std::min(best, msSince(t0));
            images[forced] = std::move(*out);
        }
        (forced ? c.forcedMs : c.skippedMs) = best;
    }
    c.identical = images[0].mean.pixels == images[1].mean.pixels;
    if (expectIdentical && !c.identical)
        return renderFailure("forcing " + c.effect + " on changed the image: skipping it is not exact");
    return c;
}

// The demo scene without what the effect section forces on.
Scene plainScene(Scene s) {
    for (Material& m : s.materials) {
        m.normalTexture = {};
        m.procedural = Procedural::None;
        if (m.alphaMode == AlphaMode::Mask) m.alphaMode = AlphaMode::Opaque;
    }
    for (Camera& c : s.cameras)
        c.apertureRadius = 0.0f;
    return s;
}

// --vs-mitsuba: for each DIR/<scene>/mitsuba.json, Penumbra renders the same scene and the
// two converged images and convergence rates are compared.
Result<void> compareWithMitsuba(Renderer& renderer, const fs::path& dir, uint32_t seeds, nlohmann::json& report);

} // namespace

Result<int> runAccuracyBench(const AccuracyBenchOptions& o) {
    const bool quick = o.shortMode;
    const uint32_t seeds = o.seeds ? o.seeds : quick ? 2 : 3;
    auto renderer = Renderer::create({false, o.device});
    PENUMBRA_TRY(renderer);
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec) return renderFailure(o.out + ": cannot create the folder (" + ec.message() + ")");

    nlohmann::json report;
    report["device"] = renderer->device().name;
    report["driver"] = renderer->device().driver;
    if (!o.vsMitsuba.empty()) {
        PENUMBRA_TRY(compareWithMitsuba(*renderer, o.vsMitsuba, seeds, report));
        PENUMBRA_TRY(writeText(fs::path(o.out) / "mitsuba.json", report.dump(2) + "\n"));
        std::printf("\nwrote %s\n", (fs::path(o.out) / "mitsuba.json").c_str());
        return 0;
    }

    auto loaded = o.scene.empty() ? Result<Scene>(makeDemoScene()) : loadGltf(o.scene);
    PENUMBRA_TRY(loaded);
    const Scene& scene = *loaded;
    auto prepared = renderer->prepare(scene);
    PENUMBRA_TRY(prepared);

    RenderSettings base;
    base.width = quick ? 32 : 128;
    base.height = quick ? 18 : 72;
    base.maxDepth = 8;
    base.quality = Quality::Reference;
    // The demo's sun through its polished spheres makes caustics on the ground that path
    // tracing finds by rare, bright paths: a heavy-tailed error that a few seeds of a tiny
    // image do not average. The short mode (a check, not a figure) bounds each path's
    // radiance at 4, the reference's and the sweep's alike, so each curve approaches its own
    // limit as theory says.
    if (quick) base.radianceClamp = 4.0f;
    RenderSettings refSettings = base;
    refSettings.spp = quick ? 1024 : 4096;
    refSettings.seed = 1000;
    std::printf("penumbra-bench accuracy on %s (%s): %s, %ux%u, %u seeds per point\n", renderer->device().name.c_str(),
                renderer->device().driver.c_str(), o.scene.empty() ? "the demo scene" : o.scene.c_str(), base.width,
                base.height, seeds);
    const auto t0 = std::chrono::steady_clock::now();
    auto ref = renderer->render(*prepared, refSettings);
    PENUMBRA_TRY(ref);
    const double refMs = msSince(t0);
    std::printf("reference: reference quality, MIS, Sobol, max depth %u, %u spp, %.1f s%s\n\n", refSettings.maxDepth,
                refSettings.spp, refMs / 1000.0, quick ? ", path radiance clamped at 4 (short mode)" : "");
    PENUMBRA_TRY(writeExr(fs::path(o.out) / "reference.exr", ref->mean));

    const std::vector<uint32_t> longSpp =
        quick ? std::vector<uint32_t>{1, 4, 16, 64} : std::vector<uint32_t>{1, 4, 16, 64, 256};
    const std::vector<uint32_t> shortSpp = quick ? std::vector<uint32_t>{4, 16} : std::vector<uint32_t>{4, 64, 256};
    std::vector<Strategy> strategies;
    auto add = [&](std::string series, std::string name, std::vector<uint32_t> spps, bool unbiased,
                   const std::function<void(RenderSettings&)>& set) {
        Strategy st{std::move(series), std::move(name), base, std::move(spps), unbiased};
        set(st.settings);
        strategies.push_back(std::move(st));
    };
    // Quality levels (MIS, the table): raster and hybrid are biased, reference is not.
    add("quality", "raster", longSpp, false, [](RenderSettings& s) { s.quality = Quality::Raster; });
    strategies.back().monotone = false;
    add("quality", "hybrid", longSpp, true, [](RenderSettings& s) { s.quality = Quality::Hybrid; });
    add("quality", "reference (MIS, Sobol)", longSpp, true, [](RenderSettings&) {});
    add("sampling", "material samples only", longSpp, true,
        [](RenderSettings& s) { s.sampling = LightSampling::Brdf; });
    add("sampling", "light samples only", longSpp, true, [](RenderSettings& s) { s.sampling = LightSampling::Nee; });
    add("sampler", "independent samples", longSpp, true,
        [](RenderSettings& s) { s.sampleSequence = SampleSequence::Independent; });
    add("environment", "uniform directions", longSpp, true,
        [](RenderSettings& s) { s.environmentSampling = EnvironmentSampling::Uniform; });
    add("environment", "tessellated sphere", longSpp, true,
        [](RenderSettings& s) { s.environmentSampling = EnvironmentSampling::Sphere; });
    for (uint32_t depth : quick ? std::vector<uint32_t>{1, 2, 4} : std::vector<uint32_t>{1, 2, 3, 4, 5, 6, 8})
        add("depth", "max depth " + std::to_string(depth), {quick ? 64u : 256u}, depth == 8,
            [depth](RenderSettings& s) { s.maxDepth = depth; });
    add("dof", "gather on hybrid", shortSpp, false, [](RenderSettings& s) {
        s.quality = Quality::Hybrid;
        s.depthOfField = DepthOfField::Gather;
    });
    add("dof", "gather on raster", shortSpp, false, [](RenderSettings& s) {
        s.quality = Quality::Raster;
        s.depthOfField = DepthOfField::Gather;
    });
    strategies.back().monotone = false;
    add("brdf", "blinn-phong", shortSpp, false, [](RenderSettings& s) { s.brdf = BrdfModel::BlinnPhong; });
    add("brdf", "ggx-correlated", shortSpp, false, [](RenderSettings& s) { s.brdf = BrdfModel::GgxCorrelated; });
    for (NormalStrategy n :
         {NormalStrategy::None, NormalStrategy::Flip, NormalStrategy::Switch, NormalStrategy::Microfacet})
        add("normals", std::string(toString(n)), shortSpp, false, [n](RenderSettings& s) { s.normalStrategy = n; });
    add("bvh", "fast build", shortSpp, true, [](RenderSettings& s) { s.bvhQuality = BvhQuality::Fast; });

    std::vector<Point> points;
    for (const Strategy& st : strategies) {
        auto p = measure(*renderer, *prepared, st, ref->mean, seeds);
        PENUMBRA_TRY(p);
        points.insert(points.end(), p->begin(), p->end());
    }

    // Monotone within noise: more samples never raise the mean error by more than its spread
    // allows (a quarter, with these few seeds); unbiased curves also fall overall.
    int failures = 0;
    for (const Strategy& st : strategies) {
        const std::vector<const Point*> pts = pointsOf(points, st);
        for (size_t i = 1; i < pts.size() && st.monotone; ++i)
            if (pts[i]->relMse.mean > 1.25 * pts[i - 1]->relMse.mean) {
                std::printf("NOT MONOTONE: %s, %s: relMSE %.3e at %u spp after %.3e at %u spp\n", st.series.c_str(),
                            st.name.c_str(), pts[i]->relMse.mean, pts[i]->spp, pts[i - 1]->relMse.mean,
                            pts[i - 1]->spp);
                ++failures;
            }
        if (st.unbiased && pts.size() > 2 && !(pts.back()->relMse.mean < pts.front()->relMse.mean / 8.0)) {
            std::printf("NOT CONVERGING: %s, %s: relMSE %.3e at %u spp against %.3e at %u spp\n", st.series.c_str(),
                        st.name.c_str(), pts.back()->relMse.mean, pts.back()->spp, pts.front()->relMse.mean,
                        pts.front()->spp);
            ++failures;
        }
    }

    // What each skipped effect saves, on the scene without what calls for it.
    std::printf("\nWhat skipping an effect saves (the same frame with it forced on over neutral input; best of %u):\n",
                quick ? 1u : 3u);
    std::printf("  %-22s %-10s %12s %12s %8s  %s\n", "effect", "quality", "skipped ms", "forced ms", "forced/",
                "image");
    std::vector<EffectCost> costs;
    {
        const Scene plain = plainScene(scene);
        Scene noLights = plain;
        noLights.lights.clear();
        Scene noEnvironment = plain;
        noEnvironment.environment = Environment{};
        Scene uniform = plain;
        uniform.environment = Environment{};
        uniform.environment.kind = EnvironmentKind::Uniform;
        uniform.environment.color = glm::vec3(1.0f);
        RenderSettings traced = base;
        traced.width = quick ? 32 : 320;
        traced.height = quick ? 18 : 180;
        traced.spp = quick ? 2 : 16;
        traced.maxDepth = 4;
        traced.seed = 5;
        RenderSettings raster = traced;
        raster.quality = Quality::Raster;
        const struct {
            Effect effect;
            const Scene* scene;
            const RenderSettings* settings;
            bool identical;
        } cases[] = {{Effect::NormalMapping, &plain, &raster, true},
                     {Effect::NormalMapping, &plain, &traced, true},
                     {Effect::AlphaMask, &plain, &traced, true},
                     {Effect::ProceduralPatterns, &plain, &traced, true},
                     {Effect::PunctualLights, &noLights, &traced, true},
                     {Effect::EmitterSampling, &plain, &traced, true},
                     {Effect::ThinLens, &plain, &traced, true},
                     {Effect::Skybox, &noEnvironment, &raster, true},
                     {Effect::EnvironmentSampling, &uniform, &traced, false}};
        // Each scene prepared once, for all its cases.
        std::vector<std::pair<const Scene*, PreparedScene>> preparedScenes;
        for (const auto& c : cases) {
            auto it = std::find_if(preparedScenes.begin(), preparedScenes.end(),
                                   [&](const auto& p) { return p.first == c.scene; });
            if (it == preparedScenes.end()) {
                auto p = renderer->prepare(*c.scene);
                PENUMBRA_TRY(p);
                preparedScenes.emplace_back(c.scene, std::move(*p));
                it = preparedScenes.end() - 1;
            }
            auto cost = effectCost(*renderer, it->second, *c.settings, c.effect, quick ? 1 : 3, c.identical);
            PENUMBRA_TRY(cost);
            std::printf("  %-22s %-10s %12.2f %12.2f %7.3fx  %s\n", cost->effect.c_str(), cost->quality.c_str(),
                        cost->skippedMs, cost->forcedMs, cost->forcedMs / cost->skippedMs,
                        cost->identical ? "identical" : "same distribution (another estimator)");
            costs.push_back(*cost);
        }
    }

    // Equal quality (time to relMSE 1e-2 and 1e-3) and equal time (relMSE at the time the
    // reference strategy takes for 4 samples, 16 in short mode: well above the floor).
    const Strategy* mainStrategy = mainStrategyOf(strategies);
    const uint32_t budgetSpp = quick ? 16 : 4; // above the floor the reference's own error puts under every curve
    double budgetMs = 0;
    for (const Point* p : pointsOf(points, *mainStrategy))
        if (p->spp == budgetSpp) budgetMs = p->wallMs.mean;
    std::printf("\nEqual quality and equal time (%ux%u, max depth 8):\n", base.width, base.height);
    std::printf("  %-34s %14s %14s %18s\n", "strategy", "ms to 1e-2", "ms to 1e-3",
                ("relMSE at " + fmt("%.0f", budgetMs) + " ms").c_str());
    nlohmann::json table = nlohmann::json::array();
    for (const Strategy& st : strategies) {
        if (st.spps.size() < 3) continue;
        const auto pts = pointsOf(points, st);
        const auto t2 = timeToError(pts, 1e-2), t3 = timeToError(pts, 1e-3);
        const auto e = errorAtTime(pts, budgetMs);
        std::printf("  %-34s %14s %14s %18s\n", (st.series + ": " + st.name).c_str(),
                    t2 ? fmt("%.1f", *t2).c_str() : "not reached", t3 ? fmt("%.1f", *t3).c_str() : "not reached",
                    e ? fmt("%.3e", *e).c_str() : "outside");
        table.push_back({{"strategy", st.series + ": " + st.name},
                         {"ms_to_relmse_1e-2", t2 ? nlohmann::json(*t2) : nlohmann::json(nullptr)},
                         {"ms_to_relmse_1e-3", t3 ? nlohmann::json(*t3) : nlohmann::json(nullptr)},
                         {"relmse_at_budget", e ? nlohmann::json(*e) : nlohmann::json(nullptr)}});
    }

    // CSV, JSON and charts.
    std::string csv = "series,strategy,spp,max_depth,seeds,wall_ms,wall_ms_sd,gpu_gbuffer_ms,gpu_deferred_ms,"
                      "gpu_path_ms,gpu_dof_ms,gpu_encode_ms,rays,rmse,relmse,relmse_sd,relmse_every_pixel,efficiency\n";
    nlohmann::json jpoints = nlohmann::json::array();
    for (const Point& p : points) {
        const Strategy& st = *p.strategy;
        char line[512];
        std::snprintf(line, sizeof line,
                      "%s,%s,%u,%u,%u,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.0f,%.6e,%.6e,%.3e,%.6e,%.6g\n",
                      st.series.c_str(), st.name.c_str(), p.spp, st.settings.maxDepth, seeds, p.wallMs.mean,
                      p.wallMs.sd, p.gbufferMs, p.deferredMs, p.pathMs, p.dofMs, p.encodeMs, p.rays, p.rmse.mean,
                      p.relMse.mean, p.relMse.sd, p.fullRelMse.mean, p.efficiency());
        csv += line;
        jpoints.push_back({{"series", st.series},
                           {"strategy", st.name},
                           {"quality", std::string(toString(st.settings.quality))},
                           {"spp", p.spp},
                           {"max_depth", st.settings.maxDepth},
                           {"wall_ms", p.wallMs.mean},
                           {"wall_ms_sd", p.wallMs.sd},
                           {"gpu_ms",
                            {{"gbuffer", p.gbufferMs},
                             {"deferred", p.deferredMs},
                             {"path", p.pathMs},
                             {"dof", p.dofMs},
                             {"encode", p.encodeMs}}},
                           {"rays", p.rays},
                           {"rmse", p.rmse.mean},
                           {"relmse", p.relMse.mean},
                           {"relmse_sd", p.relMse.sd},
                           {"relmse_every_pixel", p.fullRelMse.mean},
                           {"efficiency", p.efficiency()}});
    }
    nlohmann::json jcosts = nlohmann::json::array();
    for (const EffectCost& c : costs)
        jcosts.push_back({{"effect", c.effect},
                          {"quality", c.quality},
                          {"skipped_ms", c.skippedMs},
                          {"forced_ms", c.forcedMs},
                          {"identical", c.identical}});
    report["scene"] = o.scene.empty() ? "demo" : o.scene;
    report["width"] = base.width;
    report["height"] = base.height;
    report["seeds"] = seeds;
    report["reference"] = {{"spp", refSettings.spp}, {"max_depth", refSettings.maxDepth}, {"wall_ms", refMs}};
    report["points"] = jpoints;
    report["equal_quality_and_time"] = {{"budget_ms", budgetMs}, {"strategies", table}};
    report["effect_costs"] = jcosts;
    report["monotone"] = failures == 0;
    const fs::path out(o.out);
    PENUMBRA_TRY(writeText(out / "accuracy.csv", csv));
    PENUMBRA_TRY(writeText(out / "accuracy.json", report.dump(2) + "\n"));

    LineChart errors;
    errors.title = "Error against time (" + std::to_string(base.width) + "x" + std::to_string(base.height) + ", " +
                   (o.scene.empty() ? std::string("the demo scene") : o.scene) + ", " + renderer->device().name + ")";
    errors.xLabel = "wall time per frame, ms";
    errors.yLabel = "relMSE against the converged reference";
    errors.yMarks = {1e-2, 1e-3};
    // The strategies of the long sweeps in one chart, the model and approximation choices in another.
    LineChart models = errors;
    models.title = "Error against time: models and approximations (" + std::to_string(base.width) + "x" +
                   std::to_string(base.height) + ")";
    for (const Strategy& st : strategies) {
        if (st.spps.size() < 3) continue;
        ChartSeries cs;
        cs.name = st.name;
        cs.dashed = !st.unbiased;
        for (const Point* p : pointsOf(points, st))
            cs.x.push_back(p->wallMs.mean), cs.y.push_back(p->relMse.mean);
        const bool main = st.spps == longSpp;
        (main ? errors : models).series.push_back(cs);
        if (!main && models.series.size() == 1) { // the reference strategy for comparison
            const Strategy& main0 = *mainStrategyOf(strategies);
            ChartSeries rs{main0.name, {}, {}, false};
            for (const Point* p : pointsOf(points, main0))
                rs.x.push_back(p->wallMs.mean), rs.y.push_back(p->relMse.mean);
            models.series.insert(models.series.begin(), rs);
        }
    }
    PENUMBRA_TRY(writeText(out / "error_vs_time.svg", svgLineChart(errors)));
    PENUMBRA_TRY(writeText(out / "error_vs_time_models.svg", svgLineChart(models)));

    BarChart ttl;
    ttl.title = "Time to relMSE 1e-2";
    ttl.unit = "ms (log scale)";
    ttl.logScale = true;
    for (const Strategy& st : strategies) {
        if (st.spps.size() < 3) continue;
        const auto t = timeToError(pointsOf(points, st), 1e-2);
        ttl.bars.push_back({st.name, t ? *t : 0.0, t ? fmt("%.0f ms", *t) : "not reached"});
    }
    PENUMBRA_TRY(writeText(out / "time_to_error.svg", svgBarChart(ttl)));

    BarChart cost;
    cost.title = "What each skipped effect would cost, forced on";
    cost.unit = "frame time forced on / skipped";
    for (const EffectCost& c : costs)
        cost.bars.push_back(
            {c.effect + " (" + c.quality + ")", c.forcedMs / c.skippedMs, fmt("%.3fx", c.forcedMs / c.skippedMs)});
    PENUMBRA_TRY(writeText(out / "effect_costs.svg", svgBarChart(cost)));

    LineChart depth;
    depth.title = "Max depth: bias against time (" + std::to_string(quick ? 64 : 256) + " spp)";
    depth.xLabel = "wall time per frame, ms";
    depth.yLabel = "relMSE";
    depth.logX = false;
    ChartSeries ds;
    ds.name = "max depth 1..8";
    for (const Strategy& st : strategies)
        if (st.series == "depth")
            for (const Point* p : pointsOf(points, st))
                ds.x.push_back(p->wallMs.mean), ds.y.push_back(p->relMse.mean);
    depth.series.push_back(ds);
    PENUMBRA_TRY(writeText(out / "depth.svg", svgLineChart(depth)));
    std::printf("\nwrote %s/{accuracy.csv, accuracy.json, error_vs_time.svg, error_vs_time_models.svg, "
                "time_to_error.svg, effect_costs.svg, depth.svg, reference.exr}\n",
                o.out.c_str());
    if (failures) std::printf("%d curve check(s) failed\n", failures);
    if (renderer->validationEnabled() && renderer->validationMessageCount() > 0)
        return renderFailure(std::to_string(renderer->validationMessageCount()) +
                             " validation message(s) (printed above)");
    return o.check && failures ? 1 : 0;
}

namespace {

// A bounded read (io/file_util.h), then the parse.
Result<nlohmann::json> readJson(const fs::path& path) {
    auto bytes = io::readFile(path, uint64_t(64) << 20);
    PENUMBRA_TRY(bytes);
    auto j = nlohmann::json::parse(bytes->begin(), bytes->end(), nullptr, false);
    if (j.is_discarded()) return badInput(path.string() + ": not valid JSON");
    return j;
}

Result<void> compareWithMitsuba(Renderer& renderer, const fs::path& dir, uint32_t seeds, nlohmann::json& report) {
    std::vector<fs::path> runs;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (fs::exists(entry.path() / "mitsuba.json")) runs.push_back(entry.path());
    if (ec) return renderFailure(dir.string() + ": " + ec.message());
    if (runs.empty()) return badInput(dir.string() + ": no <scene>/mitsuba.json (run scripts/mitsuba-reference.sh)");
    std::sort(runs.begin(), runs.end());
    const fs::path root = fs::current_path();
    nlohmann::json scenes = nlohmann::json::array();
    for (const fs::path& run : runs) {
        auto jr = readJson(run / "mitsuba.json");
        PENUMBRA_TRY(jr);
        const nlohmann::json& j = *jr;
        try {
            auto scene = loadGltf(root / j.at("scene").get<std::string>());
            PENUMBRA_TRY(scene);
            const nlohmann::json& env = j.at("environment");
            if (env.at("kind") == "none") { // lit by its emitters alone
                scene->environment = Environment{};
            } else if (env.at("kind") == "uniform") {
                scene->environment = Environment{};
                scene->environment.kind = EnvironmentKind::Uniform;
                const auto c = env.at("color").get<std::vector<float>>();
                scene->environment.color = glm::vec3(c.at(0), c.at(1), c.at(2));
            } else {
                fs::path file = env.at("file").get<std::string>();
                if (file.is_relative()) file = root / file;
                auto map = loadLatLongMap(file);
                PENUMBRA_TRY(map);
                scene->environment = map->environment;
                scene->environment.rotationDegrees = env.value("rotation_degrees", 0.0f);
                scene->environment.intensity = env.value("intensity", 1.0f);
            }
            RenderSettings s;
            s.width = j.at("width");
            s.height = j.at("height");
            s.maxDepth = j.at("max_depth");
            // Mitsuba's path integrator starts its roulette at rr_depth 5, beyond these depths: none;
            // a scene's roulette_depth is Mitsuba's rr_depth there, the same rule.
            s.rouletteDepth = j.value("roulette_depth", s.maxDepth + 1);
            s.quality = Quality::Reference;
            s.apertureRadius = j.value("aperture_radius", 0.0f);
            s.focusDistance = j.value("focus_distance", 5.0f);
            auto n = parseNormalStrategy(j.value("normal_strategy", std::string("none")));
            auto b = parseBrdfModel(j.value("brdf", std::string("ggx")));
            if (!n || !b) return badInput((run / "mitsuba.json").string() + ": unknown normal_strategy or brdf");
            s.normalStrategy = *n;
            s.brdf = *b;
            auto mitsubaRef = readExr(run / j.at("reference").at("exr").get<std::string>());
            PENUMBRA_TRY(mitsubaRef);
            if (mitsubaRef->width != s.width || mitsubaRef->height != s.height)
                return badInput((run / "mitsuba.json").string() + ": the reference EXR is not width x height");
            auto prepared = renderer.prepare(*scene);
            PENUMBRA_TRY(prepared);

            // Penumbra's converged image.
            RenderSettings r = s;
            r.spp = 4096; // its own error (relMSE about 1e-4 here) well under the 1e-3 target
            r.seed = 1000;
            const auto t0 = std::chrono::steady_clock::now();
            auto ours = renderer.render(*prepared, r);
            PENUMBRA_TRY(ours);
            const double ourRefMs = msSince(t0);
            auto agreement = computeMetrics(ours->mean, *mitsubaRef);
            PENUMBRA_TRY(agreement);
            const double agree = trimmedRelMse(ours->mean, *mitsubaRef);
            PENUMBRA_TRY(writeExr(run / "penumbra_reference.exr", ours->mean));

            // Penumbra's convergence: spp doubled from 1, against its own converged image
            // (Mitsuba's sweep in the JSON is against Mitsuba's).
            Strategy st{"mitsuba", run.filename().string(), s, {}, true};
            for (uint32_t spp = 1; spp <= 2048; spp *= 2)
                st.spps.push_back(spp);
            std::printf("%s: Penumbra's sweep\n", run.filename().c_str());
            auto pts = measure(renderer, *prepared, st, ours->mean, seeds);
            PENUMBRA_TRY(pts);
            std::vector<const Point*> ptrs;
            for (const Point& p : *pts)
                ptrs.push_back(&p);

            // Mitsuba's: its sweep's seeds averaged per spp, with the same metric as Penumbra's
            // points, from Mitsuba's images and reference.
            std::map<uint32_t, std::pair<std::vector<double>, std::vector<double>>> bySpp; // wall ms, relMSE
            for (const auto& e : j.at("sweep")) {
                auto img = readExr(run / e.at("exr").get<std::string>());
                PENUMBRA_TRY(img);
                if (img->width != s.width || img->height != s.height)
                    return badInput((run / e.at("exr").get<std::string>()).string() + ": not width x height");
                auto& [wall, rel] = bySpp[e.at("spp").get<uint32_t>()];
                wall.push_back(1000.0 * e.at("seconds").get<double>());
                rel.push_back(trimmedRelMse(*img, *mitsubaRef));
            }
            std::vector<Point> theirs;
            for (const auto& [spp, values] : bySpp) {
                Point p;
                p.spp = spp;
                p.wallMs = stat(values.first);
                p.relMse = stat(values.second);
                theirs.push_back(p);
            }
            std::vector<const Point*> theirPtrs;
            for (const Point& p : theirs)
                theirPtrs.push_back(&p);
            nlohmann::json sj = {{"scene", j.at("scene")},
                                 {"width", s.width},
                                 {"height", s.height},
                                 {"max_depth", s.maxDepth},
                                 {"converged_relmse_penumbra_vs_mitsuba", agree},
                                 {"converged_relmse_every_pixel", agreement->relMse},
                                 {"converged_rmse", agreement->rmse},
                                 {"penumbra_reference_spp", r.spp},
                                 {"penumbra_reference_ms", ourRefMs},
                                 {"mitsuba", j.at("mitsuba")},
                                 {"mitsuba_reference", j.at("reference")}};
            std::printf("\n%s (%ux%u, max depth %u): converged Penumbra (%u spp) against Mitsuba (%u spp): relMSE "
                        "%.3e (every pixel: %.3e; target <= 1e-3: %s)\n",
                        run.filename().c_str(), s.width, s.height, s.maxDepth, r.spp,
                        j.at("reference").at("spp").get<uint32_t>(), agree, agreement->relMse,
                        agree <= 1e-3 ? "met" : "not met");
            for (double target : {1e-2, 1e-3}) {
                const auto ourMs = timeToError(ptrs, target), theirMs = timeToError(theirPtrs, target);
                const std::string key = target > 5e-3 ? "1e-2" : "1e-3";
                sj["penumbra_ms_to_" + key] = ourMs ? nlohmann::json(*ourMs) : nlohmann::json(nullptr);
                sj["mitsuba_ms_to_" + key] = theirMs ? nlohmann::json(*theirMs) : nlohmann::json(nullptr);
                std::printf("  time to relMSE %s: Penumbra %s ms, Mitsuba %s ms", key.c_str(),
                            ourMs ? fmt("%.1f", *ourMs).c_str() : "not reached",
                            theirMs ? fmt("%.1f", *theirMs).c_str() : "not reached");
                if (ourMs && theirMs) {
                    std::printf(", ratio %.3fx\n", *ourMs / *theirMs);
                    sj["ratio_" + key] = *ourMs / *theirMs;
                } else {
                    std::printf("\n");
                }
            }
            scenes.push_back(sj);
        } catch (const nlohmann::json::exception& e) {
            return badInput((run / "mitsuba.json").string() + ": " + e.what());
        }
    }
    report["mitsuba_comparison"] = scenes;
    return {};
}

} // namespace

} // namespace penumbra::bench
