// Path-tracing pass (reference quality): one path per pixel and sample, from a thin-lens
// camera ray (shared/lens.h) through the BVH (lib/bvh.glsl). At each surface: its emission,
// next event estimation to every punctual light (a shadow ray each: delta lights need no
// MIS), to the environment (shared/env_sampling.h) and to one emissive triangle chosen by
// power (precompute/emitters.h), then a direction from the material's own sampler
// (shared/brdf_sampling.h). Paths that escape see the environment: the full one for camera
// rays, the lighting one after a bounce (a sun that a directional light stands for is not
// counted twice). Environment and emitter light found both ways is weighted by the power
// heuristic (shared/mis.h), or comes one way only (kSampling). Emitters shine from both
// sides, as a hit on either side counts their emission. Russian roulette from rouletteDepth
// on, survivors divided by their survival probability. The result is folded into the
// running mean and M2.
// Hybrid quality (kFromGBuffer) starts each path at the G-buffer's hit for this sample
// (shared/gbuffer.h: the triangle and its barycentrics) instead of tracing the camera ray:
// the rest of the path is the same code.
// The BRDF model, the normal strategy, the hybrid start, the environment strategy (and its
// sphere's size), the light sampling mode, energy compensation, punctual lights, emitter
// samples, the thin lens and the sampler (independent or Owen-scrambled Sobol) are
// specialisation constants (kSpecPath*, shared/spec_constants.h, after the material code's):
// what the scene does not call for has no code (features/feature_set.h decides). A positive params.radianceClamp scales a path's radiance down to that largest
// component: fewer fireflies, but biased (off by default).
#version 460
#extension GL_GOOGLE_include_directive : require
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

layout(local_size_x = kPathTile, local_size_y = kPathTile) in;
layout(scalar, set = 0, binding = kBindPathVertices) readonly buffer Vertices { VertexGpu vertices[]; };
layout(scalar, set = 0, binding = kBindPathIndices) readonly buffer Indices { uint indices[]; };
layout(set = 0, binding = kBindPathMaterials) uniform usamplerBuffer materialTexels;
layout(set = 0, binding = kBindPathLights) uniform usamplerBuffer lightTexels;
// Storage buffers, not uniform buffers: lavapipe compiles a shader variant with the values
// of the uniform buffers that decide its branches inlined, and pushed descriptors made that a
// new compilation (milliseconds, and megabytes never freed) for every dispatch.
layout(scalar, set = 0, binding = kBindPathScene) readonly buffer Scene { SceneUniforms scene; };
layout(scalar, set = 0, binding = kBindPathEnvironment) readonly buffer Environment { EnvironmentGpu environment; };
layout(scalar, set = 0, binding = kBindPathLighting) readonly buffer Lighting { EnvironmentGpu lighting; };
layout(set = 0, binding = kBindPathEnvironmentMap) uniform sampler2D environmentMap;
layout(scalar, set = 0, binding = kBindPathMean) buffer Mean { vec4 means[]; };
layout(scalar, set = 0, binding = kBindPathM2) buffer M2 { vec4 m2s[]; };
layout(set = 0, binding = kBindPathLightingTable) uniform usamplerBuffer lightingTable;
layout(set = 0, binding = kBindPathEmitters) uniform usamplerBuffer emitterTable;
layout(set = 0, binding = kBindPathEmitterProbability) uniform samplerBuffer emitterProbability;
layout(set = 0, binding = kBindPathGBufferHit, rgba32ui) uniform readonly uimage2D gbufferHit;
layout(scalar, set = 0, binding = kBindPathCounters) buffer Counters { PathCountersGpu counters[]; };
layout(scalar, set = 0, binding = kBindPathDfg) readonly buffer Dfg { vec2 dfgTable[]; };

uint raysTraced = 0u;
layout(scalar, push_constant) uniform Push { PathTraceParams params; };
#include "lib/accumulate.glsl"
#include "lib/dfg.glsl"
#include "lib/environment.glsl"
#include "lib/lights.glsl"
#include "lib/materials.glsl"

