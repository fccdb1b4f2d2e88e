// The split sum's table of the specular lobe's directional albedo (shared/env_lighting.h),
// read by the raster's environment shading and by multiple-scattering compensation
// (shared/brdf.h, BrdfSurface::energyBoost) in every pass. The including shader declares
// `dfgTable` (vec2[]).
#ifndef PENUMBRA_LIB_DFG_GLSL
#define PENUMBRA_LIB_DFG_GLSL
#include "shared/brdf.h"
#include "shared/env_lighting.h"

// The split sum's scale and bias of the specular lobe's directional albedo, F0 a + b, for
// this model, roughness and N.V: bilinear in the table (shared/env_lighting.h).
vec2 specularAlbedo(uint model, float roughness, float nv) {
    float n1 = float(kDfgSize - 1u);
    vec2 p = vec2(clamp(nv, 0.0, 1.0), clamp(roughness, 0.0, 1.0)) * n1;
    uvec2 i = min(uvec2(p), uvec2(kDfgSize - 2u));
    vec2 f = p - vec2(i);
    uint m = min(model, kBrdfModelCount - 1u);
    vec2 a = mix(dfgTable[dfgIndex(m, i.y, i.x)], dfgTable[dfgIndex(m, i.y, i.x + 1u)], f.x);
    vec2 b = mix(dfgTable[dfgIndex(m, i.y + 1u, i.x)], dfgTable[dfgIndex(m, i.y + 1u, i.x + 1u)], f.x);
    return mix(a, b, f.y);
}

// BrdfSurface::energyBoost for this model, roughness and N.V: 1 / E - 1 with E = a + b, the
// lobe's albedo for F0 = 1; 0 for the mirror, whose delta loses nothing.
float energyBoostAt(uint model, float roughness, float nv) {
    if (brdfIsMirror(roughness)) return 0.0;
    vec2 ab = specularAlbedo(model, roughness, nv);
    return brdfEnergyBoost(ab.x + ab.y);
}

#endif
