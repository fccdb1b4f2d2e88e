// FeatureSet to pipeline variants (variants.h).
#include "render/variants.h"

#include "shared/spec_constants.h"
#include "shared/textures.h"

namespace penumbra::render {

// The enum numbers its values as the shader's constants do.
static_assert(uint32_t(LightSampling::Mis) == gpu::kSamplingMis &&
              uint32_t(LightSampling::Brdf) == gpu::kSamplingBrdf && uint32_t(LightSampling::Nee) == gpu::kSamplingNee);

MaterialFeatures materialFeaturesFor(MaterialFeatures m, const FeatureSet& f) {
    constexpr uint32_t kEveryClass = (1u << gpu::kTextureClasses) - 1u;
    if (f[Effect::NormalMapping].forced) m.normalClasses = kEveryClass;
    m.anyAlphaMask = f.active(Effect::AlphaMask);
    m.anyPattern = f.active(Effect::ProceduralPatterns);
    return m;
}

uint32_t envSamplingOf(const FeatureSet& f) {
    if (!f.active(Effect::EnvironmentSampling)) return gpu::kEnvSamplingNone;
    switch (f.environmentSampling) {
    case EnvironmentSampling::Uniform: return gpu::kEnvSamplingUniform;
    case EnvironmentSampling::Sphere: return gpu::kEnvSamplingSphere;
    case EnvironmentSampling::Auto: // resolved by the decision: never here
    case EnvironmentSampling::Table: break;
    }
    return gpu::kEnvSamplingTable;
}

PathVariant pathVariantFor(MaterialFeatures scene, const FeatureSet& f, const RenderSettings& s, bool fromGBuffer) {
    PathVariant v;
    v.features = materialFeaturesFor(scene, f);
    v.brdf = uint32_t(s.brdf);
    v.normalStrategy = uint32_t(s.normalStrategy);
    v.fromGBuffer = fromGBuffer;
    v.envSampling = envSamplingOf(f);
    v.sampling = uint32_t(s.sampling);
    v.energyCompensation = s.energyCompensation;
    v.punctualLights = f.active(Effect::PunctualLights);
    v.emitterSampling = f.active(Effect::EmitterSampling);
    v.thinLens = f.active(Effect::ThinLens);
    v.sobol = s.sampleSequence == SampleSequence::Sobol;
    return v;
}

DeferredVariant deferredVariantFor(const FeatureSet& f, const RenderSettings& s) {
    DeferredVariant v;
    v.view = uint32_t(s.debugView);
    v.brdf = uint32_t(s.brdf);
    v.environmentLit = f.active(Effect::EnvironmentLighting);
    v.energyCompensation = s.energyCompensation;
    v.skybox = f.active(Effect::Skybox);
    return v;
}

DeferredVariant deferredVariantFor(const FeatureSet& f, const RenderSettings& s, const GpuScene& scene) {
    DeferredVariant v = deferredVariantFor(f, s);
    v.lightCount = scene.lightCount <= gpu::kLightCountMaxConstant ? scene.lightCount : gpu::kLightCountAtRunTime;
    v.lightKinds = scene.lightKinds;
    return v;
}

} // namespace penumbra::render
