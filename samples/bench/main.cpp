// penumbra-bench: benchmarks, not tests. Subcommands:
//   bvh [--sizes 10k,100k,1m,4m] [--rays WxH] [--repeat N] [--threads N] [--device NAME|INDEX] [--device-only]
//       [--hits FILE]
//   load FILE.gltf|.glb   load, world triangles, BVH build and GPU layout: times and peak memory
//   passes [--scene FILE] [--env FILE] [--width W --height H] [--frames N] [--vs-filament DIR] [--device NAME|INDEX]
//            a raster frame, per pass: the demo at 640x360 and 1280x720, or any glTF, environment and size;
//            --vs-filament against Filament's frame recorded by scripts/filament-reference.sh
//   pt [--frames N] [--no-converge] [--device NAME|INDEX]   path tracing: frame time, time to relMSE 1e-2
//   accuracy [--scene FILE] [--out DIR] [--short] [--check] [--seeds N] [--vs-mitsuba DIR] [--device NAME|INDEX]
//            what accuracy costs in time: every knob swept against a converged reference
//   soak [--frames N] [--loads N] [--width W] [--height H] [--quality Q] [--gltf FILE] [--device NAME|INDEX]
//            long runs: accumulated frames and scene loads with memory flat, no drift; exit 1 on a failed check
// Exit codes as penumbra-render: 0 ok, 1 failure, 2 usage.
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "accuracy_bench.h"
#include "bvh_bench.h"
#include "load_bench.h"
#include "passes_bench.h"
#include "penumbra/version.h"
#include "pt_bench.h"
#include "soak_bench.h"

namespace {

// Each subcommand's usage line(s), in the order `penumbra-bench --help` lists them.
struct Subcommand {
    const char* name;
    const char* usage;
};
constexpr Subcommand kSubcommands[] = {
    {"bvh", "penumbra-bench bvh [--sizes 10k,100k,1m,4m] [--rays 512x512] [--repeat 3] [--threads N] "
            "[--device NAME|INDEX] [--device-only] [--hits FILE]\n"
            "    BVH build and traversal rates against Embree 3 on the same cores\n"},
    {"load", "penumbra-bench load FILE.gltf|.glb\n"
             "    load, world triangles, BVH build and GPU layout: times and peak memory\n"},
    {"passes",
     "penumbra-bench passes [--scene FILE.gltf|.glb] [--env FILE.exr|.hdr] [--width W --height H] "
     "[--frames 5] [--vs-filament DIR] [--callgrind] [--device NAME|INDEX]\n"
     "    a raster-quality frame, GPU time per pass and wall clock: the demo scene at 640x360 and "
     "1280x720,\n"
     "    or --scene (its camera 0) under --env (in place of the scene's environment) at --width x "
     "--height\n"
     "    --vs-filament DIR: the scene, environment, size, camera and tone mapping that\n"
     "    scripts/filament-reference.sh recorded in DIR/filament.json, with Filament's lobe (ggx-correlated,\n"
     "    energy compensation); prints Penumbra's and Filament's frame times and their ratio, writes\n"
     "    DIR/penumbra_vs_filament.png (Penumbra left, Filament right)\n"
     "    --callgrind: one untimed frame per size, then callgrind's instrumentation on for the timed frames\n"
     "    only; run under valgrind --tool=callgrind --instr-atstart=no for their instruction counts\n"},
    {"pt", "penumbra-bench pt [--frames 3] [--no-converge] [--device NAME|INDEX]\n"
           "    path tracing: both path kernels' frame times, the kernel table, time to relMSE 1e-2\n"},
    {"accuracy", "penumbra-bench accuracy [--scene FILE] [--out DIR] [--short] [--check] [--seeds N] "
                 "[--vs-mitsuba DIR] [--device NAME|INDEX]\n"
                 "    what accuracy costs in time: every knob swept against a converged reference\n"},
    {"soak", "penumbra-bench soak [--frames 2000] [--loads 200] [--width 64] [--height 48] "
             "[--quality raster|hybrid|reference] [--gltf FILE] [--device NAME|INDEX]\n"
             "    long runs: accumulated frames and scene loads with memory flat, no drift\n"},
};

void usage(std::FILE* out = stderr) {
    std::fputs("penumbra-bench: Penumbra's benchmarks (figures and ratios, not tests).\n\nusage:\n", out);
    for (const Subcommand& c : kSubcommands)
        std::fprintf(out, "  %s", c.usage);
    std::fputs("  penumbra-bench SUBCOMMAND --help    that subcommand's usage\n"
               "  penumbra-bench --version           Penumbra's version, the Vulkan device and driver\n"
               "\nexit codes: 0 ok, 1 failure (a failed check), 2 bad input or usage\n",
               out);
}

// --help, -h or --version anywhere after argv[0]: prints what it asks for; true if it did.
bool helpOrVersion(int argc, char** argv) {
    const Subcommand* sub = nullptr;
    if (argc >= 2)
        for (const Subcommand& c : kSubcommands)
            if (std::strcmp(argv[1], c.name) == 0) sub = &c;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "--version") {
            std::fputs(penumbra::versionReport("penumbra-bench").c_str(), stdout);
            return true;
        }
        if (a == "--help" || a == "-h") {
            if (sub)
                std::printf("usage: %s", sub->usage);
            else
                usage(stdout);
            return true;
        }
    }
    return false;
}

