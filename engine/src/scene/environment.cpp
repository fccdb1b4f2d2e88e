// Environments on the CPU: loading lat-long maps (limits, non-finite texels), checking
// descriptions, the sky's GPU parameters, and the radiance reference the tests (and later
// the GPU passes) are compared against. The mapping itself lives in shaders/shared/latlong.h.
#include "scene/environment.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "penumbra/image_io.h"
#include "shared/latlong.h"

namespace penumbra {

namespace {

bool finiteNonNegative(float x) {
    return std::isfinite(x) && x >= 0.0f;
}
bool finiteNonNegative(glm::vec3 c) {
    return finiteNonNegative(c.x) && finiteNonNegative(c.y) && finiteNonNegative(c.z);
}

Result<void> validateSky(const SkyDescription& sky) {
    if (!finiteNonNegative(sky.zenith) || !finiteNonNegative(sky.horizon) || !finiteNonNegative(sky.ground))
        return badInput("sky: zenith, horizon and ground radiance must be finite and >= 0");
    if (!finiteNonNegative(sky.sunColor) || !finiteNonNegative(sky.sunIrradiance))
        return badInput("sky: sun colour and irradiance must be finite and >= 0");
    const float len = glm::length(sky.toSun);
    if (!std::isfinite(len) || len < 1e-6f) return badInput("sky: the sun direction must be a finite, non-zero vector");
    if (!(sky.sunRadiusDegrees > 0.0f && sky.sunRadiusDegrees <= 45.0f))
        return badInput("sky: sun radius " + std::to_string(sky.sunRadiusDegrees) + " degrees; expected (0, 45]");
    if (!(sky.horizonBlendDegrees > 0.0f && sky.horizonBlendDegrees <= 45.0f))
        return badInput("sky: horizon blend " + std::to_string(sky.horizonBlendDegrees) + " degrees; expected (0, 45]");
    return {};
}

// Squared chord between two unit vectors an angle a apart: |p - q|^2 = 4 sin^2(a / 2).
float chord2(float angleRadians) {
    const float h = std::sin(0.5f * angleRadians);
    return 4.0f * h * h;
}

} // namespace

gpu::SkyGpu makeSkyGpu(const SkyDescription& sky) {
    const float radius = glm::radians(sky.sunRadiusDegrees);
    gpu::SkyGpu g{};
    g.zenith = sky.zenith;
    g.horizon = sky.horizon;
    g.ground = sky.ground;
    g.horizonBlend = std::sin(glm::radians(sky.horizonBlendDegrees));
    g.toSun = glm::normalize(sky.toSun);
    g.sunChord2Inner = chord2(radius * (1.0f - 0.5f * kSunEdgeFraction));
    g.sunChord2Outer = chord2(radius * (1.0f + 0.5f * kSunEdgeFraction));
    // A cap of chord c covers pi c^2 steradians; the smooth edge integrates to the mean.
    const float solidAngle = gpu::kPi * 0.5f * (g.sunChord2Inner + g.sunChord2Outer);
    g.sunRadiance = sky.sunColor * (sky.sunIrradiance / solidAngle);
    return g;
}

glm::vec3 sampleLatLong(const ImageF& map, glm::vec2 st) {
    // Texel centres sit at (i + 0.5) / W: shift by half a texel, then interpolate.
    const float x = st.x * float(map.width) - 0.5f, y = st.y * float(map.height) - 0.5f;
    const float x0f = std::floor(x), y0f = std::floor(y);
    const float fx = x - x0f, fy = y - y0f;
    const int64_t w = map.width, h = map.height;
    auto wrapX = [w](int64_t i) { return uint32_t(((i % w) + w) % w); };
    auto clampY = [h](int64_t j) { return uint32_t(std::min<int64_t>(std::max<int64_t>(j, 0), h - 1)); };
    const int64_t x0 = int64_t(x0f), y0 = int64_t(y0f);
    auto texel = [&](int64_t i, int64_t j) {
        const float* p = map.at(wrapX(i), clampY(j));
        return glm::vec3(p[0], p[1], p[2]);
    };
    const glm::vec3 top = glm::mix(texel(x0, y0), texel(x0 + 1, y0), fx);
    const glm::vec3 bottom = glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), fx);
    return glm::mix(top, bottom, fy);
}

uint64_t replaceNonFiniteTexels(ImageF& map) {
    uint64_t replaced = 0;
    for (size_t i = 0; i < map.pixels.size(); i += 4) {
        float* p = &map.pixels[i];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
            p[0] = p[1] = p[2] = 0.0f;
            ++replaced;
        }
        p[3] = 1.0f; // an environment has no coverage; a NaN here must not reach the GPU either
    }
    return replaced;
}

