// Simulating only what a scene calls for (penumbra/features.h). The FeatureSet of the demo
// scene and of a minimal one lists exactly the expected effects, in the API and in its JSON.
// Every effect that can be skipped renders the same bits when forced on over neutral input
// (no normal texture, no mask, no pattern, no lights, no emitters, aperture 0, no
// environment) as when it is left out; a uniform environment sampled through the table
// agrees in expectation with the uniform directions that replace it. Skipped passes do not
// run (their timings count no dispatch), and a scene that needs an effect changes with it.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gpu_test.h"
#include "penumbra/features.h"
#include "penumbra/renderer.h"
#include "features/feature_set.h"
#include "render/variants.h"
#include "shared/textures.h"

using namespace penumbra;

namespace {

std::set<std::string> activeNames(const FeatureSet& f) {
    std::set<std::string> names;
    for (const EffectDecision& e : f.effects)
        if (e.active) names.insert(std::string(toString(e.effect)));
    return names;
}

// One grey Lambert quad facing the camera: no textures, lights, emitters or environment.
Scene minimalScene() {
    Scene s;
    Mesh m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 1, 3, 2};
    s.meshes.push_back(m);
    s.instances.push_back({0, glm::mat4(1.0f)});
    Material grey;
    grey.specularFactor = 0.0f;
    s.materials.push_back(grey);
    Camera c;
    c.position = {0, 0, 3};
    c.target = {0, 0, 0};
    s.cameras.push_back(c);
    s.environment.kind = EnvironmentKind::None;
    return s;
}

// The demo scene without what these tests force on: normal textures and patterns.
Scene plainDemoScene() {
    Scene s = makeDemoScene();
    for (Material& m : s.materials) {
        m.normalTexture = {};
        m.procedural = Procedural::None;
    }
    return s;
}

RenderSettings small(Quality q, uint32_t spp = 2) {
    RenderSettings s;
    s.width = 48;
    s.height = 32;
    s.spp = spp;
    s.seed = 7;
    s.quality = q;
    s.maxDepth = 3;
    s.readBackRadiance = true;
    return s;
}

RenderOutput renderOrFail(const Scene& scene, const RenderSettings& s) {
    auto out = test::renderer().render(scene, s);
    EXPECT_TRUE(out) << (out ? "" : out.error().message);
    return out ? std::move(*out) : RenderOutput{};
}

unsigned passCount(const RenderOutput& out, const std::string& name) {
    for (const PassTiming& p : out.timings.passes)
        if (p.name == name) return p.count;
    return 0;
}

// The mean over the image of the per-pixel means, and its standard error.
struct ImageMean {
    double mean = 0, standardError = 0;
};
ImageMean imageMean(const RenderOutput& out) {
    double sum = 0, var = 0;
    const size_t n = out.mean.pixelCount();
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            sum += out.mean.pixels[4 * i + c];
            var += out.variance.pixels[4 * i + c];
        }
    const double count = double(3 * n);
    return {sum / count, std::sqrt(var / double(out.spp)) / count};
}

class Features : public test::GpuTest {};

TEST_F(Features, TheDemoSceneListsExactlyItsEffects) {
    const Scene demo = makeDemoScene();
    RenderSettings raster;
    EXPECT_EQ(activeNames(analyzeFeatures(demo, raster)),
              (std::set<std::string>{"normal-mapping", "procedural-patterns", "environment", "skybox",
                                     "environment-lighting", "punctual-lights", "shading-normals", "gbuffer"}));
    RenderSettings reference;
    reference.quality = Quality::Reference;
    const FeatureSet f = analyzeFeatures(demo, reference);
    EXPECT_EQ(activeNames(f),
              (std::set<std::string>{"normal-mapping", "procedural-patterns", "environment", "environment-sampling",
                                     "punctual-lights", "thin-lens", "indirect-light", "shading-normals", "bvh"}));
    EXPECT_EQ(f[Effect::EnvironmentSampling].mode, "table"); // a sky: by its radiance
    EXPECT_EQ(f[Effect::ShadingNormals].mode, "keller");

    // The JSON says the same: every effect once, in "active" or "skipped", with a reason.
    const nlohmann::json j = nlohmann::json::parse(f.json());
    std::set<std::string> active, all;
    for (const auto& e : j.at("active")) {
        active.insert(e.at("effect").get<std::string>());
        EXPECT_FALSE(e.at("reason").get<std::string>().empty());
        EXPECT_FALSE(e.at("forced").get<bool>());
    }
    all = active;
    for (const auto& e : j.at("skipped")) {
        EXPECT_TRUE(all.insert(e.at("effect").get<std::string>()).second);
        EXPECT_FALSE(e.at("reason").get<std::string>().empty());
    }
    EXPECT_EQ(active, activeNames(f));
    EXPECT_EQ(all.size(), size_t(kEffectCount));
}

