// The environment: radiance arriving from infinitely far away, by direction. None (black),
// a uniform colour, a procedural sky with a sun, or a lat-long (equirectangular) HDR map.
// Directions are world space (right-handed, +y up); radiance is linear RGB. The lat-long
// convention is the lecture's (docs/techniques.md, section 3.1; shaders/shared/latlong.h,
// README "Environment maps").
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "penumbra/error.h"
#include "penumbra/image.h"

namespace penumbra {

// What lights rays that leave the scene: nothing (black), one radiance, the sky, or a map.
enum class EnvironmentKind : uint32_t { None, Uniform, Sky, LatLong };

// The procedural sky (model in shaders/shared/sky.h). Defaults: a clear midday sky.
struct SkyDescription {
    glm::vec3 zenith{0.12f, 0.28f, 0.70f};  // radiance straight up
    glm::vec3 horizon{0.65f, 0.75f, 0.90f}; // radiance just above the horizon
    glm::vec3 ground{0.20f, 0.18f, 0.16f};  // radiance below the horizon
    float horizonBlendDegrees = 0.5f;       // half-width of the soft horizon, degrees of elevation
    glm::vec3 toSun{0.35f, 0.75f, -0.55f};  // toward the sun (normalised on use; the opposite of
                                            // DirectionalLight::direction)
    glm::vec3 sunColor{1.0f, 0.95f, 0.85f}; // linear RGB tint of the disc
    float sunIrradiance = 3.0f;             // integral of the disc's radiance over solid angle, times sunColor
    float sunRadiusDegrees = 0.2666f;       // angular radius (the real sun: 0.2666 degrees)
    // The scene's directional light stands for this sun: the skybox shows the disc, but the
    // environment lighting leaves it out so the sun is not counted twice.
    bool sunIsLight = false;
};

// The radiance from infinitely far away, of one kind (the other kinds' fields are ignored).
struct Environment {
    EnvironmentKind kind = EnvironmentKind::None;
    glm::vec3 color{0.0f}; // Uniform: radiance
    SkyDescription sky;    // Sky
    // LatLong: linear RGB in .rgb, alpha 1 (unused); RGBA because R32G32B32_SFLOAT is not a
    // format Vulkan requires for sampling. Row 0 is the top (+y). Shared: copies are cheap.
    std::shared_ptr<const ImageF> map;
    std::string source;           // LatLong: the file it came from, for messages
    float intensity = 1.0f;       // scales the radiance of every kind
    float rotationDegrees = 0.0f; // about +y, counter-clockwise seen from above: the content
                                  // that looked toward -z looks toward -x after +90
};

// Limits checked from the file header, before pixel memory is allocated.
struct LatLongLimits {
    uint32_t maxDimension = 16384;               // per side: the device's maxImageDimension2D
    uint64_t maxTexels = uint64_t(16384) * 8192; // width * height (2 GiB as float RGBA)
};

// What loadLatLongMap read, with what it had to repair.
struct LatLongLoad {
    Environment environment;      // kind LatLong, intensity 1, rotation 0
    uint64_t nonFiniteTexels = 0; // texels with a NaN or +-Inf channel, replaced by black
    std::string format;           // "EXR" or "Radiance HDR"
    std::string channels;         // the file's channels used, e.g. "G (R, B = 0; A = 1)"
    // The line for the log that reports the loaded map:
    // "<file>: 64x32 EXR lat-long map, channels G (R, B = 0; A = 1)".
    std::string summary() const;
    // One line for the log when texels were replaced ("<file>: N of M texels ..."), else "".
    std::string note() const;
};

// Reads a lat-long map from an EXR file (scanline or tiled; mip-mapped files at level 0; any
// of the channels R, G, B, A and Y as OpenEXR's RGBA interface reads them; half, float or
// uint) or a Radiance RGBE file (.hdr). The format is the file's own: its first bytes
// "#?RADIANCE" or "#?RGBE" make it Radiance, EXR's magic number EXR; a file with neither
// goes by its extension (.hdr or .pic: Radiance, anything else: EXR), so the error says
// what it is not. Refuses maps over the limits with an error naming the file, its size and
// the limit. NaN and Inf texels become black and are counted.
Result<LatLongLoad> loadLatLongMap(const std::filesystem::path& path, const LatLongLimits& limits = {});

// Checks a description (finite, non-negative, a usable sun); the error names the field.
Result<void> validateEnvironment(const Environment& env);

// Radiance arriving from world-space direction `toward` (unit length): intensity, rotation
// and the kind's model applied. Lat-long maps are sampled bilinearly between texel centres,
// wrapping across the seam (s) and clamping at the poles (t). The CPU reference for tests.
glm::vec3 environmentRadiance(const Environment& env, glm::vec3 toward);

} // namespace penumbra
