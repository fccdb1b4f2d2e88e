// Table-driven option parsing: every option names its value kind and range, so every
// error message says which option, what it got, and what it expects.
#include "cli_options.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string_view>
#include <vector>

namespace penumbra::cli {

namespace {

// The whole of `v` as an integer, or nothing.
template <typename T> std::optional<T> readInteger(std::string_view v) {
    T x{};
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (ec != std::errc() || end != v.data() + v.size() || v.empty()) return std::nullopt;
    return x;
}

template <typename T> Result<T> parseInteger(std::string_view opt, std::string_view v, T lo, T hi) {
    const std::optional<T> x = readInteger<T>(v);
    if (!x || *x < lo || *x > hi)
        return badInput(std::string(opt) + ": expected an integer in " + std::to_string(lo) + ".." +
                        std::to_string(hi) + ", got '" + std::string(v) + "'");
    return *x;
}

// An integer that penumbra/settings.h's `valid` accepts; the error says `range`, its text.
template <typename T>
Result<T> parseSetting(std::string_view opt, std::string_view v, bool (*valid)(T), std::string_view range) {
    const std::optional<T> x = readInteger<T>(v);
    if (!x || !valid(*x))
        return badInput(std::string(opt) + ": expected " + std::string(range) + ", got '" + std::string(v) + "'");
    return *x;
}

Result<float> parseFloat(std::string_view opt, std::string_view v, float lo, float hi) {
    float x = 0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (ec != std::errc() || end != v.data() + v.size() || v.empty() || !std::isfinite(x) || x < lo || x > hi)
        return badInput(std::string(opt) + ": expected a number in " + std::to_string(lo) + ".." + std::to_string(hi) +
                        ", got '" + std::string(v) + "'");
    return x;
}

Result<glm::vec3> parseColor(std::string_view opt, std::string_view v) {
    glm::vec3 c(0.0f);
    size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = v.find(',', start);
        const std::string_view part = v.substr(start, (i < 2 ? comma : v.size()) - start);
        auto x = (i < 2 && comma == std::string_view::npos) ? Result<float>(badInput(""))
                                                            : parseFloat(opt, part, 0.0f, 1e6f);
        if (!x)
            return badInput(std::string(opt) + ": expected three numbers R,G,B in 0..1e6, got '" + std::string(v) +
                            "'");
        c[i] = *x;
        start = comma + 1;
    }
    return c;
}

struct Option {
    const char* name;
    bool takesValue;
    std::function<Result<void>(CliOptions&, std::string_view)> apply;
};

template <typename T> Result<void> assign(T& target, Result<T> value) {
    PENUMBRA_TRY(value);
    target = *value;
    return {};
}

// An option naming one value of a settings enum by its name in penumbra/settings.h's table,
// which its error message lists: a new value needs no edit here.
template <SettingsEnum E> Option enumOption(const char* name, E RenderSettings::*member) {
    auto apply = [name, member](CliOptions& o, std::string_view v) -> Result<void> {
        const std::optional<E> e = parseEnum<E>(v);
        if (!e) return badInput(std::string(name) + ": expected " + nameList<E>() + ", got '" + std::string(v) + "'");
        o.settings.*member = *e;
        return {};
    };
    return {name, true, apply};
}

// The effects --force-effect may name (isForceable), as an English list.
std::string forceableEffects() {
    std::vector<std::string_view> names;
    for (uint32_t e = 0; e < kEffectCount; ++e)
        if (isForceable(Effect(e))) names.push_back(toString(Effect(e)));
    return englishList(names);
}

const std::vector<Option>& options() {
    constexpr uint32_t kMaxDim = RenderSettings::kMaxDimension;
    static const std::vector<Option> table = {
        {"--help", false,
         [](CliOptions& o, std::string_view) {
             o.help = true;
             return Result<void>();
         }},
        {"--version", false,
         [](CliOptions& o, std::string_view) {
             o.version = true;
             return Result<void>();
         }},
        {"--progress", false,
         [](CliOptions& o, std::string_view) {
             o.progress = true;
             return Result<void>();
         }},
        {"--quiet", false,
         [](CliOptions& o, std::string_view) {
             o.quiet = true;
             return Result<void>();
         }},
        {"--list-devices", false,
         [](CliOptions& o, std::string_view) {
             o.listDevices = true;
             return Result<void>();
         }},
        {"--stats", false,
         [](CliOptions& o, std::string_view) {
             o.stats = true;
             return Result<void>();
         }},
        {"--explain", false,
         [](CliOptions& o, std::string_view) {
             o.explain = CliOptions::Explain::Text;
             return Result<void>();
         }},
        {"--explain=json", false,
         [](CliOptions& o, std::string_view) {
             o.explain = CliOptions::Explain::Json;
             return Result<void>();
         }},
        {"--force-effect", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             for (std::string_view rest = v;;) {
                 const size_t comma = rest.find(',');
                 const std::string_view name = rest.substr(0, comma);
                 const std::optional<Effect> e = parseEffect(name);
                 if (!e || !isForceable(*e))
                     return badInput("--force-effect: '" + std::string(name) +
                                     "' is not an effect that can be forced (" + forceableEffects() + ")");
                 o.settings.forcedEffects |= effectBit(*e);
                 if (comma == std::string_view::npos) break;
                 rest = rest.substr(comma + 1);
             }
             return Result<void>();
         }},
        {"--limit", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             const size_t eq = v.find('=');
             if (eq == std::string_view::npos)
                 return badInput("--limit: expected NAME=VALUE, got '" + std::string(v) + "'");
             const std::string_view name = v.substr(0, eq);
             auto value = parseInteger<uint64_t>("--limit " + std::string(name), v.substr(eq + 1), 1, UINT64_MAX);
             PENUMBRA_TRY(value);
             if (name == "env-side") {
                 if (*value > kMaxImageDimension)
                     return badInput("--limit env-side: at most " + std::to_string(kMaxImageDimension));
                 o.envLimits.maxDimension = uint32_t(*value);
                 return {};
             }
             if (name == "env-texels") return o.envLimits.maxTexels = *value, Result<void>();
             auto set = o.gltfLimits.set(name, *value);
             if (!set) return badInput("--limit: " + set.error().message + ", env-side, env-texels");
             return {};
         }},
        {"--allow-outside-uris", false,
         [](CliOptions& o, std::string_view) {
             o.gltfLimits.urisOutsideFolder = true;
             return Result<void>();
         }},
        enumOption("--sampler", &RenderSettings::sampleSequence),
        enumOption("--path-kernel", &RenderSettings::pathKernel),
        enumOption("--bvh-quality", &RenderSettings::bvhQuality),
        {"--roulette-depth", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.rouletteDepth,
                           parseInteger<uint32_t>("--roulette-depth", v, 1, RenderSettings::kMaxDepth));
         }},
        {"--validation", false,
         [](CliOptions& o, std::string_view) {
             o.validation = true;
             return Result<void>();
         }},
        {"--device", true,
         [](CliOptions& o, std::string_view v) {
             if (v.empty()) return Result<void>(badInput("--device: expected a device index or name"));
             o.device = v;
             return Result<void>();
         }},
        {"--scene", true,
         [](CliOptions& o, std::string_view v) {
             if (v.empty()) return Result<void>(badInput("--scene: expected a .gltf or .glb file"));
             o.scene = v;
             return Result<void>();
         }},
        {"--env", true,
         [](CliOptions& o, std::string_view v) {
             if (v.empty()) return Result<void>(badInput("--env: expected a lat-long .exr or .hdr file"));
             o.envFile = v;
             return Result<void>();
         }},
        {"--env-color", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             auto c = parseColor("--env-color", v);
             PENUMBRA_TRY(c);
             o.envColor = *c;
             return Result<void>();
         }},
        {"--env-sky", false,
         [](CliOptions& o, std::string_view) {
             o.envSky = true;
             return Result<void>();
         }},
        {"--no-env", false,
         [](CliOptions& o, std::string_view) {
             o.noEnv = true;
             return Result<void>();
         }},
        {"--env-intensity", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             auto x = parseFloat("--env-intensity", v, 0.0f, 1e6f);
             PENUMBRA_TRY(x);
             o.envIntensity = *x;
             return Result<void>();
         }},
        {"--env-rotation", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             auto x = parseFloat("--env-rotation", v, -3600.0f, 3600.0f);
             PENUMBRA_TRY(x);
             o.envRotation = *x;
             return Result<void>();
         }},
        {"--out", true,
         [](CliOptions& o, std::string_view v) {
             o.out = v;
             return Result<void>();
         }},
        {"--width", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.width, parseInteger<uint32_t>("--width", v, 1, kMaxDim));
         }},
        {"--height", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.height, parseInteger<uint32_t>("--height", v, 1, kMaxDim));
         }},
        {"--spp", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.spp, parseInteger<uint32_t>("--spp", v, 1, RenderSettings::kMaxSpp));
         }},
        {"--seed", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.seed, parseInteger<uint64_t>("--seed", v, 0, UINT64_MAX));
         }},
        {"--camera", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.camera, parseInteger<uint32_t>("--camera", v, 0, 65535));
         }},
        {"--exposure", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             if (v == "auto") {
                 o.settings.exposureMode = ExposureMode::Auto;
                 return {};
             }
             auto x = parseFloat("--exposure", v, -64.0f, 64.0f);
             if (!x)
                 return badInput("--exposure: expected a number in -64..64 (EV) or auto, got '" + std::string(v) + "'");
             o.settings.exposureMode = ExposureMode::Manual;
             o.settings.exposure = *x;
             return {};
         }},
        enumOption("--output-encoding", &RenderSettings::encoding),
        enumOption("--brdf", &RenderSettings::brdf),
        {"--energy-compensation", false,
         [](CliOptions& o, std::string_view) {
             o.settings.energyCompensation = true;
             return Result<void>();
         }},
        {"--env-cube-size", true,
         [](CliOptions& o, std::string_view v) {
             return assign(
                 o.settings.environmentCubeSize,
                 parseSetting<uint32_t>("--env-cube-size", v, isValidEnvironmentCubeSize, kEnvironmentCubeSizeRange));
         }},
        enumOption("--tonemap", &RenderSettings::tonemap),
        enumOption("--normal-strategy", &RenderSettings::normalStrategy),
        enumOption("--quality", &RenderSettings::quality),
        {"--max-depth", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.maxDepth, parseInteger<uint32_t>("--max-depth", v, 1, RenderSettings::kMaxDepth));
         }},
        enumOption("--sampling", &RenderSettings::sampling),
        {"--aperture", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             auto x = parseFloat("--aperture", v, 0.0f, 1e4f);
             PENUMBRA_TRY(x);
             o.settings.apertureRadius = *x;
             return Result<void>();
         }},
        {"--focus-distance", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             auto x = parseFloat("--focus-distance", v, 1e-4f, 1e7f);
             PENUMBRA_TRY(x);
             o.settings.focusDistance = *x;
             return Result<void>();
         }},
        {"--aperture-blades", true,
         [](CliOptions& o, std::string_view v) {
             return assign(o.settings.apertureBlades,
                           parseSetting<uint32_t>("--aperture-blades", v, isValidApertureBlades, kApertureBladesRange));
         }},
        {"--clamp", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             auto x = parseFloat("--clamp", v, 0.0f, 1e30f);
             PENUMBRA_TRY(x);
             o.settings.radianceClamp = *x;
             return Result<void>();
         }},
        enumOption("--env-sampling", &RenderSettings::environmentSampling),
        {"--focus-at", true,
         [](CliOptions& o, std::string_view v) -> Result<void> {
             const size_t comma = v.find(',');
             auto x = parseInteger<uint32_t>("--focus-at", v.substr(0, comma), 0, kMaxDim - 1);
             auto y = comma == std::string_view::npos
                          ? Result<uint32_t>(badInput(""))
                          : parseInteger<uint32_t>("--focus-at", v.substr(comma + 1), 0, kMaxDim - 1);
             if (!x || !y)
                 return badInput("--focus-at: expected a pixel X,Y (integers from 0), got '" + std::string(v) + "'");
             o.settings.focusAt = glm::uvec2(*x, *y);
             return Result<void>();
         }},
        enumOption("--dof", &RenderSettings::depthOfField),
        enumOption("--debug-view", &RenderSettings::debugView),
    };
    return table;
}

} // namespace

