// Cube maps in Vulkan's convention (specification, "Cube Map Face Selection"): layer f of a
// cube image is face f = +X, -X, +Y, -Y, +Z, -Z; on face f, texture coordinates (s, t) in
// [0, 1] run along (sc, tc) of that table, s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2.
// The environment cube (env_cube.comp, cube_downsample.comp) and the CPU tests share these.
#ifndef PENUMBRA_SHARED_CUBEMAP_H
#define PENUMBRA_SHARED_CUBEMAP_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

const uint kBindEnvCubeTarget = 2; // storage image, rgba32f 2D array of 6 layers: one level of the cube
const uint kBindEnvCubeSource = 3; // storage image, rgba32f 2D array: the level above (downsampling)
const uint kEnvCubeGroupSize = 8;  // 8x8 texels per workgroup, z = face

// Push constants of both cube passes. 16 bytes.
struct EnvCubeParams {
    uint size;    // this level's face size, texels
    uint samples; // conversion: samples per texel along each axis (supersampling)
    uint pad0;
    uint pad1;
};
PENUMBRA_GPU_SIZE(EnvCubeParams, 16);

// The (unnormalised) direction through point (s, t) of face `face`.
PENUMBRA_FN vec3 cubeDirection(uint face, vec2 st) {
    float sc = 2.0f * st.x - 1.0f;
    float tc = 2.0f * st.y - 1.0f;
    if (face == 0u) return vec3(1.0f, -tc, -sc);
    if (face == 1u) return vec3(-1.0f, -tc, sc);
    if (face == 2u) return vec3(sc, 1.0f, tc);
    if (face == 3u) return vec3(sc, -1.0f, -tc);
    if (face == 4u) return vec3(sc, -tc, 1.0f);
    return vec3(-sc, -tc, -1.0f);
}

// The face a direction selects and its (s, t) there: xy = (s, t), z = face. Ties between
// major axes go to x, then y, as the table's order does.
PENUMBRA_FN vec3 cubeFaceCoordinates(vec3 d) {
    vec3 a = abs(d);
    uint face;
    float sc, tc, ma;
    if (a.x >= a.y && a.x >= a.z) {
        face = d.x >= 0.0f ? 0u : 1u;
        sc = d.x >= 0.0f ? -d.z : d.z;
        tc = -d.y;
        ma = a.x;
    } else if (a.y >= a.z) {
        face = d.y >= 0.0f ? 2u : 3u;
        sc = d.x;
        tc = d.y >= 0.0f ? d.z : -d.z;
        ma = a.y;
    } else {
        face = d.z >= 0.0f ? 4u : 5u;
        sc = d.z >= 0.0f ? d.x : -d.x;
        tc = -d.y;
        ma = a.z;
    }
    return vec3(0.5f * (sc / ma + 1.0f), 0.5f * (tc / ma + 1.0f), float(face));
}

PENUMBRA_GPU_END
#endif
