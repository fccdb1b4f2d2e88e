// penumbra-bench passes (see passes_bench.h).
#include "passes_bench.h"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define PENUMBRA_HAVE_CALLGRIND 1
#else
#define PENUMBRA_HAVE_CALLGRIND 0
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "io/file_util.h"
#include "penumbra/environment.h"
#include "penumbra/gltf.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"

namespace penumbra::bench {

namespace fs = std::filesystem;

namespace {

// The scene to time: the demo, or a glTF file; a lat-long map in place of its environment.
// Read before the device is created, so a bad file costs no Vulkan start-up.
Result<Scene> loadBenchScene(const std::string& scene, const std::string& env) {
    auto loaded = scene.empty() ? Result<Scene>(makeDemoScene()) : loadGltf(scene);
    PENUMBRA_TRY(loaded);
    if (!env.empty()) {
        auto map = loadLatLongMap(env);
        PENUMBRA_TRY(map);
        loaded->environment = map->environment; // intensity 1, no rotation
    }
    return loaded;
}

std::string describe(const std::string& scene, const std::string& env) {
    std::string s = scene.empty() ? "the demo scene" : scene;
    if (!env.empty()) s += " under " + env;
    return s;
}

std::string loadAverage() {
    double l[3] = {0, 0, 0};
    if (getloadavg(l, 3) != 3) return "unknown";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", l[0], l[1], l[2]);
    return buf;
}

struct Frame {
    double wallMs = 0.0; // the whole render call: record, submit, passes, wait, readback
    FrameTimings timings;
};

// One raster frame, timed by the wall clock around the call.
Result<Frame> timeFrame(Renderer& renderer, const PreparedScene& scene, const RenderSettings& s, RenderOutput* keep) {
    const auto t0 = std::chrono::steady_clock::now();
    auto out = renderer.render(scene, s);
    PENUMBRA_TRY(out);
    Frame f{msSince(t0), out->timings};
    if (keep) *keep = std::move(*out);
    return f;
}

void printPassTable(const FrameTimings& t) {
    std::printf("  %-12s %10s %6s\n", "pass", "GPU ms", "runs");
    for (const PassTiming& p : t.passes)
        std::printf("  %-12s %10.2f %6u\n", p.name.c_str(), p.gpuMs, p.count);
    std::printf("  %-12s %10.2f\n", "GPU total", t.gpuTotalMs);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Result<nlohmann::json> readJson(const fs::path& path) {
    auto bytes = io::readFile(path, uint64_t(16) << 20);
    PENUMBRA_TRY(bytes);
    auto j = nlohmann::json::parse(bytes->begin(), bytes->end(), nullptr, false);
    if (j.is_discarded()) return badInput(path.string() + ": not valid JSON");
    return j;
}

// Whether two paths name the same file (either may not exist).
bool sameFile(const fs::path& a, const fs::path& b) {
    std::error_code ea, eb;
    const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
    return !ea && !eb && ca == cb;
}

// How far `c` is from `ref`: the largest of the position's distance over the distance to the
// target, the angle between the view directions and between the up vectors, and the
// field-of-view difference (radians).
double cameraDifference(const Camera& c, const Camera& ref) {
    const glm::vec3 d = glm::normalize(c.target - c.position), dr = glm::normalize(ref.target - ref.position);
    const float scale = std::max(glm::length(ref.target - ref.position), 1e-6f);
    const auto angle = [](glm::vec3 a, glm::vec3 b) {
        return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f));
    };
    return std::max({double(glm::length(c.position - ref.position) / scale), double(angle(d, dr)),
                     double(angle(c.up, ref.up)), double(std::abs(c.yFov - ref.yFov))});
}

// The two display images side by side, Penumbra's on the left.
Image8 sideBySide(const Image8& left, const Image8& right) {
    Image8 out(left.width + right.width, std::max(left.height, right.height));
    for (uint32_t y = 0; y < out.height; ++y) {
        for (uint32_t x = 0; x < out.width; ++x) {
            uint8_t* p = out.at(x, y);
            const bool isLeft = x < left.width;
            const Image8& src = isLeft ? left : right;
            const uint32_t sx = isLeft ? x : x - left.width;
            if (y < src.height)
                std::copy_n(src.at(sx, y), 4, p);
            else
                p[3] = 255;
        }
    }
    return out;
}

ImageF toFloat(const Image8& im) {
    ImageF f(im.width, im.height);
    for (size_t i = 0; i < im.pixels.size(); ++i)
        f.pixels[i] = float(im.pixels[i]);
    return f;
}

Result<void> compareWithFilament(const PassesBenchOptions& o) {
    const fs::path dir = o.vsFilament;
    const fs::path jsonPath = dir / "filament.json";
    if (!fs::is_regular_file(jsonPath))
        return badInput("--vs-filament " + dir.string() +
                        ": no filament.json there (run scripts/filament-reference.sh)");
    auto jr = readJson(jsonPath);
    PENUMBRA_TRY(jr);
    const nlohmann::json& j = *jr;
    std::string sceneFile, envFile, tonemapName, fillyVersion, gl, cameraSource;
    uint32_t width = 0, height = 0, filamentFrames = 0;
    double filamentMedian = 0.0, filamentMin = 0.0;
    float envIntensity = 1.0f, envRotation = 0.0f;
    fs::path imagePath;
    Camera cam;
    try {
        sceneFile = j.at("scene").get<std::string>();
        envFile = j.at("environment").get<std::string>();
        envIntensity = j.value("environment_intensity", 1.0f);
        envRotation = j.value("environment_rotation_degrees", 0.0f);
        width = j.at("width").get<uint32_t>();
        height = j.at("height").get<uint32_t>();
        tonemapName = j.at("penumbra_tonemap").get<std::string>();
        filamentMedian = j.at("median_ms").get<double>();
        filamentMin = j.at("min_ms").get<double>();
        filamentFrames = j.at("frames").get<uint32_t>();
        fillyVersion = j.value("filly_version", std::string("?"));
        gl = j.value("gl", std::string());
        imagePath = dir / j.at("image").get<std::string>();
        const nlohmann::json& c = j.at("camera");
        const auto vec = [&](const char* key) {
            const auto v = c.at(key).get<std::vector<float>>();
            if (v.size() != 3) throw nlohmann::json::type_error::create(302, std::string(key) + " needs 3 numbers", &c);
            return glm::vec3(v[0], v[1], v[2]);
        };
        cam.name = "Filament's camera";
        cam.position = vec("position");
        cam.target = vec("target");
        cam.up = vec("up");
        cam.yFov = c.at("yfov").get<float>();
        cam.zNear = c.at("znear").get<float>();
        cam.zFar = c.at("zfar").get<float>();
        cameraSource = c.value("source", std::string("the camera recorded there"));
    } catch (const nlohmann::json::exception& e) {
        return badInput(jsonPath.string() + ": " + e.what());
    }
    if (width == 0 || height == 0 || width > RenderSettings::kMaxDimension || height > RenderSettings::kMaxDimension)
        return badInput(jsonPath.string() + ": width and height must be in 1.." +
                        std::to_string(RenderSettings::kMaxDimension));
    PENUMBRA_TRY(validateCamera(cam, jsonPath.string() + ": camera"));
    const auto tonemap = parseTonemap(tonemapName);
    if (!tonemap) return badInput(jsonPath.string() + ": unknown penumbra_tonemap '" + tonemapName + "'");
    // What DIR was rendered from decides; a flag that says otherwise is a mistake worth a stop.
    if (!o.scene.empty() && !sameFile(o.scene, sceneFile))
        return badInput("--scene " + o.scene + ": " + jsonPath.string() + " was rendered from " + sceneFile);
    if (!o.env.empty() && !sameFile(o.env, envFile))
        return badInput("--env " + o.env + ": " + jsonPath.string() + " was rendered under " + envFile);
    if (o.width && (o.width != width || o.height != height))
        return badInput("--width/--height " + std::to_string(o.width) + "x" + std::to_string(o.height) + ": " +
                        jsonPath.string() + " is " + std::to_string(width) + "x" + std::to_string(height));
    auto filamentImage = readPng(imagePath);
    PENUMBRA_TRY(filamentImage);
    if (filamentImage->width != width || filamentImage->height != height)
        return badInput(imagePath.string() + ": not " + std::to_string(width) + "x" + std::to_string(height));

    auto scene = loadBenchScene(sceneFile, envFile);
    PENUMBRA_TRY(scene);
    scene->environment.intensity = envIntensity;
    scene->environment.rotationDegrees = envRotation;
    PENUMBRA_TRY(validateEnvironment(scene->environment));
    const double camDiff = cameraDifference(cam, scene->cameras.at(0));
    auto renderer = Renderer::create({false, o.device});
    PENUMBRA_TRY(renderer);
    auto prepared = renderer->prepare(*scene);
    PENUMBRA_TRY(prepared);

    RenderSettings s;
    s.width = width;
    s.height = height;
    s.spp = 1;
    s.readBackRadiance = false; // an interactive frame: the display image only
    s.view = cam;               // exactly Filament's view (the same as the scene's camera 0, checked below)
    s.tonemap = *tonemap;
    // Filament's lobe: the height-correlated Smith term and multiple-scattering compensation,
    // both of which Penumbra has as options (its default is glTF's separable Smith, uncompensated).
    s.brdf = BrdfModel::GgxCorrelated;
    s.energyCompensation = true;
    const uint32_t frames = o.framesGiven ? o.frames : std::clamp(filamentFrames, 1u, 1000u);
    std::printf("penumbra-bench passes --vs-filament %s: device %s (%s)\n", dir.c_str(),
                renderer->device().name.c_str(), renderer->device().driver.c_str());
    std::printf("  %s (intensity %g, rotation %g degrees), %ux%u, raster quality, 1 sample per pixel, tone mapping "
                "%s, EV 0, --brdf %s with energy compensation (as Filament's lobe)\n",
                describe(sceneFile, envFile).c_str(), double(envIntensity), double(envRotation), width, height,
                tonemapName.c_str(), std::string(toString(s.brdf)).c_str());
    std::printf("  camera: %s, as Filament's; %s\n", cameraSource.c_str(),
                camDiff < 1e-4 ? "the same as Penumbra's own camera 0 of the scene"
                               : ("differs from Penumbra's own camera 0 of the scene by " + std::to_string(camDiff) +
                                  " (relative position or radians)")
                                     .c_str());

    RenderOutput last;
    auto warm = timeFrame(*renderer, *prepared, s, nullptr); // targets, skybox cube, pipelines
    PENUMBRA_TRY(warm);
    std::vector<double> wall;
    Frame fastest;
    fastest.wallMs = 1e30;
    for (uint32_t f = 0; f < frames; ++f) {
        auto fr = timeFrame(*renderer, *prepared, s, f + 1 == frames ? &last : nullptr);
        PENUMBRA_TRY(fr);
        wall.push_back(fr->wallMs);
        if (fr->wallMs < fastest.wallMs) fastest = *fr;
    }
    const double ourMedian = median(wall);
    std::printf("\nPenumbra: first frame %.1f ms; %u frames after it: median %.1f ms, fastest %.1f ms (wall clock of "
                "the render call: record, submit, passes, wait, readback of the display image)\n",
                warm->wallMs, frames, ourMedian, fastest.wallMs);
    std::printf("  the fastest frame, per pass:\n");
    printPassTable(fastest.timings);
    std::printf("Filament (filly %s%s%s): %u frames after the first: median %.1f ms, fastest %.1f ms (wall clock "
                "of render() + read(): submission, passes, readback of the 8-bit image), from %s\n",
                fillyVersion.c_str(), gl.empty() ? "" : "; ", gl.c_str(), filamentFrames, filamentMedian, filamentMin,
                jsonPath.c_str());
    const double ratioMedian = ourMedian / filamentMedian, ratioMin = fastest.wallMs / filamentMin;
    std::printf("\nRatio Penumbra / Filament: median %.2f, fastest %.2f (above 1: Penumbra is slower). Load average "
                "now %s; when Filament ran %s.\n",
                ratioMedian, ratioMin, loadAverage().c_str(),
                j.contains("machine") && j["machine"].contains("load_average")
                    ? j["machine"]["load_average"].dump().c_str()
                    : "not recorded");

    auto metrics = computeMetrics(toFloat(last.display), toFloat(*filamentImage));
    PENUMBRA_TRY(metrics);
    std::printf("Images: RMS difference %.1f, 99th percentile %.0f, largest %.0f (8-bit sRGB levels, R G B)\n",
                metrics->rmse, metrics->percentileAbs, metrics->maxAbs);
    const fs::path ours = dir / "penumbra.png", both = dir / "penumbra_vs_filament.png";
    PENUMBRA_TRY(writePng(ours, last.display));
    PENUMBRA_TRY(writePng(both, sideBySide(last.display, *filamentImage)));
    std::printf("Wrote %s (Penumbra raster left, Filament right) and %s\n", both.c_str(), ours.c_str());

    nlohmann::json report = {{"scene", sceneFile},
                             {"environment", envFile},
                             {"environment_intensity", envIntensity},
                             {"environment_rotation_degrees", envRotation},
                             {"width", width},
                             {"height", height},
                             {"tonemap", tonemapName},
                             {"brdf", std::string(toString(s.brdf))},
                             {"energy_compensation", s.energyCompensation},
                             {"device", renderer->device().name},
                             {"driver", renderer->device().driver},
                             {"frames", frames},
                             {"penumbra_first_frame_ms", warm->wallMs},
                             {"penumbra_median_ms", ourMedian},
                             {"penumbra_min_ms", fastest.wallMs},
                             {"penumbra_frame_ms", wall},
                             {"filament_median_ms", filamentMedian},
                             {"filament_min_ms", filamentMin},
                             {"ratio_median", ratioMedian},
                             {"ratio_min", ratioMin},
                             {"camera_difference", camDiff},
                             {"image_rms_levels", metrics->rmse},
                             {"image_p99_levels", metrics->percentileAbs},
                             {"load_average", loadAverage()}};
    const std::string text = report.dump(2) + "\n";
    const std::vector<uint8_t> bytes(text.begin(), text.end());
    PENUMBRA_TRY(io::writeAtomically(dir / "penumbra_vs_filament.json",
                                     [&](const fs::path& tmp) { return io::writeBytes(tmp, bytes); }));
    return {};
}

// Callgrind's client requests (no-ops outside valgrind), where its header was found.
void startInstrumentation() {
#if PENUMBRA_HAVE_CALLGRIND
    CALLGRIND_START_INSTRUMENTATION;
#endif
}

void stopInstrumentation() {
#if PENUMBRA_HAVE_CALLGRIND
    CALLGRIND_STOP_INSTRUMENTATION;
#endif
}

} // namespace

