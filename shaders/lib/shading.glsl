// Direct shading: the punctual lights (lib/lights.glsl) through shared/brdf.h, and the light from all around, diffuse and specular: the environment
// (shared/env_lighting.h) where there is one, else the hemispherical ambient term. The
// including shader declares `lightTexels` (usamplerBuffer of LightGpu), `scene` (SceneUniforms), `irradianceTexels`
// (samplerBuffer of IrradianceGpu's nine coefficients; a texel buffer because lavapipe's
// storage-buffer loads cost tens of instructions a lane even at one address for all,
// docs/techniques.md 5.12), `prefilteredEnvironment` (samplerCube) and `dfgTexels` (samplerBuffer).
#ifndef PENUMBRA_LIB_SHADING_GLSL
#define PENUMBRA_LIB_SHADING_GLSL
#include "shared/brdf.h"
#include "shared/env_lighting.h"
#include "lib/dfg.glsl"
#include "lib/lights.glsl"
#include "shared/scene_gpu.h"

// Reflected radiance toward v from every punctual light (no shadows): `count` lights
// (kLightCountAtRunTime: scene.lightCount) of `kinds` (kLightKinds*), constants where the
// caller has them, so that the loop has a fixed trip count and no code for absent kinds.
vec3 shadePunctual(uint count, uint kinds, BrdfSurface s, vec3 p, vec3 n, vec3 v) {
    vec3 sum = vec3(0.0);
    const uint lights = count == kLightCountAtRunTime ? scene.lightCount : count;
    for (uint k = 0u; k < lights; ++k) {
        vec3 l;
        float distance;
        vec3 e = lightIncidentOf(kinds, loadLight(k), p, l, distance);
        float nl = dot(n, l);
        if (nl > 0.0) sum += materialBrdf(s, n, v, l) * e * nl;
    }
    return sum;
}

// What a surface reflects toward v of light from all around, given the radiance a white
// Lambert surface would reflect (E / pi) and the radiance around the mirror direction as
// the specular lobe of this roughness sees it. The lobe's directional albedo F0 a + b is the
// split sum's (specularAlbedo); dielectrics keep the rest for diffuse, as materialBrdf does.
vec3 aroundResponse(BrdfSurface s, float nv, vec3 diffuseIn, vec3 specularIn) {
    vec2 ab = specularAlbedo(s.model, s.roughness, nv);
    vec3 f0Dielectric = min(vec3(0.04) * s.specularColor, vec3(1.0)) * s.specularWeight;
    vec3 specDielectric = f0Dielectric * ab.x + ab.y * s.specularWeight;
    float specMax = max(specDielectric.x, max(specDielectric.y, specDielectric.z));
    // Compensation (s.energyBoost, 0 when off) scales each lobe as materialBrdf does.
    vec3 dielectric = (1.0 - specMax) * s.baseColor * diffuseIn +
                      specDielectric * (vec3(1.0) + f0Dielectric * s.energyBoost) * specularIn;
    vec3 metal = (s.baseColor * ab.x + ab.y) * (vec3(1.0) + s.baseColor * s.energyBoost) * specularIn;
    return mix(dielectric, metal, clamp(s.metallic, 0.0, 1.0));
}

// The hemispherical ambient (sky above the horizon, ground below) reflected toward v:
// Lambert from the cosine-weighted hemisphere around n, E = pi (Ls (1 + n.y) + Lg (1 - n.y)) / 2,
// and the specular lobe from the ambient around the mirror direction, blurred toward the
// average as the surface roughens.
vec3 shadeAmbient(BrdfSurface s, vec3 n, vec3 v) {
    float nv = max(dot(n, v), kBrdfMinCosine);
    vec3 diffuseIn = mix(scene.ambientGround, scene.ambientSky, 0.5 + 0.5 * n.y);
    vec3 r = reflect(-v, n);
    float blur = clamp(s.roughness, 0.05, 1.0);
    vec3 mirrorIn = mix(scene.ambientGround, scene.ambientSky, smoothstep(-blur, blur, r.y));
    return aroundResponse(s, nv, diffuseIn, mix(mirrorIn, diffuseIn, s.roughness * s.roughness));
}

// The environment reflected toward v: Lambert from the irradiance coefficients, the lobe
// from the prefiltered cube's mip for this roughness along the mirror direction.
vec3 shadeEnvironment(BrdfSurface s, vec3 n, vec3 v) {
    float nv = max(dot(n, v), kBrdfMinCosine);
    IrradianceGpu sh;
    for (int i = 0; i < 9; ++i) sh.c[i] = texelFetch(irradianceTexels, i);
    vec3 diffuseIn = irradiance(sh, n) / kBrdfPi;
    float levels = float(textureQueryLevels(prefilteredEnvironment));
    float lod = clamp(s.roughness, 0.0, 1.0) * (levels - 1.0);
    vec3 specularIn = textureLod(prefilteredEnvironment, reflect(-v, n), lod).rgb;
    return aroundResponse(s, nv, diffuseIn, specularIn);
}

#endif
