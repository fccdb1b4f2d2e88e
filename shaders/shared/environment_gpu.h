// The environment as the GPU sees it: per scene (uniform buffer) and per render (push
// constants), and the background pass's bindings. Radiance seen toward world direction d:
// intensity * L(R^-1 d), R the rotation about +y (see penumbra::environmentRadiance, the CPU
// reference this must match).
#ifndef PENUMBRA_SHARED_ENVIRONMENT_GPU_H
#define PENUMBRA_SHARED_ENVIRONMENT_GPU_H
#include "shared/compat.h"
#include "shared/sky.h"

PENUMBRA_GPU_BEGIN

// Matches penumbra::EnvironmentKind.
const uint kEnvironmentNone = 0;
const uint kEnvironmentUniform = 1;
const uint kEnvironmentSky = 2;
const uint kEnvironmentLatLong = 3;
const uint kEnvironmentAnyKind = 0xFFu; // a specialisation constant's "read the kind at run time"

const uint kBindEnvironment = 0;    // storage buffer, EnvironmentGpu (the cube pass)
const uint kBindEnvironmentMap = 1; // combined image sampler: lat-long rgba32f, repeat in s, clamp in t

// 112 bytes.
struct EnvironmentGpu {
    vec3 color; // Uniform: radiance
    uint kind;  // kEnvironment*
    float intensity;
    float cosRotation; // of the content's rotation about +y
    float sinRotation;
    uint pad0;
    SkyGpu sky; // Sky
};
PENUMBRA_GPU_SIZE(EnvironmentGpu, 112);

PENUMBRA_GPU_END
#endif
