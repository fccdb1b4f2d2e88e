// FeatureSet: which effects a render simulates, decided from the scene and the settings, each
// with the reason. An effect the scene does not call for is skipped whole: its shader code is
// left out of the pipelines (specialisation constants, so the compiler drops it), its GPU
// data is not built and its passes do not run. Skipping changes nothing but the time: forcing
// an effect on (RenderSettings::forcedEffects) with neutral input renders the same bits.
//
//   penumbra::FeatureSet f = penumbra::analyzeFeatures(scene, settings);
//   for (const penumbra::EffectDecision& e : f.effects) std::puts(e.reason.c_str());
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "penumbra/settings.h"

namespace penumbra {

struct Scene;

enum class Effect : uint32_t {
    NormalMapping,       // normal textures read and applied (G-buffer and path pass code)
    AlphaMask,           // alphaMode MASK cut-outs (G-buffer and path pass code)
    ProceduralPatterns,  // Penumbra's procedural base-colour patterns (code)
    Environment,         // the environment's radiance (none, uniform, sky or lat-long map)
    EnvironmentSampling, // path tracing: light samples toward the environment (uniform, table or sphere)
    Skybox,              // raster: the environment cube the background shows
    EnvironmentLighting, // raster: the prefiltered environment and its irradiance
    PunctualLights,      // point, spot and directional lights (path pass code)
    EmitterSampling,     // path tracing: light samples toward emissive triangles (code and tables)
    MirrorLobes,         // specular lobes below alpha 1e-3: sampled as a delta
    ThinLens,            // path tracing: camera rays from points on the lens (code)
    DepthOfFieldGather,  // the circle-of-confusion gather post-process (a pass)
    IndirectLight,       // path tracing beyond the first interaction (max depth > 1)
    EnergyCompensation,  // multiple-scattering compensation of the lobes (code)
    ShadingNormals,      // the normal strategy in use (its code)
    GBuffer,             // the raster G-buffer pass (raster and hybrid quality)
    Bvh,                 // the BVH (built and uploaded for path tracing only)
    Wavefront,           // path tracing by the wavefront's kernels and queues (else the megakernel)
};
constexpr uint32_t kEffectCount = uint32_t(Effect::Wavefront) + 1;

constexpr uint32_t effectBit(Effect e) {
    return 1u << uint32_t(e);
}

std::string_view toString(Effect e);
std::optional<Effect> parseEffect(std::string_view s);
// Whether RenderSettings::forcedEffects may name it: effects whose code or data can run on
// input that makes them do nothing (no normal texture, aperture 0, no lights, ...).
bool isForceable(Effect e);

// One effect's decision for a frame.
struct EffectDecision {
    Effect effect{};
    bool active = false;
    bool forced = false; // active only because RenderSettings::forcedEffects asked
    std::string mode;    // how, when there is a choice: "uniform", "table", "keller", "3 lights", ...
    std::string reason;  // why it is simulated or skipped, one sentence
};

// Every effect's decision, indexed by Effect.
struct FeatureSet {
    std::array<EffectDecision, kEffectCount> effects{};
    // How light samples pick environment directions when EnvironmentSampling is active:
    // Uniform, Table or Sphere (Auto resolved). Its mode is the same choice in words.
    EnvironmentSampling environmentSampling = EnvironmentSampling::Table;

    const EffectDecision& operator[](Effect e) const { return effects[uint32_t(e)]; }
    EffectDecision& operator[](Effect e) { return effects[uint32_t(e)]; }
    bool active(Effect e) const { return effects[uint32_t(e)].active; }

    // {"active": [{"effect", "mode", "reason", "forced"}...], "skipped": [{"effect", "reason"}...]}
    std::string json(int indent = 0) const;
    // Two sections, "simulated" and "skipped", one effect per line with its reason.
    std::string text() const;
};

// The effects `settings` would simulate on `scene` (its camera settings.camera, or the first).
// Needs no device: what penumbra-render --explain prints.
FeatureSet analyzeFeatures(const Scene& scene, const RenderSettings& settings);

} // namespace penumbra
