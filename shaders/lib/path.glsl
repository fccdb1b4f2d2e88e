// What the path tracer's kernels share (passes/path_trace.comp and the wavefront's
// passes/wavefront_*.comp): the scene's bindings (shared/path_trace.h), the specialisation
// constants that decide the path code (kSpecPath*, shared/spec_constants.h), the sample's
// random numbers, and the light samples: toward the environment by its table or sphere, toward
// an emissive triangle chosen by power, and what the material reflects of them. Before
// including, define PENUMBRA_PATH_PARAMS, the push constants' struct (its seed, sampleIndex,
// envTableSize and emitterCount are read here), PENUMBRA_PATH_NO_LIGHT_SAMPLES where a
// kernel takes none, and PENUMBRA_PATH_SAMPLE_PER_PATH where the sample index is each path's
// own (the kernel sets pathSampleIndex before drawing a random number) rather than the
// push constants' sampleIndex.
#ifndef PENUMBRA_LIB_PATH_GLSL
#define PENUMBRA_LIB_PATH_GLSL
#include "shared/brdf_sampling.h"
#include "shared/env_sampling.h"
#include "shared/env_sphere.h"
#include "shared/environment_gpu.h"
#include "shared/microfacet_normal_mapping.h"
#include "shared/mis.h"
#include "shared/normal_mapping.h"
#include "shared/path_trace.h"
#include "shared/random.h"
#include "shared/ray_offset.h"
#include "shared/scene_gpu.h"
#include "shared/spec_constants.h"

#include "shared/gbuffer.h"

layout(constant_id = kSpecPathBrdfModel) const uint kBrdfModel = kBrdfGgx;
layout(constant_id = kSpecPathNormalStrategy) const uint kNormalStrategy = kNormalStrategyKeller;
layout(constant_id = kSpecPathFromGBuffer) const bool kFromGBuffer = false;
layout(constant_id = kSpecPathEnvSampling) const uint kEnvSampling = kEnvSamplingTable;
layout(constant_id = kSpecPathEnvSphereN) const uint kEnvSphereN = 32u;
layout(constant_id = kSpecPathSampling) const uint kSampling = kSamplingMis;
layout(constant_id = kSpecPathEnergyCompensation) const bool kEnergyCompensation = false; // shared/brdf.h, BrdfSurface::energyBoost
layout(constant_id = kSpecPathPunctualLights) const bool kPunctualLights = true;      // shadow rays to scene.lightCount lights
layout(constant_id = kSpecPathEmitterSampling) const bool kEmitterSampling = true;     // light samples toward params.emitterCount emitters
layout(constant_id = kSpecPathThinLens) const bool kThinLens = true;            // camera rays from the lens (else the pinhole's)
layout(constant_id = kSpecPathSobol) const bool kSobol = false;              // Owen-scrambled Sobol samples (else independent)
// Microfacet-based normal mapping (shared/microfacet_normal_mapping.h): the material is the
// two-facet microsurface over ng, evaluated, sampled and weighted as one BRDF.
const bool kMicrofacetNormals = kNormalStrategy == kNormalStrategyMicrofacet;

#define PENUMBRA_BVH_BINDING kBindPathBvh
#define PENUMBRA_BVH_COUNT_VISITS
#include "lib/bvh.glsl"

layout(set = 0, binding = kBindPathVertices) uniform usamplerBuffer vertexTexels;
layout(set = 0, binding = kBindPathIndices) uniform usamplerBuffer indexTexels;
#include "lib/vertices.glsl"
layout(set = 0, binding = kBindPathMaterials) uniform usamplerBuffer materialTexels;
layout(set = 0, binding = kBindPathLights) uniform usamplerBuffer lightTexels;
// Storage buffers, not uniform buffers: lavapipe compiles a shader variant with the values
// of the uniform buffers that decide its branches inlined, and pushed descriptors made that a
// new compilation (milliseconds, and megabytes never freed) for every dispatch.
// The scene's uniforms and both environments, read as R32G32B32A32_UINT texels into these
// globals by loadPathUniforms() at the start of every kernel: lavapipe's storage-buffer loads
// cost tens of instructions a lane even where every lane reads one address, a texel fetch a
// few (docs/techniques.md 5.12); the fetches of members a kernel does not use are removed.
layout(set = 0, binding = kBindPathScene) uniform usamplerBuffer sceneTexels;
layout(set = 0, binding = kBindPathEnvironment) uniform usamplerBuffer environmentTexels;
layout(set = 0, binding = kBindPathLighting) uniform usamplerBuffer lightingTexels;
SceneUniforms scene;
EnvironmentGpu environment;
EnvironmentGpu lighting;

