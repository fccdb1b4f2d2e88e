// The decision of which effects a render simulates (features/feature_set.h), and the
// FeatureSet's text and JSON forms.
#include "features/feature_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shared/brdf.h"

namespace penumbra {

namespace {

struct EffectName {
    Effect effect;
    std::string_view name;
    bool forceable;
};

constexpr EffectName kEffects[] = {
    {Effect::NormalMapping, "normal-mapping", true},
    {Effect::AlphaMask, "alpha-mask", true},
    {Effect::ProceduralPatterns, "procedural-patterns", true},
    {Effect::Environment, "environment", false},
    {Effect::EnvironmentSampling, "environment-sampling", true},
    {Effect::Skybox, "skybox", true},
    {Effect::EnvironmentLighting, "environment-lighting", false},
    {Effect::PunctualLights, "punctual-lights", true},
    {Effect::EmitterSampling, "emitter-sampling", true},
    {Effect::MirrorLobes, "mirror-lobes", false},
    {Effect::ThinLens, "thin-lens", true},
    {Effect::DepthOfFieldGather, "dof-gather", false},
    {Effect::IndirectLight, "indirect-light", false},
    {Effect::EnergyCompensation, "energy-compensation", false},
    {Effect::ShadingNormals, "shading-normals", false},
    {Effect::GBuffer, "gbuffer", false},
    {Effect::Bvh, "bvh", false},
    {Effect::Wavefront, "wavefront", false},
};
static_assert(std::size(kEffects) == kEffectCount);

std::string jsonString(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
            continue;
        }
        out += c;
    }
    return out + "\"";
}

std::string plural(uint64_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string_view environmentName(EnvironmentKind k) {
    switch (k) {
    case EnvironmentKind::None: return "none";
    case EnvironmentKind::Uniform: return "uniform";
    case EnvironmentKind::Sky: return "a procedural sky";
    case EnvironmentKind::LatLong: return "a lat-long map";
    }
    return "?";
}

std::string metres(float x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g m", double(x));
    return buf;
}

} // namespace

std::string_view toString(Effect e) {
    for (const EffectName& n : kEffects)
        if (n.effect == e) return n.name;
    return "?";
}

std::optional<Effect> parseEffect(std::string_view s) {
    for (const EffectName& n : kEffects)
        if (n.name == s) return n.effect;
    return std::nullopt;
}

bool isForceable(Effect e) {
    for (const EffectName& n : kEffects)
        if (n.effect == e) return n.forceable;
    return false;
}

std::string FeatureSet::json(int indent) const {
    const std::string pad(size_t(indent), ' ');
    std::string out = "{\n";
    for (bool active : {true, false}) {
        out += pad + "  " + (active ? "\"active\": [" : "\"skipped\": [");
        bool first = true;
        for (const EffectDecision& e : effects) {
            if (e.active != active) continue;
            out += std::string(first ? "" : ",") + "\n" + pad + "    {\"effect\": " + jsonString(toString(e.effect));
            if (active) out += ", \"mode\": " + jsonString(e.mode) + ", \"forced\": " + (e.forced ? "true" : "false");
            out += ", \"reason\": " + jsonString(e.reason) + "}";
            first = false;
        }
        out += (first ? "]" : "\n" + pad + "  ]") + std::string(active ? ",\n" : "\n");
    }
    return out + pad + "}";
}

std::string FeatureSet::text() const {
    std::string out;
    for (bool active : {true, false}) {
        out += active ? "simulated:\n" : "skipped:\n";
        for (const EffectDecision& e : effects) {
            if (e.active != active) continue;
            std::string name(toString(e.effect));
            if (active && !e.mode.empty()) name += " (" + e.mode + ")";
            char line[64];
            std::snprintf(line, sizeof line, "  %-36s ", name.c_str());
            out += line + e.reason + "\n";
        }
    }
    return out;
}