TEST_F(Features, AMinimalSceneNeedsAlmostNothing) {
    const Scene s = minimalScene();
    EXPECT_EQ(activeNames(analyzeFeatures(s, RenderSettings{})), (std::set<std::string>{"shading-normals", "gbuffer"}));
    RenderSettings reference;
    reference.quality = Quality::Reference;
    reference.maxDepth = 1;
    EXPECT_EQ(activeNames(analyzeFeatures(s, reference)), (std::set<std::string>{"shading-normals", "bvh"}));
    const nlohmann::json j = nlohmann::json::parse(analyzeFeatures(s, reference).json());
    ASSERT_EQ(j.at("active").size(), 2u);
    EXPECT_EQ(j.at("skipped").size(), size_t(kEffectCount - 2));
    // The render reports the FeatureSet it followed.
    const RenderOutput out = renderOrFail(s, small(Quality::Reference, 1));
    EXPECT_EQ(activeNames(out.features), (std::set<std::string>{"shading-normals", "bvh", "indirect-light"}));
}

// Each forceable effect, on a scene that does not call for it: forcing it on changes no bit.
struct ForcedCase {
    const char* name;
    Effect effect;
    Quality quality;
    bool noEnvironment;
};

TEST_F(Features, ForcingAnUnneededEffectOnChangesNoBit) {
    const ForcedCase cases[] = {
        {"normal mapping, raster", Effect::NormalMapping, Quality::Raster, false},
        {"normal mapping, reference", Effect::NormalMapping, Quality::Reference, false},
        {"normal mapping, hybrid", Effect::NormalMapping, Quality::Hybrid, false},
        {"alpha mask, raster", Effect::AlphaMask, Quality::Raster, false},
        {"alpha mask, reference", Effect::AlphaMask, Quality::Reference, false},
        {"patterns, raster", Effect::ProceduralPatterns, Quality::Raster, false},
        {"patterns, reference", Effect::ProceduralPatterns, Quality::Reference, false},
        {"punctual lights, reference", Effect::PunctualLights, Quality::Reference, false},
        {"emitter samples, reference", Effect::EmitterSampling, Quality::Reference, false},
        {"thin lens at aperture 0, reference", Effect::ThinLens, Quality::Reference, false},
        {"skybox without an environment, raster", Effect::Skybox, Quality::Raster, true},
    };
    for (const ForcedCase& c : cases) {
        SCOPED_TRACE(c.name);
        Scene scene = plainDemoScene();
        scene.cameras[0].apertureRadius = 0.0f; // a pinhole: the thin lens is not needed
        if (c.effect == Effect::PunctualLights) scene.lights.clear();
        if (c.noEnvironment) scene.environment.kind = EnvironmentKind::None;
        RenderSettings s = small(c.quality);
        const RenderOutput skipped = renderOrFail(scene, s);
        ASSERT_FALSE(skipped.features.active(c.effect)) << skipped.features[c.effect].reason;
        s.forcedEffects = effectBit(c.effect);
        const RenderOutput forced = renderOrFail(scene, s);
        ASSERT_TRUE(forced.features.active(c.effect));
        EXPECT_TRUE(forced.features[c.effect].forced);
        ASSERT_EQ(skipped.mean.pixels.size(), forced.mean.pixels.size());
        size_t differing = 0;
        for (size_t i = 0; i < skipped.mean.pixels.size(); ++i)
            differing += skipped.mean.pixels[i] != forced.mean.pixels[i] ? 1 : 0;
        EXPECT_EQ(differing, 0u) << "of " << skipped.mean.pixels.size() << " channels";
        EXPECT_EQ(skipped.display.pixels, forced.display.pixels);
        // Not a black image: the comparison means something.
        EXPECT_GT(imageMean(skipped).mean, 0.01);
    }
}

