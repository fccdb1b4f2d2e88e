// Scene data as the GPU sees it: vertices and materials (storage buffers) and the
// per-frame lighting uniforms. World space, metres; radiance in linear RGB.
#ifndef PENUMBRA_SHARED_SCENE_GPU_H
#define PENUMBRA_SHARED_SCENE_GPU_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

// One vertex, pulled from a storage buffer by gl_VertexIndex (no vertex input state), so
// the path tracer can later read the same buffer. 28 bytes.
struct VertexGpu {
    vec3 position; // world space
    vec3 normal;   // world space, unit length
    uint material; // index into the material buffer
};
PENUMBRA_GPU_SIZE(VertexGpu, 28);

// Matches penumbra::Procedural.
const uint kPatternPlain = 0;
const uint kPatternChecker = 1;

// 32 bytes.
struct MaterialGpu {
    vec3 baseColor;     // linear albedo
    uint pattern;       // kPattern*
    vec3 patternColor;  // second checker colour
    float patternScale; // checker cell size, metres
};
PENUMBRA_GPU_SIZE(MaterialGpu, 32);

// Lighting for the frame. 60 bytes.
struct SceneUniforms {
    vec3 sunDirection;  // direction the light travels, unit length
    vec3 sunIrradiance; // linear RGB irradiance on a surface facing the sun
    vec3 ambientSky;    // radiance of the upper hemisphere
    vec3 ambientGround; // radiance of the lower hemisphere
    vec3 background;    // radiance where no geometry is hit
};
PENUMBRA_GPU_SIZE(SceneUniforms, 60);

PENUMBRA_GPU_END
#endif