EnvironmentGpu environmentFromTexels(usamplerBuffer t) {
    uvec4 a = texelFetch(t, 0), b = texelFetch(t, 1), c = texelFetch(t, 2), d = texelFetch(t, 3);
    uvec4 e = texelFetch(t, 4), f = texelFetch(t, 5), g = texelFetch(t, 6);
    SkyGpu sky = SkyGpu(uintBitsToFloat(c.xyz), uintBitsToFloat(c.w), uintBitsToFloat(d.xyz), uintBitsToFloat(d.w),
                        uintBitsToFloat(e.xyz), uintBitsToFloat(e.w), uintBitsToFloat(f.xyz), uintBitsToFloat(f.w),
                        uintBitsToFloat(g.xyz), uintBitsToFloat(g.w));
    return EnvironmentGpu(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.x), uintBitsToFloat(b.y), uintBitsToFloat(b.z),
                          b.w, sky);
}

void loadPathUniforms() {
    uvec4 s0 = texelFetch(sceneTexels, 0), s1 = texelFetch(sceneTexels, 1);
    scene = SceneUniforms(uintBitsToFloat(s0.xyz), s0.w, uintBitsToFloat(s1.xyz), s1.w);
    environment = environmentFromTexels(environmentTexels);
    lighting = environmentFromTexels(lightingTexels);
}
layout(set = 0, binding = kBindPathEnvironmentMap) uniform sampler2D environmentMap;
layout(scalar, set = 0, binding = kBindPathMean) buffer Mean { vec4 means[]; };
layout(scalar, set = 0, binding = kBindPathM2) buffer M2 { vec4 m2s[]; };
layout(set = 0, binding = kBindPathLightingTable) uniform usamplerBuffer lightingTable;
layout(set = 0, binding = kBindPathEmitters) uniform usamplerBuffer emitterTable;
layout(set = 0, binding = kBindPathEmitterProbability) uniform samplerBuffer emitterProbability;
layout(set = 0, binding = kBindPathGBufferHit, rgba32ui) uniform readonly uimage2D gbufferHit;
layout(scalar, set = 0, binding = kBindPathCounters) buffer Counters { PathCountersGpu counters[]; };
layout(set = 0, binding = kBindPathDfg) uniform samplerBuffer dfgTexels;

uint raysTraced = 0u;
layout(scalar, push_constant) uniform Push { PENUMBRA_PATH_PARAMS params; };
// The accumulation and the counters are written as storage buffers and read through texel
// views of them (lib/accumulate.glsl), so a kernel reads what the dispatches before it left,
// never what it has written itself.
layout(set = 0, binding = kBindPathMeanTexels) uniform samplerBuffer meanTexels;
layout(set = 0, binding = kBindPathM2Texels) uniform samplerBuffer m2Texels;
layout(set = 0, binding = kBindPathCounterTexels) uniform usamplerBuffer counterTexels;
#include "lib/accumulate.glsl"
// PathCountersGpu's four words in order.
uvec4 loadCounters(uint pixel) { return texelFetch(counterTexels, int(pixel)); }
void storeCounters(uint pixel, uvec4 c) { counters[pixel] = PathCountersGpu(c.x, c.y, c.z, c.w); }
// A path's radiance as the accumulation takes it: a non-finite sample would poison the
// pixel's mean for good, so it is dropped (zero, `finite` false, counted by the caller); with
// `clamp` (params.radianceClamp) > 0 it is scaled down to that largest component (a bias).
vec3 sampleRadiance(vec3 radiance, float clamp, out bool finite) {
    finite = !any(isnan(radiance)) && !any(isinf(radiance));
    float largest = max(radiance.r, max(radiance.g, radiance.b));
    if (finite && clamp > 0.0 && largest > clamp) radiance *= clamp / largest;
    return finite ? radiance : vec3(0.0);
}
#include "lib/dfg.glsl"
// The scene's environment kind (kEnvironment*, both the full and the lighting environment's).
layout(constant_id = kSpecPathEnvironmentKind) const uint kEnvironmentKind = kEnvironmentAnyKind;
#define PENUMBRA_ENVIRONMENT_KIND kEnvironmentKind
#include "lib/environment.glsl"
#include "lib/lights.glsl"
#include "lib/materials.glsl"