// A uniform environment: uniform directions (the default, no table) and the table forced on
// sample the same distribution by different maps, so the images agree in expectation only.
TEST_F(Features, AUniformEnvironmentNeedsNoTable) {
    Scene scene = minimalScene();
    scene.environment.kind = EnvironmentKind::Uniform;
    scene.environment.color = glm::vec3(1.0f);
    RenderSettings s = small(Quality::Reference, 64);
    s.sampling = LightSampling::Nee;
    const RenderOutput uniform = renderOrFail(scene, s);
    EXPECT_EQ(uniform.features[Effect::EnvironmentSampling].mode, "uniform");
    s.forcedEffects = effectBit(Effect::EnvironmentSampling);
    const RenderOutput table = renderOrFail(scene, s);
    EXPECT_EQ(table.features[Effect::EnvironmentSampling].mode, "table");
    EXPECT_NE(uniform.mean.pixels, table.mean.pixels); // another estimator ...
    const ImageMean a = imageMean(uniform), b = imageMean(table);
    const double z = (a.mean - b.mean) / std::hypot(a.standardError, b.standardError);
    EXPECT_LT(std::fabs(z), 4.0) << a.mean << " +- " << a.standardError << " against " << b.mean << " +- "
                                 << b.standardError; // ... of the same image
    // A grey Lambert quad (albedo 0.8) under a white sky: radiance 0.8 where the quad fills
    // the view; the background is 1.
    EXPECT_NEAR(uniform.mean.at(24, 16)[0], 0.8f, 0.1f);
}

TEST_F(Features, SkippedPassesDoNotRun) {
    const Scene scene = minimalScene();
    const RenderOutput raster = renderOrFail(scene, small(Quality::Raster));
    EXPECT_EQ(passCount(raster, "path"), 0u);
    EXPECT_EQ(passCount(raster, "dof"), 0u);
    EXPECT_EQ(passCount(raster, "deferred"), 2u);
    const RenderOutput reference = renderOrFail(scene, small(Quality::Reference));
    EXPECT_EQ(passCount(reference, "gbuffer"), 0u);
    EXPECT_EQ(passCount(reference, "deferred"), 0u);
    EXPECT_EQ(passCount(reference, "path"), 2u);
    RenderSettings gather = small(Quality::Raster);
    gather.apertureRadius = 0.2f;
    gather.depthOfField = DepthOfField::Gather;
    const RenderOutput blurred = renderOrFail(scene, gather);
    EXPECT_TRUE(blurred.features.active(Effect::DepthOfFieldGather));
    EXPECT_EQ(passCount(blurred, "dof"), 1u);
}

// Where the scene calls for an effect, it is active and the image shows it.
TEST_F(Features, AnEffectTheSceneNeedsChangesTheImage) {
    Scene pinhole = plainDemoScene();
    pinhole.cameras[0].apertureRadius = 0.0f;
    Scene lens = pinhole;
    lens.cameras[0].apertureRadius = 0.06f;
    const RenderSettings s = small(Quality::Reference);
    const RenderOutput sharp = renderOrFail(pinhole, s), blurred = renderOrFail(lens, s);
    EXPECT_FALSE(sharp.features.active(Effect::ThinLens));
    EXPECT_TRUE(blurred.features.active(Effect::ThinLens));
    EXPECT_NE(sharp.mean.pixels, blurred.mean.pixels);

    const Scene mapped = makeDemoScene(); // with its normal texture and pattern
    const RenderOutput withMaps = renderOrFail(mapped, RenderSettings(small(Quality::Raster)));
    const RenderOutput without = renderOrFail(plainDemoScene(), small(Quality::Raster));
    EXPECT_TRUE(withMaps.features.active(Effect::NormalMapping));
    EXPECT_FALSE(without.features.active(Effect::NormalMapping));
    EXPECT_NE(withMaps.mean.pixels, without.mean.pixels);
}