// "10k" -> 10000, "4m" -> 4000000; 0 for anything else.
uint32_t parseCount(std::string_view s) {
    uint64_t scale = 1;
    if (!s.empty() && (s.back() == 'k' || s.back() == 'm')) {
        scale = s.back() == 'k' ? 1000 : 1000000;
        s.remove_suffix(1);
    }
    uint64_t v = 0;
    for (char c : s) {
        if (c < '0' || c > '9' || v > 100000000) return 0;
        v = v * 10 + uint64_t(c - '0');
    }
    return v * scale > 0x10000000u ? 0 : uint32_t(v * scale);
}

bool parseOptions(int argc, char** argv, penumbra::bench::BvhBenchOptions& o) {
    for (int i = 2; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "--device-only") {
            o.deviceOnly = true;
            continue;
        }
        const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
        if (!value) return false;
        ++i;
        if (a == "--sizes") {
            o.sizes.clear();
            for (std::string_view rest = value; !rest.empty();) {
                const size_t comma = rest.find(',');
                const uint32_t n = parseCount(rest.substr(0, comma));
                if (n == 0) return false;
                o.sizes.push_back(n);
                rest = comma == std::string_view::npos ? "" : rest.substr(comma + 1);
            }
        } else if (a == "--rays") {
            if (std::sscanf(value, "%ux%u", &o.width, &o.height) != 2 || o.width == 0 || o.height == 0 ||
                uint64_t(o.width) * o.height > 4000000)
                return false;
        } else if (a == "--repeat") {
            o.repeat = parseCount(value);
            if (o.repeat == 0 || o.repeat > 100) return false;
        } else if (a == "--threads") {
            o.threads = parseCount(value);
            if (o.threads == 0 || o.threads > 256) return false;
        } else if (a == "--device") {
            o.device = value;
        } else if (a == "--hits") {
            o.hitsFile = value;
        } else {
            return false;
        }
    }
    return true;
}

// The options of `pt` after the subcommand: --frames N (1..1000), --device NAME|INDEX and
// --no-converge. False on anything else.
bool parseFrameOptions(int argc, char** argv, uint32_t& frames, std::string& device, bool* converge) {
    for (int i = 2; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "--frames" && i + 1 < argc) {
            frames = parseCount(argv[++i]);
            if (frames == 0 || frames > 1000) return false;
        } else if (a == "--device" && i + 1 < argc) {
            device = argv[++i];
        } else if (a == "--no-converge" && converge) {
            *converge = false;
        } else {
            return false;
        }
    }
    return true;
}

// The options of `passes` after the subcommand; a bad one is one line naming it.
penumbra::Result<void> parsePassesOptions(int argc, char** argv, penumbra::bench::PassesBenchOptions& o) {
    using penumbra::badInput;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--callgrind") {
            o.callgrind = true;
            continue;
        }
        if (a != "--frames" && a != "--device" && a != "--scene" && a != "--env" && a != "--width" && a != "--height" &&
            a != "--vs-filament")
            return badInput("passes: unknown option '" + a + "' (penumbra-bench passes --help)");
        if (i + 1 >= argc) return badInput("passes: " + a + " needs a value");
        const std::string value = argv[++i];
        if (a == "--frames") {
            o.frames = parseCount(value);
            o.framesGiven = true;
            if (o.frames == 0 || o.frames > 1000)
                return badInput("passes: --frames: expected 1..1000, got '" + value + "'");
        } else if (a == "--width" || a == "--height") {
            uint32_t& side = a == "--width" ? o.width : o.height;
            side = parseCount(value);
            if (side == 0 || side > penumbra::RenderSettings::kMaxDimension)
                return badInput("passes: " + a + ": expected 1.." +
                                std::to_string(penumbra::RenderSettings::kMaxDimension) + ", got '" + value + "'");
        } else if (value.empty()) {
            return badInput("passes: " + a + ": expected a " + (a == "--device" ? "device name or index" : "path"));
        } else if (a == "--device") {
            o.device = value;
        } else if (a == "--scene") {
            o.scene = value;
        } else if (a == "--env") {
            o.env = value;
        } else {
            o.vsFilament = value;
        }
    }
    if ((o.width == 0) != (o.height == 0)) return badInput("passes: --width and --height go together");
    return {};
}