// The sample the random numbers are drawn for.
#ifdef PENUMBRA_PATH_SAMPLE_PER_PATH
uint pathSampleIndex = 0u;
#else
#define pathSampleIndex params.sampleIndex
#endif

// Dimension group `group` of this pixel's sample (shared/random.h).
vec4 pathRandom(ivec2 pixel, uint group) {
    return kSobol ? sobol4Owen(params.seed, uvec2(pixel), pathSampleIndex, group)
                  : random4(params.seed, uvec2(pixel), pathSampleIndex, group);
}

// Texture lookups at level 0: a path's hits have no pixel footprint.
const UvGradients kNoFootprint = UvGradients(vec2(0.0), vec2(0.0), vec2(0.0), vec2(0.0));

// The three corners of world triangle `tri`.
void loadCorners(uint tri, out VertexGpu a, out VertexGpu b, out VertexGpu c) {
    a = vertexAt(indexAt(3u * tri));
    b = vertexAt(indexAt(3u * tri + 1u));
    c = vertexAt(indexAt(3u * tri + 2u));
}

bool visible(vec3 from, vec3 dir, float distance) {
    ++raysTraced;
    BvhHitGpu h = bvhAnyHit(BvhRayGpu(from, 0.0, dir, distance * (1.0 - 1e-4)));
    return h.triangle == kBvhNoHit;
}

#ifndef PENUMBRA_PATH_NO_LIGHT_SAMPLES
// Entry i of an alias table read as texels (shared/alias_table.h).
AliasEntry loadAlias(usamplerBuffer table, uint i) {
    uvec4 t = texelFetch(table, int(i));
    return AliasEntry(uintBitsToFloat(t.x), t.y, uintBitsToFloat(t.z), t.w);
}

// The solid-angle pdf with which sampleLighting returns world direction d.
float lightingPdf(vec3 d) {
    if (kEnvSampling == kEnvSamplingUniform) return 0.25 / kPi;
    uvec2 size = params.envTableSize;
    vec3 m = rotateAboutY(d, lighting.cosRotation, -lighting.sinRotation); // world -> map
    if (kEnvSampling == kEnvSamplingSphere) {
        uint tri = envSphereLocate(m, kEnvSphereN);
        vec3 a, b, c;
        envSphereTriangle(tri, kEnvSphereN, a, b, c);
        return envSpherePdf(loadAlias(lightingTable, tri).pdf, a, b, c, m);
    }
    float sinTheta;
    uint texel = envTexelOf(m, size.x, size.y, sinTheta);
    return envSolidAnglePdf(loadAlias(lightingTable, texel).pdf, size.x, size.y, sinTheta);
}

// A world direction toward the lighting environment, by its table, and its pdf.
vec3 sampleLighting(vec3 u, out float pdf) {
    if (kEnvSampling == kEnvSamplingUniform) { // z uniform in [-1, 1], the azimuth uniform
        float z = 1.0 - 2.0 * u.x, r = sqrt(max(1.0 - z * z, 0.0)), phi = 2.0 * kPi * u.y;
        pdf = 0.25 / kPi;
        return vec3(r * cos(phi), r * sin(phi), z);
    }
    uvec2 size = params.envTableSize;
    float fraction;
    if (kEnvSampling == kEnvSamplingSphere) { // a triangle by power, a point uniform in it
        uint slot = aliasSlot(u.x, envSphereTriangleCount(kEnvSphereN), fraction);
        uint tri = aliasPick(slot, loadAlias(lightingTable, slot), fraction);
        vec3 a, b, c;
        envSphereTriangle(tri, kEnvSphereN, a, b, c);
        vec3 m = normalize(envSpherePoint(a, b, c, u.yz));
        pdf = envSpherePdf(loadAlias(lightingTable, tri).pdf, a, b, c, m);
        return rotateAboutY(m, lighting.cosRotation, lighting.sinRotation); // map -> world
    }
    uint slot = aliasSlot(u.x, size.x * size.y, fraction);
    uint texel = aliasPick(slot, loadAlias(lightingTable, slot), fraction);
    vec3 m = envTexelDirection(texel, size.x, size.y, u.yz);
    vec3 d = rotateAboutY(m, lighting.cosRotation, lighting.sinRotation); // map -> world
    pdf = lightingPdf(d);
    return d;
}

