// Raster pass, fragment stage: Lambert shading of the base colour (factor x vertex colour x
// texture) under a directional sun plus a hemispherical ambient term, alpha-mask cut-outs,
// and emission. Writes linear radiance.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/raster.h"
#include "shared/scene_gpu.h"
#include "lib/textures.glsl"

layout(scalar, set = 0, binding = kBindRasterMaterials) readonly buffer Materials { MaterialGpu materials[]; };
layout(scalar, set = 0, binding = kBindRasterScene) uniform Scene { SceneUniforms scene; };

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) flat in uint inMaterial;
layout(location = 3) in vec4 inUv;
layout(location = 4) in vec4 inColor;
layout(location = 0) out vec4 outRadiance;

const float kPi = 3.14159265358979;

vec4 baseColorAt(MaterialGpu m, vec3 p, UvGradients g) {
    vec4 base = m.baseColorFactor * inColor;
    if (m.pattern == kPatternChecker) {
        ivec3 cell = ivec3(floor(p / m.patternScale));
        if (((cell.x + cell.y + cell.z) & 1) != 0) base.rgb = m.patternColor;
    }
    return base * sampleSlot(m.baseColorTexture, inUv.xy, inUv.zw, g, vec4(1.0));
}

void main() {
    // Derivatives first, in uniform control flow (see lib/textures.glsl).
    UvGradients g = UvGradients(dFdx(inUv.xy), dFdy(inUv.xy), dFdx(inUv.zw), dFdy(inUv.zw));
    MaterialGpu m = materials[inMaterial];
    vec4 base = baseColorAt(m, inWorldPos, g);
    if ((m.flags & kMaterialAlphaMask) != 0u && base.a < m.alphaCutoff) discard;
    vec3 n = normalize(inNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 albedo = base.rgb;
    // Irradiance: the sun's cosine term, and for a sky and a ground of uniform radiance split
    // by the horizon E = pi (Ls (1 + n.y) / 2 + Lg (1 - n.y) / 2).
    vec3 irradiance = scene.sunIrradiance * max(dot(n, -scene.sunDirection), 0.0);
    irradiance += kPi * mix(scene.ambientGround, scene.ambientSky, 0.5 + 0.5 * n.y);
    vec3 emitted = m.emissive * sampleSlot(m.emissiveTexture, inUv.xy, inUv.zw, g, vec4(1.0)).rgb;
    outRadiance = vec4(albedo / kPi * irradiance + emitted, 1.0);
}