// The pipelines' keys (their specialisation constants) follow the FeatureSet: skipped effects
// have no code, forced ones do.
TEST(FeatureVariants, SkippedEffectsHaveNoCodeInThePipelines) {
    Scene scene = plainDemoScene();
    scene.lights.clear();
    scene.cameras[0].apertureRadius = 0.0f;
    scene.environment = Environment{};
    scene.environment.kind = EnvironmentKind::Uniform;
    RenderSettings s;
    s.quality = Quality::Reference;
    render::MaterialFeatures materials;
    materials.anyPattern = true; // what a scene's upload would say; the FeatureSet decides
    FeatureSet f = analyzeFeatures(scene, s);
    render::PathVariant v = render::pathVariantFor(materials, f, s, false);
    EXPECT_FALSE(v.punctualLights);
    EXPECT_FALSE(v.emitterSampling);
    EXPECT_FALSE(v.thinLens);
    EXPECT_FALSE(v.features.anyAlphaMask);
    EXPECT_FALSE(v.features.anyPattern);
    EXPECT_EQ(v.features.normalClasses, 0u);
    EXPECT_EQ(v.envSampling, gpu::kEnvSamplingUniform);
    s.forcedEffects = effectBit(Effect::PunctualLights) | effectBit(Effect::ThinLens) |
                      effectBit(Effect::NormalMapping) | effectBit(Effect::EnvironmentSampling);
    f = analyzeFeatures(scene, s);
    v = render::pathVariantFor(materials, f, s, false);
    EXPECT_TRUE(v.punctualLights);
    EXPECT_TRUE(v.thinLens);
    EXPECT_EQ(v.features.normalClasses, (1u << gpu::kTextureClasses) - 1u);
    EXPECT_EQ(v.envSampling, gpu::kEnvSamplingTable);
    // Raster: no environment, no skybox read and no environment lighting in the deferred code.
    scene.environment = Environment{};
    RenderSettings raster;
    const render::DeferredVariant d = render::deferredVariantFor(analyzeFeatures(scene, raster), raster);
    EXPECT_FALSE(d.skybox);
    EXPECT_FALSE(d.environmentLit);
    EXPECT_TRUE(render::deferredVariantFor(analyzeFeatures(makeDemoScene(), raster), raster).skybox);
}

// PathKernel::Auto: the wavefront on a GPU; on a CPU device from kWavefrontPathsOnCpu paths
// (pixels x spp) on, or for an accumulating host, since below that its pipeline compiles cost
// more than its faster path pass saves, and from kWavefrontBuiltPathsOnCpu paths where the
// renderer holds its pipelines already; the explanation says which and why.
TEST(FeatureKernels, AutoOnACpuTakesTheWavefrontForLongRendersOrWhereItIsBuilt) {
    const features::SceneTraits traits = features::sceneTraits(makeDemoScene());
    RenderSettings s;
    s.quality = Quality::Reference;
    s.width = 1024;
    s.height = 1024;
    s.spp = 1; // 2^20 paths
    auto wavefront = [&](std::optional<bool> cpu) {
        return features::decideFeatures(traits, s, Camera{}, {cpu}).active(Effect::Wavefront);
    };
    EXPECT_FALSE(wavefront(true));
    EXPECT_FALSE(wavefront(std::nullopt)); // no device: as a CPU
    EXPECT_TRUE(wavefront(false));
    const std::string why = features::decideFeatures(traits, s, Camera{}, {true})[Effect::Wavefront].reason;
    EXPECT_NE(why.find("1024x1024 x 1 sample = 1048576 paths, under 2097152"), std::string::npos) << why;
    s.spp = 2; // 2^21 paths
    EXPECT_TRUE(wavefront(true));
    EXPECT_NE(features::decideFeatures(traits, s, Camera{}, {true})[Effect::Wavefront].reason.find("at least 2097152"),
              std::string::npos);
    s.spp = 1;
    s.accumulate = true;
    EXPECT_TRUE(wavefront(true));
    s.pathKernel = PathKernel::Megakernel;
    EXPECT_FALSE(wavefront(false));
    s.pathKernel = PathKernel::Wavefront;
    s.accumulate = false;
    s.width = s.height = 8;
    EXPECT_TRUE(wavefront(true));
    s.quality = Quality::Raster; // no paths at all
    EXPECT_FALSE(wavefront(false));
    s.quality = Quality::Reference;
    s.pathKernel = PathKernel::Auto; // short, on a CPU: the wavefront only where it is built already
    s.width = 128;
    s.height = 64; // 2^13 paths
    EXPECT_FALSE(features::decideFeatures(traits, s, Camera{}, {true, false}).active(Effect::Wavefront));
    const EffectDecision built = features::decideFeatures(traits, s, Camera{}, {true, true})[Effect::Wavefront];
    EXPECT_TRUE(built.active);
    EXPECT_NE(built.reason.find("an earlier frame built its pipelines for this scene, and 128x64 x 1 sample = "
                                "8192 paths, at least 8192"),
              std::string::npos)
        << built.reason;
    s.height = 63; // built, but too few paths for its dispatches to pay
    const EffectDecision few = features::decideFeatures(traits, s, Camera{}, {true, true})[Effect::Wavefront];
    EXPECT_FALSE(few.active);
    EXPECT_NE(few.reason.find("8064 paths, under 8192: the wavefront's pipelines are built"), std::string::npos)
        << few.reason;
    s.height = 64;
    s.pathKernel = PathKernel::Megakernel; // asked for: built or not
    EXPECT_FALSE(features::decideFeatures(traits, s, Camera{}, {true, true}).active(Effect::Wavefront));
}

