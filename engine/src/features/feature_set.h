// Feature analysis: what a scene holds that decides which effects a render needs (SceneTraits,
// taken once when a scene is prepared), and the decision itself (decideFeatures), which the
// renderer follows to choose its pipelines, GPU data and passes. penumbra/features.h is the
// public side.
#pragma once

#include <cstdint>

#include "penumbra/features.h"
#include <optional>

#include "penumbra/scene.h"
#include "penumbra/settings.h"

namespace penumbra::features {

struct SceneTraits {
    uint32_t materials = 0;
    uint32_t normalMapped = 0;  // materials with a normal texture
    uint32_t alphaMasked = 0;   // materials with alphaMode MASK
    uint32_t patterned = 0;     // materials with a procedural pattern
    uint32_t mirrorCapable = 0; // materials whose roughness is, or a texture may make it, below the mirror limit
    uint32_t punctualLights = 0;
    uint64_t triangles = 0;
    uint64_t emissiveTriangles = 0; // triangles whose material emits
    EnvironmentKind environment = EnvironmentKind::None;
};

SceneTraits sceneTraits(const Scene& scene);

// What PathKernel::Auto weighs besides the render's length.
struct KernelFacts {
    // Whether the device is a CPU (lavapipe); unknown (no device yet, as for --explain) decides
    // as for a CPU, the device every machine has.
    std::optional<bool> cpuDevice;
    // Whether the renderer holds the wavefront's pipelines for this scene's variant already
    // (an earlier frame built them): then they cost nothing more and a short render takes them too.
    bool wavefrontBuilt = false;
};

// `camera` is the camera the render uses (its aperture matters unless the settings override it).
FeatureSet decideFeatures(const SceneTraits& scene, const RenderSettings& settings, const Camera& camera,
                          KernelFacts kernel = {});

} // namespace penumbra::features