// The solid-angle pdf of choosing the point `distance` away on emitting triangle `tri` (area
// `area`, |cos| between its normal and the ray `cosLight`) by sampleEmitter.
float emitterPdf(uint tri, float area, float distance, float cosLight) {
    float p = texelFetch(emitterProbability, int(tri)).x;
    return cosLight > 0.0 && area > 0.0 ? p * distance * distance / (area * cosLight) : 0.0;
}

// A point on an emissive triangle chosen by power (uniform on it), seen from `from`: the unit
// direction to it, the distance a shadow ray may go, its emitted radiance and the solid-angle
// pdf.
vec3 sampleEmitter(vec3 u, vec3 from, out vec3 toLight, out float distance, out float pdf) {
    pdf = 0.0;
    float fraction;
    uint slot = aliasSlot(u.x, params.emitterCount, fraction);
    uint tri = loadAlias(emitterTable, aliasPick(slot, loadAlias(emitterTable, slot), fraction)).pad0;
    VertexGpu a, b, c;
    loadCorners(tri, a, b, c);
    float su = sqrt(u.y); // uniform on the triangle
    vec3 w = vec3(1.0 - su, su * (1.0 - u.z), su * u.z);
    vec3 p = w.x * a.position + w.y * b.position + w.z * c.position;
    vec3 cr = cross(b.position - a.position, c.position - a.position);
    float twiceArea = length(cr);
    vec3 d = p - from;
    float exact = length(d);
    if (!(exact > 0.0) || !(twiceArea > 0.0)) return vec3(0.0);
    toLight = d / exact;
    float cosLight = abs(dot(cr, toLight)) / twiceArea;
    pdf = emitterPdf(tri, 0.5 * twiceArea, exact, cosLight);
    // The shadow ray stops at the point moved off the emitter toward `from` by its rounding
    // bound (shared/ray_offset.h): the point as computed may lie just behind the emitter's
    // own surface, which would then shadow it.
    vec3 q = offsetRayOrigin(p, barycentricPointError(w, a.position, b.position, c.position), cr / twiceArea, -d);
    distance = min(length(q - from), exact);
    MaterialGpu m = loadMaterial(a.material);
    vec2 uv0 = w.x * a.uv0 + w.y * b.uv0 + w.z * c.uv0, uv1 = w.x * a.uv1 + w.y * b.uv1 + w.z * c.uv1;
    return m.emissive * sampleSlot(m.emissiveTexture, uv0, uv1, kNoFootprint, vec4(1.0), kEmissiveClasses, true).rgb;
}

#endif

// A light sample toward l at a surface point: whether l can light it from this side, what the
// material reflects (f, times reflectedCosine: with microfacet normals the two-facet BRDF
// already holds the geometric cosine, so 1), and the material pdf MIS weighs it against.
bool litFrom(vec3 n, vec3 ng, vec3 l) {
    return (kMicrofacetNormals || dot(n, l) > 0.0) && dot(ng, l) > 0.0;
}

vec3 reflectedToward(BrdfSurface s, MicrofacetNormalFrame facets, vec3 n, vec3 ng, vec3 v, vec3 l) {
    return kMicrofacetNormals ? microfacetNormalBrdfCos(s, facets, ng, v, l) : materialBrdf(s, n, v, l);
}

float reflectedCosine(vec3 n, vec3 l) {
    return kMicrofacetNormals ? 1.0 : dot(n, l);
}

float materialPdfToward(BrdfSurface s, MicrofacetNormalFrame facets, vec3 n, vec3 ng, vec3 v, vec3 l) {
    return kMicrofacetNormals ? microfacetNormalPdf(s, facets, ng, v, l) : materialPdf(s, n, v, l);
}

#endif
