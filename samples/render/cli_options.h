// penumbra-render's command line: parsing into options, with one clear error line for
// anything wrong (the caller prints it and exits with code 2).
#pragma once

#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "penumbra/environment.h"
#include "penumbra/error.h"
#include "penumbra/features.h"
#include "penumbra/gltf.h"
#include "penumbra/settings.h"

namespace penumbra::cli {

struct CliOptions {
    RenderSettings settings;
    std::string scene; // --scene: .gltf or .glb; empty: the built-in demo scene
    // Environment overrides; at most one of the four sources.
    std::string envFile;               // --env FILE: a lat-long map (.exr or .hdr)
    std::optional<glm::vec3> envColor; // --env-color R,G,B
    bool envSky = false;               // --env-sky: the procedural sky
    bool noEnv = false;                // --no-env: black
    std::optional<float> envIntensity; // --env-intensity X
    std::optional<float> envRotation;  // --env-rotation DEG
    // --limit NAME=VALUE (file-bytes, ..., env-side, env-texels) and --allow-outside-uris.
    GltfLimits gltfLimits;
    LatLongLimits envLimits;
    std::string device;             // --device: index or name substring
    std::string out = "render.png"; // --out: .png (display-encoded) or .exr (linear radiance)
    bool help = false;
    bool version = false;  // --version
    bool progress = false; // --progress: the progress line even when standard error is not a terminal
    bool quiet = false;    // --quiet: no progress line, no notes
    bool listDevices = false;
    bool stats = false;
    bool validation = false;
    enum class Explain { No, Text, Json };
    Explain explain = Explain::No; // --explain[=json]: print the FeatureSet and exit without rendering
};

Result<CliOptions> parse(int argc, const char* const* argv);
// The command line's environment choices (--env, --env-color, ...) replace `env`'s; a map's
// loading note goes to stderr after "<program>: ".
Result<void> applyEnvironmentOptions(const CliOptions& o, Environment& env, const char* program);
const char* usage();

} // namespace penumbra::cli