// Dimension group `group` of this pixel's sample (shared/random.h).
vec4 pathRandom(ivec2 pixel, uint group) {
    return kSobol ? sobol4Owen(params.seed, uvec2(pixel), params.sampleIndex, group)
                  : random4(params.seed, uvec2(pixel), params.sampleIndex, group);
}

// Texture lookups at level 0: a path's hits have no pixel footprint.
const UvGradients kNoFootprint = UvGradients(vec2(0.0), vec2(0.0), vec2(0.0), vec2(0.0));

// The three corners of world triangle `tri`.
void loadCorners(uint tri, out VertexGpu a, out VertexGpu b, out VertexGpu c) {
    a = vertices[indices[3u * tri]];
    b = vertices[indices[3u * tri + 1u]];
    c = vertices[indices[3u * tri + 2u]];
}

bool visible(vec3 from, vec3 dir, float distance) {
    ++raysTraced;
    BvhHitGpu h = bvhAnyHit(BvhRayGpu(from, 0.0, dir, distance * (1.0 - 1e-4)));
    return h.triangle == kBvhNoHit;
}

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

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(pixel), params.size))) return;
    vec4 r0 = pathRandom(pixel, 0u);
    // A uniform point in the pixel (box filter); row 0 at the top, as in the raster's image.
    // Hybrid: the G-buffer's sample point, the pixel centre moved by this sample's jitter
    // (geometry moved by +jitter, so the centre sees the scene at ndc - jitter).
    vec2 ndc = kFromGBuffer ? (vec2(pixel) + 0.5) / vec2(params.size) * 2.0 - 1.0 - params.jitterNdc
                            : (vec2(pixel) + r0.xy) / vec2(params.size) * 2.0 - 1.0;
    vec3 origin, dir;
    if (kThinLens) {
        lensRay(params.camera, ndc, r0.zw, origin, dir);
    } else { // what lensRay gives with aperture 0, to the bit (shared/lens.h)
        origin = params.camera.position;
        dir = normalize(focalOffset(params.camera, ndc));
    }
    uvec4 first = kFromGBuffer ? imageLoad(gbufferHit, pixel) : uvec4(0u);
    vec3 radiance = vec3(0.0), throughput = vec3(1.0);
    const bool envLight = kEnvSampling != kEnvSamplingNone;
    uint interactions = 0u;
    float lastPdf = 0.0;     // of the material sample that made the current ray
    bool lastDelta = false;  // that sample was a mirror's delta: no light sample could find it
    // Interactions 0 .. maxDepth - 1; the ray leaving the last one is traced too, for the
    // environment it may escape to (not a surface interaction, and its light samples were
    // taken there), but what it hits is beyond the limit. So every strategy counts the same
    // paths: emitter samples at interaction k light interaction k + 1, and are taken only
    // where k + 1 is within the limit.
    for (uint depth = 0u; depth <= params.maxDepth; ++depth) {
        BvhHitGpu hit;
        if (kFromGBuffer && depth == 0u) { // the first hit is the rasteriser's
            hit = BvhHitGpu(first.x == kGBufferNoHit ? kBvhNoHit : first.x, 0.0, uintBitsToFloat(first.yz), 0u);
        } else {
            hit = bvhClosestHit(BvhRayGpu(origin, 0.0, dir, kBvhInfinity));
            ++raysTraced;
        }
        if (hit.triangle == kBvhNoHit) {
            if (depth == 0u) {
                radiance += environmentRadianceOf(environment, dir);
            } else {
                float weight = 1.0;
                if (envLight && kSampling == kSamplingNee && !lastDelta) weight = 0.0;
                if (envLight && kSampling == kSamplingMis && !lastDelta)
                    weight = powerHeuristic(lastPdf, lightingPdf(dir));
                radiance += throughput * environmentRadianceOf(lighting, dir) * weight;
            }
            break;
        }
        if (depth == params.maxDepth) break;
        ++interactions;
        VertexGpu a, b, c;
        loadCorners(hit.triangle, a, b, c);
        vec3 w = vec3(1.0 - hit.barycentrics.x - hit.barycentrics.y, hit.barycentrics);
        // On the triangle, from its corners: exact on axis-aligned planes, where origin + t dir
        // would wander by rounding (and flip a procedural checker's cells).
        vec3 position = w.x * a.position + w.y * b.position + w.z * c.position;
        vec3 positionError = barycentricPointError(w, a.position, b.position, c.position);
        if (kFromGBuffer && depth == 0u) { // the ray toward the rasterised point, and its length
            hit.t = length(position - origin);
            dir = (position - origin) / hit.t;
        }
        vec3 v = -dir;
        vec3 cr = cross(b.position - a.position, c.position - a.position);
        float twiceArea = length(cr);
        vec3 ngWinding = cr / twiceArea;
        bool front = dot(ngWinding, v) >= 0.0;
        vec3 ng = front ? ngWinding : -ngWinding; // on the side the ray came from
        vec3 ni = w.x * a.normal + w.y * b.normal + w.z * c.normal;
        // Corner normals that cancel (or are zero) leave the geometric one.
        vec3 n = dot(ni, ni) > 1e-30 ? normalize(ni) : ngWinding;
        vec4 tangent = w.x * a.tangent + w.y * b.tangent + w.z * c.tangent;
        tangent.w = a.tangent.w;
        if (!front) { // the back of a double-sided surface: its whole frame turns over
            n = -n;
            tangent = -tangent;
        }
        vec2 uv0 = w.x * a.uv0 + w.y * b.uv0 + w.z * c.uv0, uv1 = w.x * a.uv1 + w.y * b.uv1 + w.z * c.uv1;
        vec4 color = w.x * a.color + w.y * b.color + w.z * c.color;
        MaterialGpu m = loadMaterial(a.material);
        vec4 base = baseColorAt(m, position, color, uv0, uv1, kNoFootprint);
        if (kAnyAlphaMask && (m.flags & kMaterialAlphaMask) != 0u && base.a < m.alphaCutoff) {
            origin = offsetRayOrigin(position, positionError, ng, -ng); // cut out: the path goes on through
            continue;
        }
        MaterialPoint mp = materialPoint(m, n, tangent, ng, v, uv0, uv1, kNoFootprint,
                                         kMicrofacetNormals ? kNormalStrategyNone : kNormalStrategy);
        n = mp.n;
        MicrofacetNormalFrame facets;
        if (kMicrofacetNormals) facets = microfacetNormalFrame(n, ng);
        float emitWeight = 1.0; // camera rays see emitters as they are
        if (kEmitterSampling && depth > 0u && params.emitterCount > 0u && kSampling != kSamplingBrdf && !lastDelta) {
            float lightPdf = emitterPdf(hit.triangle, 0.5 * twiceArea, hit.t, abs(dot(ngWinding, dir)));
            emitWeight = kSampling == kSamplingNee ? (lightPdf > 0.0 ? 0.0 : 1.0)
                                                         : powerHeuristic(lastPdf, lightPdf);
        }
        radiance += throughput * mp.emitted * emitWeight;
        BrdfSurface s =
            BrdfSurface(base.rgb, mp.metallic, m.specularColor, mp.roughness, m.specularFactor, kBrdfModel, 0.0);
        if (kEnergyCompensation) s.energyBoost = energyBoostAt(kBrdfModel, s.roughness, dot(n, v));
        if (mp.diffuse) s = lambertOf(s); // the switch strategy
        vec3 from = offsetRayOrigin(position, positionError, ng, ng); // shared/ray_offset.h
        // A metal mirror reflects nothing a light sample can find: no shadow rays for it.
        bool deltaOnly = brdfIsMirror(s.roughness) && s.metallic >= 1.0;
        for (uint k = 0u; kPunctualLights && k < scene.lightCount && !deltaOnly; ++k) {
            vec3 l;
            float distance;
            vec3 e = lightIncident(loadLight(k), position, l, distance);
            if (litFrom(n, ng, l) && visible(from, l, distance))
                radiance += throughput * reflectedToward(s, facets, n, ng, v, l) * e * reflectedCosine(n, l);
        }
        if (envLight && kSampling != kSamplingBrdf && !deltaOnly) {
            vec4 ue = pathRandom(pixel, 3u * depth + 2u);
            float pdfLight;
            vec3 l = sampleLighting(ue.xyz, pdfLight);
            if (pdfLight > 0.0 && litFrom(n, ng, l) && visible(from, l, kBvhInfinity)) {
                float weight = kSampling == kSamplingMis
                                   ? powerHeuristic(pdfLight, materialPdfToward(s, facets, n, ng, v, l))
                                   : 1.0;
                radiance += throughput * reflectedToward(s, facets, n, ng, v, l) *
                            environmentRadianceOf(lighting, l) * reflectedCosine(n, l) * (weight / pdfLight);
            }
        }
        if (kEmitterSampling && params.emitterCount > 0u && kSampling != kSamplingBrdf && depth + 1u < params.maxDepth &&
            !deltaOnly) {
            vec4 ue = pathRandom(pixel, 3u * depth + 3u);
            vec3 l;
            float distance, pdfLight;
            vec3 le = sampleEmitter(ue.xyz, from, l, distance, pdfLight);
            if (pdfLight > 0.0 && litFrom(n, ng, l) && visible(from, l, distance)) {
                float weight = kSampling == kSamplingMis
                                   ? powerHeuristic(pdfLight, materialPdfToward(s, facets, n, ng, v, l))
                                   : 1.0;
                radiance += throughput * reflectedToward(s, facets, n, ng, v, l) * le * reflectedCosine(n, l) *
                            (weight / pdfLight);
            }
        }
        vec4 u = pathRandom(pixel, 3u * depth + 1u);
        MaterialSample ms;
        if (kMicrofacetNormals) { // a walk over the two facets
            ms = sampleMicrofacetNormal(s, facets, ng, v, u.xyz, params.seed, uvec2(pixel), params.sampleIndex,
                                        0x10000u + 2u * kMicrofacetMaxVisits * depth);
        } else {
            ms = sampleMaterialWeighted(s, n, v, u.xyz);
        }
        vec3 l = ms.l;
        if (!(ms.pdf > 0.0) || dot(ng, l) <= 0.0) break; // below the surface: the path ends
        throughput *= ms.weight;
        lastPdf = ms.pdf;
        lastDelta = ms.delta;
        if (depth + 1u >= params.rouletteDepth) {
            float survive = min(max(throughput.x, max(throughput.y, throughput.z)), 0.95);
            if (!(u.w < survive)) break;
            throughput /= survive;
        }
        origin = from;
        dir = l;
    }
    uint index = uint(pixel.y) * params.size.x + uint(pixel.x);
    // A non-finite sample would poison the pixel's mean for good: it is dropped, and counted.
    bool finite = !any(isnan(radiance)) && !any(isinf(radiance));
    float largest = max(radiance.r, max(radiance.g, radiance.b));
    if (finite && params.radianceClamp > 0.0 && largest > params.radianceClamp)
        radiance *= params.radianceClamp / largest;
    uvec4 sums = uvec4(raysTraced, bvhNodeVisits, interactions, finite ? 0u : 1u);
    if (params.sampleIndex != 0u) // the first sample starts the sums
        sums += uvec4(counters[index].rays, counters[index].nodeVisits, counters[index].interactions,
                      counters[index].rejected);
    counters[index].rays = sums.x;
    counters[index].nodeVisits = sums.y;
    counters[index].interactions = sums.z;
    counters[index].rejected = sums.w;
    accumulateSample(index, params.sampleIndex, vec4(finite ? radiance : vec3(0.0), 1.0));
}