namespace features {

SceneTraits sceneTraits(const Scene& scene) {
    SceneTraits t;
    t.materials = uint32_t(scene.materials.size());
    const float mirrorRoughness = std::sqrt(gpu::kBrdfMirrorAlpha);
    std::vector<bool> emits(scene.materials.size(), false);
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        t.normalMapped += m.normalTexture.present() ? 1 : 0;
        t.alphaMasked += m.alphaMode == AlphaMode::Mask ? 1 : 0;
        t.patterned += m.procedural != Procedural::None ? 1 : 0;
        t.mirrorCapable += m.roughnessFactor < mirrorRoughness || m.metallicRoughnessTexture.present() ? 1 : 0;
        const glm::vec3 e = m.emissiveFactor * m.emissiveStrength;
        emits[i] = 0.2126f * e.x + 0.7152f * e.y + 0.0722f * e.z > 0.0f;
    }
    for (const Instance& inst : scene.instances) {
        if (inst.mesh >= scene.meshes.size()) continue;
        const Mesh& mesh = scene.meshes[inst.mesh];
        const uint64_t triangles = mesh.indices.size() / 3;
        t.triangles += triangles;
        if (mesh.material < emits.size() && emits[mesh.material]) t.emissiveTriangles += triangles;
    }
    t.punctualLights = uint32_t(scene.lights.size());
    t.environment = scene.environment.kind;
    return t;
}