// The command line's environment choices replace the scene's.
Result<void> applyEnvironmentOptions(const CliOptions& o, Environment& env, const char* program) {
    if (!o.envFile.empty()) {
        auto map = loadLatLongMap(o.envFile, o.envLimits);
        PENUMBRA_TRY(map);
        if (!o.quiet) {
            std::fprintf(stderr, "%s: loaded %s\n", program, map->summary().c_str());
            if (!map->note().empty()) std::fprintf(stderr, "%s: %s\n", program, map->note().c_str());
        }
        env = map->environment;
    } else if (o.envColor) {
        env = Environment{};
        env.kind = EnvironmentKind::Uniform;
        env.color = *o.envColor;
    } else if (o.envSky) {
        const SkyDescription sky = env.kind == EnvironmentKind::Sky ? env.sky : SkyDescription{};
        env = Environment{};
        env.kind = EnvironmentKind::Sky;
        env.sky = sky; // a scene's own sky (the demo's matches its sun) is kept
    } else if (o.noEnv) {
        env = Environment{};
    }
    if (o.envIntensity) env.intensity = *o.envIntensity;
    if (o.envRotation) env.rotationDegrees = *o.envRotation;
    return validateEnvironment(env);
}

Result<CliOptions> parse(int argc, const char* const* argv) {
    CliOptions o;
    for (int i = 1; i < argc; ++i) {
        std::string_view arg = argv[i];
        if (arg == "-h") arg = "--help";
        std::string_view name = arg, value;
        const bool inlineValue =
            arg.starts_with("--") && arg.find('=') != std::string_view::npos && arg != "--explain=json";
        if (inlineValue) {
            name = arg.substr(0, arg.find('='));
            value = arg.substr(arg.find('=') + 1);
        }
        const Option* opt = nullptr;
        for (const Option& candidate : options())
            if (name == candidate.name) opt = &candidate;
        if (!opt) {
            if (!arg.starts_with("-")) return badInput("unexpected argument '" + std::string(arg) + "' (see --help)");
            return badInput("unknown option '" + std::string(name) + "' (see --help)");
        }
        if (opt->takesValue && !inlineValue) {
            if (i + 1 >= argc) return badInput(std::string(opt->name) + ": needs a value");
            value = argv[++i];
        } else if (!opt->takesValue && inlineValue) {
            return badInput(std::string(opt->name) + ": takes no value");
        }
        PENUMBRA_TRY(opt->apply(o, value));
    }
    if (int(!o.envFile.empty()) + int(o.envColor.has_value()) + int(o.envSky) + int(o.noEnv) > 1)
        return badInput("--env, --env-color, --env-sky and --no-env each choose the environment: give at most one");
    return o;
}

