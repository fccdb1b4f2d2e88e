// The split sum's table of the specular lobe's directional albedo (shared/env_lighting.h),
// read by the raster's environment shading and by multiple-scattering compensation
// (shared/brdf.h, BrdfSurface::energyBoost) in every pass. The including shader declares
// `dfgTexels` (a samplerBuffer of R32G32_SFLOAT: on lavapipe a texel fetch at per-lane
// addresses costs far fewer instructions than a storage-buffer load, docs/techniques.md 5.12).
#ifndef PENUMBRA_LIB_DFG_GLSL
#define PENUMBRA_LIB_DFG_GLSL
#include "shared/brdf.h"
#include "shared/env_lighting.h"

// The split sum's scale and bias of the specular lobe's directional albedo, F0 a + b, for
// this model, roughness and N.V: bilinear in the table (shared/env_lighting.h).
vec2 specularAlbedo(uint model, float roughness, float nv) {
    DfgCell c = dfgCell(model, kBrdfModelCount, roughness, nv);
    vec2 low = mix(texelFetch(dfgTexels, int(c.entries.x)).xy, texelFetch(dfgTexels, int(c.entries.y)).xy, c.weights.x);
    vec2 high = mix(texelFetch(dfgTexels, int(c.entries.z)).xy, texelFetch(dfgTexels, int(c.entries.w)).xy, c.weights.x);
    return mix(low, high, c.weights.y);
}

// BrdfSurface::energyBoost for this model, roughness and N.V: 1 / E - 1 with E = a + b, the
// lobe's albedo for F0 = 1; 0 for the mirror, whose delta loses nothing.
float energyBoostAt(uint model, float roughness, float nv) {
    if (brdfIsMirror(roughness)) return 0.0;
    vec2 ab = specularAlbedo(model, roughness, nv);
    return brdfEnergyBoost(ab.x + ab.y);
}

#endif