// A bench's result as the exit code: 0, 2 for bad input (with its message), 1 otherwise.
int exitCode(const penumbra::Result<void>& r) {
    if (!r) std::fprintf(stderr, "penumbra-bench: %s\n", r.error().message.c_str());
    return r ? 0 : (r.error().kind == penumbra::ErrorKind::BadInput ? 2 : 1);
}

} // namespace

// The options of `accuracy` after the subcommand.
bool parseAccuracyOptions(int argc, char** argv, penumbra::bench::AccuracyBenchOptions& o) {
    for (int i = 2; i < argc; ++i) {
        const std::string_view a = argv[i];
        const bool hasValue = i + 1 < argc;
        if (a == "--short") {
            o.shortMode = true;
        } else if (a == "--check") {
            o.check = true;
        } else if (a == "--scene" && hasValue) {
            o.scene = argv[++i];
        } else if (a == "--out" && hasValue) {
            o.out = argv[++i];
        } else if (a == "--vs-mitsuba" && hasValue) {
            o.vsMitsuba = argv[++i];
        } else if (a == "--device" && hasValue) {
            o.device = argv[++i];
        } else if (a == "--seeds" && hasValue) {
            o.seeds = parseCount(argv[++i]);
            if (o.seeds == 0 || o.seeds > 64) return false;
        } else {
            return false;
        }
    }
    return true;
}

// The options of `soak` after the subcommand: counts of 0 skip a phase.
bool parseSoakOptions(int argc, char** argv, penumbra::bench::SoakBenchOptions& o) {
    for (int i = 2; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (i + 1 >= argc) return false;
        const std::string_view value = argv[++i];
        const bool zero = value == "0";
        if (a == "--frames") {
            o.frames = zero ? 0 : parseCount(value);
            if ((o.frames == 0 && !zero) || o.frames > penumbra::RenderSettings::kMaxSpp) return false;
        } else if (a == "--loads") {
            o.loads = zero ? 0 : parseCount(value);
            if ((o.loads == 0 && !zero) || o.loads > 100000) return false;
        } else if (a == "--width" || a == "--height") {
            uint32_t& side = a == "--width" ? o.width : o.height;
            side = parseCount(value);
            if (side == 0 || side > 4096) return false;
        } else if (a == "--quality") {
            const auto q = penumbra::parseQuality(value);
            if (!q) return false;
            o.quality = *q;
        } else if (a == "--gltf") {
            o.gltf = std::string(value);
        } else if (a == "--device") {
            o.device = std::string(value);
        } else {
            return false;
        }
    }
    return true;
}

int main(int argc, char** argv) {
    if (helpOrVersion(argc, argv)) return 0;
    if (argc >= 2 && std::strcmp(argv[1], "accuracy") == 0) {
        penumbra::bench::AccuracyBenchOptions o;
        if (!parseAccuracyOptions(argc, argv, o)) {
            usage();
            return 2;
        }
        auto r = penumbra::bench::runAccuracyBench(o);
        if (!r) return exitCode(penumbra::Result<void>(r.error()));
        return *r;
    }
    if (argc >= 2 && std::strcmp(argv[1], "soak") == 0) {
        penumbra::bench::SoakBenchOptions o;
        if (!parseSoakOptions(argc, argv, o)) {
            usage();
            return 2;
        }
        auto r = penumbra::bench::runSoakBench(o);
        if (!r) return exitCode(penumbra::Result<void>(r.error()));
        return *r;
    }
    if (argc == 3 && std::strcmp(argv[1], "load") == 0) return exitCode(penumbra::bench::runLoadBench(argv[2]));
    if (argc >= 2 && std::strcmp(argv[1], "passes") == 0) {
        penumbra::bench::PassesBenchOptions o;
        if (auto parsed = parsePassesOptions(argc, argv, o); !parsed) return exitCode(parsed);
        return exitCode(penumbra::bench::runPassesBench(o));
    }
    if (argc >= 2 && std::strcmp(argv[1], "pt") == 0) {
        penumbra::bench::PtBenchOptions o;
        if (!parseFrameOptions(argc, argv, o.frames, o.device, &o.converge)) {
            usage();
            return 2;
        }
        return exitCode(penumbra::bench::runPtBench(o));
    }
    if (argc < 2 || std::strcmp(argv[1], "bvh") != 0) {
        usage();
        return 2;
    }
    penumbra::bench::BvhBenchOptions options;
    if (!parseOptions(argc, argv, options)) {
        usage();
        return 2;
    }
    return exitCode(penumbra::bench::runBvhBench(options));
}