const char* usage() {
    return R"(penumbra-render: render a scene offscreen with Penumbra.

usage: penumbra-render [options]

  --scene FILE           a glTF 2.0 scene (.gltf or .glb); default: the built-in demo scene
  --env FILE             environment: a lat-long HDR map, .exr or Radiance .hdr (README:
                         "Environment maps")
  --env-color R,G,B      environment: uniform radiance
  --env-sky              environment: the procedural sky with a sun
  --no-env               environment: none (black)
  --env-intensity X      scale the environment's radiance (default 1)
  --env-rotation DEG     turn the environment about +y, counter-clockwise seen from above
  --limit NAME=VALUE     raise (or lower) a limit on what input files may make Penumbra read:
                         file-bytes (1 GiB), data-uri-bytes (256 MiB), image-side (16384),
                         image-pixels (2^26), triangles (2^26), node-depth (256, at most
                         4096), zero-elements (2^24) for glTF; env-side (16384), env-texels
                         (2^27) for --env maps. An error that hits one names it
  --allow-outside-uris   let a glTF's external URIs leave its folder (schemes stay refused)
  --out FILE             output image: .png (display-encoded, 8-bit) or .exr (linear radiance,
                         float); default render.png
  --width W, --height H  image size in pixels (1..16384; default 512x512)
  --spp N                samples per pixel (default 1: pixel centres; N > 1: jittered, averaged)
  --seed N               seed for every random choice (default 0)
  --camera N             which of the scene's cameras to render from (default 0)
  --output-encoding E    srgb-framebuffer (default; the _SRGB attachment encodes), srgb-exact,
                         pow22 (rgb = L^(1/2.2)) or linear
  --exposure EV|auto     scale radiance by 2^EV before tone mapping (default 0); auto: EV for
                         the frame, log2(0.18 / Lavg) clamped to -16..16, Lavg its log-average
                         luminance exp(mean(ln(1e-4 + Y))) over the finite pixels, metered on
                         the device (--stats prints it)
  --env-cube-size N      face size of the environment cube (skybox): a power of two in
                         16..4096, or 0 (default) for about one texel per pixel
  --tonemap T            none (default: clamp), reinhard (x / (1 + x)), aces (filmic),
                         pbr-neutral (Khronos PBR Neutral: base colours as they are, highlights
                         compressed) or agx (AgX's base look, as Blender 4.0's), after the
                         exposure and before the encoding; EXR output is never tone mapped
  --brdf MODEL           ggx (default: GGX D, separable Smith G, Schlick F, as glTF),
                         ggx-correlated (height-correlated Smith G), beckmann (Beckmann D,
                         Smith G), blinn-phong (Blinn-Phong D, Cook-Torrance G; docs/techniques.md),
                         or another pairing: ggx-cook-torrance, beckmann-cook-torrance,
                         beckmann-correlated
  --energy-compensation  rough lobes keep what single scattering among their facets loses
                         (1 + F0 (1 / E - 1), E the lobe's directional albedo); off by default
  --normal-strategy S    shading normals whose view reflection would dip below the surface:
                         keller (default: bent to keep it above), flip (mirrored toward the
                         viewer), switch (Lambert about the geometric normal there),
                         microfacet (the mapped normal plus a tangent facet as one microsurface,
                         Schuessler et al. 2017; raster shades it as keller) or none
  --quality Q            raster (default): the G-buffer shaded by the punctual lights and the
                         prefiltered environment, no shadows or indirect light; hybrid: path
                         tracing from the G-buffer's first hits; reference: path tracing from
                         the camera (thin lens, shadows, indirect light)
  --max-depth N          path tracing: surface interactions per path at most (default 5)
  --sampler S            path tracing's random numbers: sobol (default: Owen-scrambled Sobol,
                         stratified at every power-of-two spp, converges faster) or
                         independent (a hash per sample and dimension)
  --path-kernel K        path tracing: auto (default: the wavefront on a GPU, and on a CPU
                         device from 2^21 paths, pixels x spp, on; else the megakernel;
                         --explain says why), megakernel (one shader per path) or wavefront
                         (a kernel per stage, queues between them); the same image
  --bvh-quality Q        path tracing: sah (default: 32 SAH bins, leaves of at most 4
                         triangles) or fast (4 bins, leaves of up to 7: a quicker build, a
                         slower trace)
  --roulette-depth N     path tracing: the first interaction at which Russian roulette may end
                         a path (default 3)
  --aperture R           path tracing: the lens aperture's radius in metres (0: a pinhole),
                         overriding the camera's
  --focus-distance D     path tracing: the focal plane's distance along the view axis, metres
  --aperture-blades N    path tracing: 0 (default) a round aperture, 3..64 a regular n-gon
  --clamp X              path tracing: scale each path's radiance down to a largest component
                         of X (fewer fireflies, but biased); 0 (default): off
  --env-sampling S       path tracing, how light samples pick environment directions: auto
                         (default: uniform for a uniform environment, else table), uniform
                         (directions uniform on the sphere, no table), table (texels by
                         luminance x sin theta: the CDF, as an alias table) or sphere (the
                         triangles of a tessellated sphere by their luminance)
  --focus-at X,Y         focus on the surface under pixel (X, Y), counted from the top left
                         (overrides --focus-distance)
  --dof D                how an open aperture blurs: thin-lens (default: path tracing traces
                         the lens; raster quality stays sharp) or gather (any quality: a
                         post-process on the pinhole image from its depth, fast, approximate)
  --sampling S           path tracing, how the environment is found: mis (default: light and
                         material samples, power heuristic), brdf (material samples only) or
                         nee (light samples only)
  --debug-view V         show one G-buffer channel instead of the shaded image (raster quality):
                         depth, shading-normal, geometric-normal, metallic, roughness,
                         material-id, triangle-id, barycentrics (data, shown as they are) or
                         base-color, specular, emission (colours, encoded like the image);
                         path-length (hybrid or reference quality: mean interactions per path
                         as a heat ramp to max depth); none (default)
  --device NAME|INDEX    Vulkan device by index or name substring (also PENUMBRA_DEVICE)
  --list-devices         print every Vulkan device and why Penumbra would reject it
  --validation           enable the Khronos validation layer (also PENUMBRA_VALIDATION=1);
                         any validation message then fails the render
  --stats                print timings per pass, totals and the simulated effects as JSON on
                         stdout
  --explain              print which effects the render would simulate and which it skips,
                         each with its reason, and exit without rendering (--explain=json: as
                         JSON)
  --force-effect LIST    simulate these effects even where the scene does not call for them
                         (comma-separated: normal-mapping, alpha-mask, procedural-patterns,
                         environment-sampling, skybox, punctual-lights, emitter-sampling,
                         thin-lens): the image stays the same, the time shows what skipping
                         saves
  --progress             the progress line on standard error even when it is not a terminal
                         (there: a line a second); on a terminal it shows by itself for
                         renders past a second: samples done, elapsed, estimated remaining
  --quiet                no progress line and no notes on standard error (errors still)
  --help                 this text
  --version              Penumbra's version and the Vulkan device and driver it would use

Ctrl+C cancels a render: nothing is written, exit code 130.
exit codes: 0 ok, 1 render failure, 2 bad input or usage, 130 cancelled
)";
}

} // namespace penumbra::cli