Result<void> runPassesBench(const PassesBenchOptions& o) {
    if (o.callgrind && !PENUMBRA_HAVE_CALLGRIND)
        return badInput("passes: --callgrind: this build has no valgrind/callgrind.h (install valgrind and rebuild)");
    if (!o.vsFilament.empty()) return compareWithFilament(o);
    auto loaded = loadBenchScene(o.scene, o.env);
    PENUMBRA_TRY(loaded);
    auto renderer = Renderer::create({false, o.device});
    PENUMBRA_TRY(renderer);
    auto scene = renderer->prepare(*loaded);
    PENUMBRA_TRY(scene);
    std::printf("penumbra-bench passes: device %s, %s in raster quality, 1 sample per pixel, the display image read "
                "back, fastest of %u frames\n",
                renderer->device().name.c_str(), describe(o.scene, o.env).c_str(), o.frames);
    const Camera& cam = loaded->cameras.at(0);
    std::printf("camera 0 '%s': at (%.3g, %.3g, %.3g), toward (%.3g, %.3g, %.3g), vertical field of view %.1f "
                "degrees\n",
                cam.name.c_str(), cam.position.x, cam.position.y, cam.position.z, cam.target.x, cam.target.y,
                cam.target.z, double(cam.yFov) * 180.0 / 3.14159265358979);
    struct Size {
        uint32_t w, h;
    };
    std::vector<Size> sizes = {{640, 360}, {1280, 720}};
    if (o.width) sizes = {{o.width, o.height}};
    double frame720 = -1.0;
    for (const Size& size : sizes) {
        RenderSettings s;
        s.width = size.w;
        s.height = size.h;
        s.spp = 1;
        s.readBackRadiance = false; // an interactive frame: the display image only
        Frame best;
        best.wallMs = 1e30;
        if (o.callgrind) { // pipelines compiled, targets made: the timed frames alone are counted
            auto warm = timeFrame(*renderer, *scene, s, nullptr);
            PENUMBRA_TRY(warm);
            startInstrumentation();
        }
        for (uint32_t f = 0; f < o.frames; ++f) {
            auto fr = timeFrame(*renderer, *scene, s, nullptr);
            PENUMBRA_TRY(fr);
            if (fr->wallMs < best.wallMs) best = *fr;
        }
        if (o.callgrind) stopInstrumentation();
        std::printf("\n%ux%u: frame %.1f ms wall clock (record, submit, passes, wait: %.1f; readback %.1f)\n", size.w,
                    size.h, best.wallMs, best.timings.renderMs, best.timings.readbackMs);
        printPassTable(best.timings);
        if (size.w == 1280 && size.h == 720) frame720 = best.wallMs;
    }
    std::printf("\nScene preparation, once: %.1f ms (upload, lighting cubes); the skybox cube is made by the first "
                "frame of each size. Load average %s.\n",
                scene->prepareMs(), loadAverage().c_str());
    if (frame720 >= 0.0)
        std::printf("\nTarget: a 1280x720 raster-quality frame under 33 ms: %.1f ms (%s). GPU timestamps on lavapipe "
                    "split its threaded work unevenly between passes; the frame time is the wall clock.\n",
                    frame720, frame720 < 33.0 ? "met" : "not met");
    return {};
}

} // namespace penumbra::bench
