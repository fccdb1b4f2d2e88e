// Raster pass, fragment stage: Lambert shading under a directional sun plus a
// hemispherical ambient term. Writes linear radiance.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/raster.h"
#include "shared/scene_gpu.h"

layout(scalar, set = 0, binding = kBindRasterMaterials) readonly buffer Materials { MaterialGpu materials[]; };
layout(scalar, set = 0, binding = kBindRasterScene) uniform Scene { SceneUniforms scene; };

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) flat in uint inMaterial;
layout(location = 0) out vec4 outRadiance;

const float kPi = 3.14159265358979;

vec3 albedoAt(MaterialGpu m, vec3 p) {
    if (m.pattern == kPatternChecker) {
        ivec3 cell = ivec3(floor(p / m.patternScale));
        if (((cell.x + cell.y + cell.z) & 1) != 0) return m.patternColor;
    }
    return m.baseColor;
}

void main() {
    vec3 n = normalize(inNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 albedo = albedoAt(materials[inMaterial], inWorldPos);
    // Irradiance: the sun's cosine term, and for a sky and a ground of uniform radiance split
    // by the horizon E = pi (Ls (1 + n.y) / 2 + Lg (1 - n.y) / 2).
    vec3 irradiance = scene.sunIrradiance * max(dot(n, -scene.sunDirection), 0.0);
    irradiance += kPi * mix(scene.ambientGround, scene.ambientSky, 0.5 + 0.5 * n.y);
    outRadiance = vec4(albedo / kPi * irradiance, 1.0);
}
