// Every pass's specialisation constant ids, named once: the shaders declare
// layout(constant_id = kSpec...) with them and the passes (engine/src/render/passes/) set them
// by the same names. The struct-layout test checks each shader's SpecId decorations against
// this list. The values the constants take are the kBrdf*, kNormalStrategy*, kEnvSampling*,
// kSampling* and kView* constants of the other shared headers, or 0/1 for booleans.
#ifndef PENUMBRA_SHARED_SPEC_CONSTANTS_H
#define PENUMBRA_SHARED_SPEC_CONSTANTS_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// Material code (lib/textures.glsl, lib/materials.glsl), in every shader that reads
// materials: the G-buffer fragment shader and the path tracer. Texture classes: bit c for size
// class c of that slot kind in use.
const uint kSpecBaseColorClasses = 0;
const uint kSpecEmissiveClasses = 1;
const uint kSpecNormalClasses = 2;
const uint kSpecMetallicRoughnessClasses = 3;
const uint kSpecAnyAlphaMask = 4; // some material cuts out (alphaMode MASK)
const uint kSpecAnyPattern = 5;   // some material has a procedural pattern

// The path tracer (passes/path_trace.comp), after the material constants.
const uint kSpecPathBrdfModel = 6;      // kBrdf*
const uint kSpecPathNormalStrategy = 7; // kNormalStrategy*
const uint kSpecPathFromGBuffer = 8;    // hybrid: paths start at the G-buffer's hits
const uint kSpecPathEnvSampling = 9;    // kEnvSampling*
const uint kSpecPathEnvSphereN = 10;    // the tessellated sphere's subdivisions (shared/env_sphere.h)
const uint kSpecPathSampling = 11;      // kSampling*
const uint kSpecPathEnergyCompensation = 12;
const uint kSpecPathPunctualLights = 13;  // shadow rays toward the scene's punctual lights
const uint kSpecPathEmitterSampling = 14; // light samples toward emissive triangles
const uint kSpecPathThinLens = 15;        // camera rays from the lens (else the pinhole's)
const uint kSpecPathSobol = 16;           // Owen-scrambled Sobol samples (else independent)
// The wavefront kernels (passes/wavefront_*.comp), after the path tracer's.
const uint kSpecWfShadeKeys = 17;         // the scene's shade keys (shared/wavefront.h)
const uint kSpecWfShadeBits = 18;         // a shade kernel's key: kShade* bits
const uint kSpecPathEnvironmentKind = 19; // kEnvironment* of the scene (kEnvironmentAnyKind: read at run time)

// The deferred pass (passes/deferred.comp).
const uint kSpecDeferredView = 0;           // kView*
const uint kSpecDeferredBrdfModel = 1;      // kBrdf*
const uint kSpecDeferredEnvironmentLit = 2; // the prefiltered environment and irradiance light it
const uint kSpecDeferredEnergyCompensation = 3;
const uint kSpecDeferredSkybox = 4; // the background reads the skybox (else black)
const uint kSpecDeferredLightCount = 5; // the punctual lights, or kLightCountAtRunTime (scene.lightCount)
const uint kSpecDeferredLightKinds = 6; // bit kLight* for each kind of punctual light present
const uint kSpecDeferredFirstSample = 7; // the pass writes sample 0: the mean is the sample, M2 zero
const uint kSpecDeferredTiles = 8;       // kDeferredTiles*: the tile list it shades, or the whole image

// The encode pass (passes/encode.frag).
const uint kSpecEncodeMode = 0;    // kEncode* with its or'ed flags (shared/encode.h)
const uint kSpecEncodeTonemap = 1; // kTonemap* (shared/tonemap.h)

PENUMBRA_GPU_END
#endif
