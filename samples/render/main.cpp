// penumbra-render: parse options, render, write the image, optionally print stats.
// Every failure is one line on stderr: "penumbra-render: <what>: <problem>".
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "cli_options.h"
#include "penumbra/environment.h"
#include "penumbra/gltf.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "penumbra/version.h"
#include "progress_line.h"

namespace {

using namespace penumbra;

int fail(const Error& e) {
    std::fprintf(stderr, "penumbra-render: %s\n", e.message.c_str());
    if (e.kind == ErrorKind::Cancelled) return 130; // as a shell reports a Ctrl+C
    return e.kind == ErrorKind::BadInput ? 2 : 1;
}

std::string jsonString(const std::string& s) {
    std::string r = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\')
            r += '\\', r += c;
        else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof(buf), "\\u%04x", c);
            r += buf;
        } else
            r += c;
    }
    return r + "\"";
}

int listDevices() {
    auto devices = Renderer::listDevices();
    if (!devices) return fail(devices.error());
    for (const DeviceReport& d : *devices) {
        std::printf("[%u] %s (%s, Vulkan %s, %s): ", d.index, d.name.c_str(), d.kind.c_str(), d.apiVersion.c_str(),
                    d.driver.c_str());
        if (d.rejections.empty()) std::printf("usable\n");
        for (size_t i = 0; i < d.rejections.size(); ++i)
            std::printf("%s%s", i ? ", " : "rejected: ", d.rejections[i].c_str());
        if (!d.rejections.empty()) std::printf("\n");
    }
    return 0;
}

void printStats(const Renderer& r, const cli::CliOptions& o, const RenderOutput& out, double totalMs) {
    const FrameTimings& t = out.timings;
    std::printf("{\n  \"device\": %s,\n  \"driver\": %s,\n", jsonString(r.device().name).c_str(),
                jsonString(r.device().driver).c_str());
    std::printf("  \"width\": %u, \"height\": %u, \"spp\": %u, \"seed\": %llu, \"camera\": %u,\n", o.settings.width,
                o.settings.height, out.spp, static_cast<unsigned long long>(o.settings.seed), o.settings.camera);
    std::printf("  \"quality\": %s, \"debug_view\": %s,\n",
                jsonString(std::string(toString(o.settings.quality))).c_str(),
                jsonString(std::string(toString(o.settings.debugView))).c_str());
    std::printf("  \"output_encoding\": %s,\n", jsonString(std::string(toString(o.settings.encoding))).c_str());
    const ExposureReport& e = out.exposure;
    std::printf("  \"tonemap\": %s,\n", jsonString(std::string(toString(o.settings.tonemap))).c_str());
    std::printf("  \"exposure\": {\"mode\": %s, \"ev\": %.6f",
                jsonString(std::string(toString(o.settings.exposureMode))).c_str(), double(e.ev));
    if (e.metered)
        std::printf(", \"metered_ev\": %.6f, \"log_average_luminance\": %.6g, \"metered_pixels\": %u",
                    double(e.meteredEv), double(e.logAverage), e.pixels);
    std::printf("},\n");
    std::printf("  \"passes\": [");
    for (size_t i = 0; i < t.passes.size(); ++i)
        std::printf("%s\n    {\"name\": %s, \"gpu_ms\": %.3f, \"count\": %u}", i ? "," : "",
                    jsonString(t.passes[i].name).c_str(), t.passes[i].gpuMs, t.passes[i].count);
    std::printf("\n  ],\n  \"gpu_total_ms\": %.3f,\n", t.gpuTotalMs);
    const PathStats& p = out.paths;
    if (p.paths)
        std::printf("  \"paths\": {\"count\": %llu, \"rays\": %llu, \"node_visits\": %llu, \"mean_length\": %.3f, "
                    "\"rejected\": %llu},\n",
                    static_cast<unsigned long long>(p.paths), static_cast<unsigned long long>(p.rays),
                    static_cast<unsigned long long>(p.nodeVisits), double(p.interactions) / double(p.paths),
                    static_cast<unsigned long long>(p.rejected));
    if (!p.kernels.empty()) {
        std::printf("  \"kernels\": [");
        for (size_t i = 0; i < p.kernels.size(); ++i) {
            const KernelStats& k = p.kernels[i];
            std::printf("%s\n    {\"name\": %s, \"key\": %s, \"dispatches\": %llu, \"items\": %llu, \"lanes\": %llu, "
                        "\"occupancy\": %.4f}",
                        i ? "," : "", jsonString(k.name).c_str(), jsonString(k.key).c_str(),
                        static_cast<unsigned long long>(k.dispatches), static_cast<unsigned long long>(k.items),
                        static_cast<unsigned long long>(k.lanes), k.occupancy());
        }
        std::printf("\n  ],\n");
    }
    std::printf("  \"cpu_ms\": {\"upload\": %.3f, \"render\": %.3f, \"readback\": %.3f, \"total\": %.3f},\n",
                t.uploadMs, t.renderMs, t.readbackMs, totalMs);
    std::printf("  \"features\": %s\n}\n", out.features.json(2).c_str());
}

} // namespace