std::string LatLongLoad::note() const {
    if (nonFiniteTexels == 0 || !environment.map) return {};
    return environment.source + ": " + std::to_string(nonFiniteTexels) + " of " +
           std::to_string(environment.map->pixelCount()) + " texels were NaN or infinite; replaced by black";
}

std::string LatLongLoad::summary() const {
    const std::string size =
        environment.map ? std::to_string(environment.map->width) + "x" + std::to_string(environment.map->height) + " "
                        : "";
    return environment.source + ": " + size + format + " lat-long map, channels " + channels;
}

namespace {

enum class MapFormat { Exr, Radiance };

// The file's first bytes decide; without a known magic, the extension does.
MapFormat mapFormat(const std::filesystem::path& path) {
    char head[10] = {};
    std::ifstream in(path, std::ios::binary);
    in.read(head, sizeof head);
    const std::string_view bytes(head, size_t(std::max<std::streamsize>(in.gcount(), 0)));
    if (bytes.starts_with("#?RADIANCE") || bytes.starts_with("#?RGBE")) return MapFormat::Radiance;
    if (bytes.starts_with("v/1\x01")) return MapFormat::Exr;
    std::string ext = path.extension().string();
    for (char& c : ext)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".hdr" || ext == ".pic" ? MapFormat::Radiance : MapFormat::Exr;
}

} // namespace

Result<LatLongLoad> loadLatLongMap(const std::filesystem::path& path, const LatLongLimits& limits) {
    // Both readers check the header against these before they allocate the pixels.
    const ExrReadLimits sizeLimits{limits.maxDimension, limits.maxTexels};
    ImageReadInfo info;
    auto image =
        mapFormat(path) == MapFormat::Radiance ? readHdr(path, sizeLimits, &info) : readExr(path, sizeLimits, &info);
    if (!image) {
        // The size limits are this map's: name them as the CLI's --limit does.
        Error e = image.error();
        if (e.message.find("pixels per side") != std::string::npos)
            e.message += " (the limit env-side: --limit env-side=N raises it)";
        else if (e.message.find("pixels), over the limit") != std::string::npos)
            e.message += " (the limit env-texels: --limit env-texels=N raises it)";
        return e;
    }
    // Why black: one NaN or Inf texel would reach every pixel whose paths see it (a running
    // mean that takes in a NaN stays NaN), and would break the luminance CDF used to
    // importance-sample the map. Black is the one value that adds no energy; the count
    // tells the user the file is damaged. (RGBE cannot encode either; EXR can.)
    LatLongLoad out;
    out.nonFiniteTexels = replaceNonFiniteTexels(*image);
    out.format = info.format;
    out.channels = info.channels;
    out.environment.kind = EnvironmentKind::LatLong;
    out.environment.source = path.string();
    out.environment.map = std::make_shared<const ImageF>(std::move(*image));
    return out;
}

Result<void> validateEnvironment(const Environment& env) {
    if (!finiteNonNegative(env.intensity)) return badInput("environment: intensity must be finite and >= 0");
    if (!std::isfinite(env.rotationDegrees)) return badInput("environment: rotation must be finite");
    switch (env.kind) {
    case EnvironmentKind::None: return {};
    case EnvironmentKind::Uniform:
        if (!finiteNonNegative(env.color)) return badInput("environment: colour must be finite and >= 0");
        return {};
    case EnvironmentKind::Sky: return validateSky(env.sky);
    case EnvironmentKind::LatLong:
        if (!env.map || env.map->width == 0 || env.map->height == 0 ||
            env.map->pixels.size() != env.map->pixelCount() * 4)
            return badInput("environment: lat-long map " + env.source + " is missing or malformed");
        return {};
    }
    return badInput("environment: unknown kind " + std::to_string(uint32_t(env.kind)));
}

glm::vec3 environmentRadiance(const Environment& env, glm::vec3 toward) {
    // The content turns by +rotation, so a world direction looks up the map at -rotation.
    const float a = glm::radians(env.rotationDegrees);
    const glm::vec3 d = gpu::rotateAboutY(toward, std::cos(a), -std::sin(a));
    glm::vec3 radiance(0.0f);
    switch (env.kind) {
    case EnvironmentKind::None: break;
    case EnvironmentKind::Uniform: radiance = env.color; break;
    case EnvironmentKind::Sky: radiance = gpu::skyRadiance(makeSkyGpu(env.sky), d); break;
    case EnvironmentKind::LatLong:
        if (env.map) radiance = sampleLatLong(*env.map, gpu::latLongImageFromDirection(d));
        break;
    }
    return env.intensity * radiance;
}

} // namespace penumbra