FeatureSet decideFeatures(const SceneTraits& scene, const RenderSettings& s, const Camera& camera,
                          KernelFacts kernel) {
    FeatureSet f;
    for (uint32_t i = 0; i < kEffectCount; ++i)
        f.effects[i].effect = Effect(i);
    const bool traced = s.quality != Quality::Raster;
    const bool shadedView = s.debugView == DebugView::None;
    const auto forced = [&](Effect e) { return (s.forcedEffects & effectBit(e)) != 0; };
    // An effect the scene calls for, or one forced on although it does not, where forcing it
    // means anything in this frame (`canForce`: light samples in raster quality do not).
    const auto decide = [&](Effect e, bool needed, std::string mode, std::string yes, std::string no,
                            bool canForce = true) {
        EffectDecision& d = f[e];
        d.active = needed || (forced(e) && canForce);
        d.forced = !needed && d.active;
        d.mode = d.active ? std::move(mode) : "";
        d.reason = needed      ? std::move(yes)
                   : d.forced  ? "forced on, although " + no
                   : forced(e) ? no + " (forcing it changes nothing)"
                               : std::move(no);
    };
    const std::string ofMaterials = " of " + plural(scene.materials, "material", "materials");

    decide(Effect::NormalMapping, scene.normalMapped > 0, "",
           std::to_string(scene.normalMapped) + ofMaterials + " have a normal texture",
           "no material has a normal texture");
    decide(Effect::AlphaMask, scene.alphaMasked > 0, "",
           std::to_string(scene.alphaMasked) + ofMaterials + " cut out (alphaMode MASK)",
           "no material cuts out (alphaMode MASK)");
    decide(Effect::ProceduralPatterns, scene.patterned > 0, "",
           std::to_string(scene.patterned) + ofMaterials + " have a procedural pattern",
           "no material has a procedural pattern");

    const bool environment = scene.environment != EnvironmentKind::None;
    decide(Effect::Environment, environment, std::string(environmentName(scene.environment)),
           "the scene's environment is " + std::string(environmentName(scene.environment)),
           "the scene has no environment: what rays escape to is black");

    // Light samples toward the environment: only path tracing takes them.
    {
        EnvironmentSampling how = s.environmentSampling;
        if (how == EnvironmentSampling::Auto)
            how = scene.environment == EnvironmentKind::Uniform && !forced(Effect::EnvironmentSampling)
                      ? EnvironmentSampling::Uniform
                      : EnvironmentSampling::Table;
        f.environmentSampling = how;
        const std::string mode(toString(how));
        const bool lightSamples = s.sampling != LightSampling::Brdf;
        std::string no = !traced        ? "raster quality takes no light samples"
                         : !environment ? "there is no environment to sample"
                                        : "--sampling brdf takes material samples only";
        std::string yes = how == EnvironmentSampling::Uniform && s.environmentSampling == EnvironmentSampling::Auto
                              ? "a uniform environment is sampled exactly by uniform directions: no table is built"
                              : "light samples follow the environment's radiance (" + mode + ")";
        // Forcing it can only change a uniform environment's strategy: with nothing to
        // sample, or no light samples taken, there is nothing to force.
        const bool takes = traced && environment && lightSamples;
        decide(Effect::EnvironmentSampling, takes, mode, yes, no, takes);
        EffectDecision& d = f[Effect::EnvironmentSampling];
        if (takes && forced(Effect::EnvironmentSampling) && scene.environment == EnvironmentKind::Uniform &&
            s.environmentSampling == EnvironmentSampling::Auto) {
            d.forced = true;
            d.reason = "forced to the table, although uniform directions sample a uniform environment exactly";
        }
    }

    decide(Effect::Skybox, !traced && shadedView && environment, "",
           "the background shows the environment through a cube",
           traced        ? "path tracing reads the environment itself: no cube is made"
           : !shadedView ? "the debug view shows no background"
                         : "there is no environment: the background is black");
    decide(Effect::EnvironmentLighting, !traced && shadedView && environment, "",
           "the environment lights the raster image (prefiltered cube and irradiance)",
           traced        ? "path tracing samples the environment itself: no prefiltered cube is made"
           : !shadedView ? "the debug view shades nothing"
                         : "there is no environment: the hemispherical ambient term lights the raster image");
    decide(Effect::PunctualLights, scene.punctualLights > 0, plural(scene.punctualLights, "light", "lights"),
           "the scene has " + plural(scene.punctualLights, "punctual light", "punctual lights"),
           "the scene has no punctual lights");
    decide(Effect::EmitterSampling, traced && scene.emissiveTriangles > 0 && s.sampling != LightSampling::Brdf,
           plural(scene.emissiveTriangles, "triangle", "triangles"),
           plural(scene.emissiveTriangles, "triangle emits", "triangles emit") + ": light samples choose them by power",
           !traced                        ? "raster quality takes no light samples (emission is still shown)"
           : scene.emissiveTriangles == 0 ? "no triangle emits"
                                          : "--sampling brdf takes material samples only",
           traced);

    // MirrorLobes only reports: the delta branch is part of every material's code.
    decide(Effect::MirrorLobes, scene.mirrorCapable > 0, "delta",
           std::to_string(scene.mirrorCapable) + ofMaterials +
               " may be smoother than roughness 0.0316: sampled as the exact mirror",
           "every material is rougher than roughness 0.0316");

    const float aperture = s.apertureRadius.value_or(camera.apertureRadius);
    const bool open = aperture > 0.0f;
    decide(Effect::ThinLens, traced && open && s.depthOfField == DepthOfField::ThinLens, "",
           "the aperture is open (radius " + metres(aperture) + "): camera rays start on the lens",
           !open                                    ? "the aperture is closed (a pinhole)"
           : s.depthOfField == DepthOfField::Gather ? "--dof gather blurs the pinhole image instead"
                                                    : "raster quality has no thin lens (--dof gather blurs it)",
           traced);
    decide(Effect::DepthOfFieldGather, open && s.depthOfField == DepthOfField::Gather, "",
           "the aperture is open and --dof gather blurs the pinhole image by its depth",
           !open    ? "the aperture is closed (a pinhole)"
           : traced ? "depth of field is traced through the lens (--dof thin-lens)"
                    : "--dof thin-lens: raster quality stays sharp (--dof gather blurs it)");

    decide(Effect::IndirectLight, traced && s.maxDepth > 1,
           "max depth " + std::to_string(s.maxDepth) + ", roulette from " + std::to_string(s.rouletteDepth),
           "paths go on after their first interaction (max depth " + std::to_string(s.maxDepth) + ")",
           traced ? "max depth 1: direct light only" : "raster quality has no indirect light");
    decide(Effect::EnergyCompensation, s.energyCompensation, "", "--energy-compensation",
           "off (the default): the single-scattering lobes");
    {
        const bool rasterMicrofacet = !traced && s.normalStrategy == NormalStrategy::Microfacet;
        const std::string mode = rasterMicrofacet ? "keller" : std::string(toString(s.normalStrategy));
        decide(Effect::ShadingNormals, true, mode,
               rasterMicrofacet ? "raster quality shades the microfacet strategy as the Keller bend"
                                : "every interpolated or mapped normal goes through --normal-strategy " + mode,
               "");
    }
    const bool hybridStart = s.quality == Quality::Hybrid && (!open || s.depthOfField == DepthOfField::Gather);
    const bool gatherGBuffer = open && s.depthOfField == DepthOfField::Gather;
    decide(Effect::GBuffer, !traced || hybridStart || gatherGBuffer, "",
           !traced       ? "raster quality shades the G-buffer"
           : hybridStart ? "hybrid paths start at the G-buffer's hits"
                         : "the gather reads the pinhole G-buffer's depth",
           s.quality == Quality::Hybrid ? "an open thin lens: hybrid paths start at the camera, as in reference quality"
                                        : "reference paths start at the camera");
    decide(Effect::Bvh, traced,
           std::string(toString(s.bvhQuality)) + ", " + plural(scene.triangles, "triangle", "triangles"),
           "path tracing walks it", "raster quality traces no rays: no BVH is built");
    // Both kernels trace the same paths to the bit; which is faster depends on the device and,
    // on a CPU, on whether the wavefront's pipelines are built already and else on how long the
    // render is (kWavefrontPathsOnCpu).
    const bool cpu = kernel.cpuDevice.value_or(true);
    const uint64_t paths = uint64_t(s.width) * s.height * std::max(s.spp, 1u);
    const bool long_ = paths >= kWavefrontPathsOnCpu || s.accumulate;
    const bool built = kernel.wavefrontBuilt && paths >= kWavefrontBuiltPathsOnCpu;
    const bool wavefront =
        s.pathKernel == PathKernel::Wavefront || (s.pathKernel == PathKernel::Auto && (!cpu || long_ || built));
    const std::string device =
        kernel.cpuDevice ? (cpu ? "this CPU device" : "this GPU") : "a CPU device (lavapipe)";
    const std::string work = std::to_string(s.width) + "x" + std::to_string(s.height) + " x " +
                             plural(std::max(s.spp, 1u), "sample", "samples") + " = " +
                             std::to_string(paths) + " paths";
    const std::string threshold = std::to_string(kWavefrontPathsOnCpu);
    const std::string builtThreshold = std::to_string(kWavefrontBuiltPathsOnCpu);
    const std::string autoOn = "auto on " + device + ": ";
    const auto whyWavefront = [&]() -> std::string {
        if (s.pathKernel == PathKernel::Wavefront)
            return "--path-kernel wavefront: a kernel per stage, queues between them";
        if (!cpu)
            return autoOn + "a kernel per stage with queues between them, so each runs full lanes of one kind of "
                            "work (not yet measured against the megakernel on a GPU)";
        if (!long_)
            return autoOn + "an earlier frame built its pipelines for this scene, and " + work + ", at least " +
                   builtThreshold + ", run faster in it";
        return autoOn +
               (s.accumulate ? std::string("an accumulating host renders frame after frame")
                             : work + ", at least " + threshold) +
               ", so its faster path pass pays for its pipelines (a kernel per stage and shade key)";
    };
    const auto whyMegakernel = [&]() -> std::string {
        if (!traced) return "raster quality traces no paths";
        if (s.pathKernel == PathKernel::Megakernel) return "--path-kernel megakernel: one shader follows each path";
        if (kernel.wavefrontBuilt)
            return autoOn + "the megakernel for " + work + ", under " + builtThreshold +
                   ": the wavefront's pipelines are built, but its dispatches per bounce cost more than it saves "
                   "on so few paths";
        return autoOn + "the megakernel for " + work + ", under " + threshold +
               ": the wavefront's path pass is faster on lavapipe, but compiling its pipelines (a kernel per stage "
               "and shade key) costs more than it saves in a render this short, and no earlier frame built them";
    };
    decide(Effect::Wavefront, traced && wavefront, "", whyWavefront(), whyMegakernel(), false);
    return f;
}

} // namespace features

} // namespace penumbra

namespace penumbra {

FeatureSet analyzeFeatures(const Scene& scene, const RenderSettings& settings) {
    const Camera camera = settings.view                            ? *settings.view
                          : settings.camera < scene.cameras.size() ? scene.cameras[settings.camera]
                                                                   : Camera{};
    return features::decideFeatures(features::sceneTraits(scene), settings, camera);
}

} // namespace penumbra