int main(int argc, char** argv) {
    const auto start = std::chrono::steady_clock::now();
    auto parsed = cli::parse(argc, argv);
    if (!parsed) return fail(parsed.error());
    const cli::CliOptions& o = *parsed;
    if (o.help) {
        std::fputs(cli::usage(), stdout);
        return 0;
    }
    if (o.version) {
        std::fputs(versionReport("penumbra-render", o.device).c_str(), stdout);
        return 0;
    }
    if (o.listDevices) return listDevices();

    static const char* const kOutputs[] = {".png", ".exr", nullptr};
    if (auto ok = checkOutputPath(o.out, kOutputs); !ok) return fail(ok.error());

    // The scene is read before the device is created: a bad file costs no Vulkan start-up.
    auto scene = o.scene.empty() ? Result<Scene>(makeDemoScene()) : loadGltf(o.scene, o.gltfLimits);
    if (!scene) return fail(scene.error());
    if (auto env = cli::applyEnvironmentOptions(o, scene->environment, "penumbra-render"); !env)
        return fail(env.error());
    if (o.explain != cli::CliOptions::Explain::No) { // decided from the scene and settings alone: no device
        const FeatureSet features = analyzeFeatures(*scene, o.settings);
        if (o.explain == cli::CliOptions::Explain::Json)
            std::printf("%s\n", features.json().c_str());
        else
            std::fputs(features.text().c_str(), stdout);
        return 0;
    }
    auto renderer = Renderer::create({o.validation, o.device});
    if (!renderer) return fail(renderer.error());
    const bool terminal = isatty(fileno(stderr)) != 0;
    cli::ProgressLine progress(stderr, !o.quiet && (terminal || o.progress), terminal);
    cli::ProgressLine::catchInterrupt();
    auto out = renderer->render(*scene, o.settings, progress.callback());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!out) {
        progress.finish("");
        if (out.error().kind == ErrorKind::Cancelled) return fail(cancelled(out.error().message + ": nothing written"));
        return fail(out.error());
    }
    progress.finish("penumbra-render: " + std::to_string(out->spp) + " samples of " + std::to_string(o.settings.width) +
                    "x" + std::to_string(o.settings.height) + " in " + cli::ProgressLine::duration(seconds));
    if (renderer->validationEnabled() && renderer->validationMessageCount() > 0)
        return fail(renderFailure(std::to_string(renderer->validationMessageCount()) +
                                  " validation message(s) during the render (printed above)"));

    const bool exr = std::filesystem::path(o.out).extension() == ".exr";
    auto written = exr ? writeExr(o.out, out->mean) : writePng(o.out, out->display);
    if (!written) return fail(written.error());
    if (o.stats) {
        const double totalMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        printStats(*renderer, o, *out, totalMs);
    }
    return 0;
}
