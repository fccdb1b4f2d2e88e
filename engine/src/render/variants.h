// The pipelines' code follows the FeatureSet: which specialisation constants (the passes'
// variants, render/passes/) a frame's effects and settings select. What the scene does not
// call for is left out here, so the compiler drops it.
#pragma once

#include "penumbra/features.h"
#include "penumbra/settings.h"
#include "render/passes/deferred.h"
#include "render/passes/path_trace.h"

namespace penumbra::render {

// The material code the G-buffer and path pipelines keep: the texture classes the scene's
// materials use, masks and patterns only where they are active, every texture class of a
// kind whose effect is forced on.
MaterialFeatures materialFeaturesFor(MaterialFeatures scene, const FeatureSet& f);

// gpu::kEnvSampling* of the environment-sampling effect (kEnvSamplingNone when skipped).
uint32_t envSamplingOf(const FeatureSet& f);

// `fromGBuffer`: hybrid paths start at the G-buffer (a pinhole's view).
PathVariant pathVariantFor(MaterialFeatures scene, const FeatureSet& f, const RenderSettings& s, bool fromGBuffer);

DeferredVariant deferredVariantFor(const FeatureSet& f, const RenderSettings& s);
// The same with the scene's punctual lights as constants (their count while it is at most
// gpu::kLightCountMaxConstant, their kinds).
DeferredVariant deferredVariantFor(const FeatureSet& f, const RenderSettings& s, const GpuScene& scene);

} // namespace penumbra::render