// On a renderer of its own (no other test's pipelines in its cache): a short render on the CPU
// takes the megakernel until a frame has built the wavefront for the scene, then (from
// kWavefrontBuiltPathsOnCpu paths) the wavefront, with the same image to the bit.
TEST(FeatureKernels, AutoTakesTheWavefrontOnceARendererHoldsItsPipelines) {
    auto r = Renderer::create({});
    ASSERT_TRUE(r.ok()) << r.error().message;
    auto prepared = r->prepare(makeDemoScene());
    ASSERT_TRUE(prepared.ok()) << prepared.error().message;
    RenderSettings s;
    s.quality = Quality::Reference;
    s.width = 64;
    s.height = 64;
    s.spp = 2; // kWavefrontBuiltPathsOnCpu paths
    s.maxDepth = 3;
    auto first = r->render(*prepared, s);
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_FALSE(first->features.active(Effect::Wavefront));
    EXPECT_TRUE(first->paths.kernels.empty()); // the megakernel ran
    s.pathKernel = PathKernel::Wavefront;
    ASSERT_TRUE(r->render(*prepared, s).ok());
    s.pathKernel = PathKernel::Auto;
    auto later = r->render(*prepared, s);
    ASSERT_TRUE(later.ok()) << later.error().message;
    EXPECT_TRUE(later->features.active(Effect::Wavefront));
    EXPECT_NE(later->features[Effect::Wavefront].reason.find("an earlier frame built its pipelines"),
              std::string::npos);
    EXPECT_FALSE(later->paths.kernels.empty());
    EXPECT_EQ(later->mean.pixels, first->mean.pixels);
    EXPECT_GT(*std::max_element(first->mean.pixels.begin(), first->mean.pixels.end()), 0.0f); // not black
}

TEST(FeatureNames, RoundTripAndOnlyNeutralEffectsCanBeForced) {
    for (uint32_t i = 0; i < kEffectCount; ++i)
        EXPECT_EQ(parseEffect(toString(Effect(i))), Effect(i));
    EXPECT_FALSE(parseEffect("lens"));
    EXPECT_TRUE(isForceable(Effect::ThinLens));
    EXPECT_FALSE(isForceable(Effect::IndirectLight)); // no neutral input: max depth is the setting itself
    RenderSettings s;
    s.forcedEffects = effectBit(Effect::Bvh);
    auto out = test::renderer().render(minimalScene(), s);
    ASSERT_FALSE(out);
    EXPECT_NE(out.error().message.find("bvh cannot be forced"), std::string::npos) << out.error().message;
}

} // namespace
