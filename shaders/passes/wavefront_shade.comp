// Wavefront path tracer, shade kernel: one pipeline per shade key (kShadeBits, shared/
// wavefront.h) with the material code that key's materials need (their texture classes,
// alpha mask, pattern), so a lane runs only what its surface calls for. At each queued hit:
// the surface's emission (weighted against the emitter sample that could have found it),
// the light samples of this interaction (every punctual light, the environment by its table
// or sphere, one emissive triangle chosen by power) written as shadow rays with what they
// would bring (the shadow kernel traces them), and a direction from the material's own
// sampler (shared/brdf_sampling.h) into the extend queue, with Russian roulette from
// rouletteDepth on. Emitters shine from both sides, as a hit on either side counts their
// emission. A metal mirror by its factors (kShadeMirror) takes no light samples: none can
// find its delta.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/wavefront.h"
#define PENUMBRA_PATH_PARAMS WavefrontParams
#define PENUMBRA_PATH_SAMPLE_PER_PATH
#include "lib/path.glsl"
#include "lib/wavefront.glsl"

layout(constant_id = kSpecWfShadeBits) const uint kShadeBits = 0u;
const bool kEmissive = (kShadeBits & kShadeEmissive) != 0u;
const bool kMirror = (kShadeBits & kShadeMirror) != 0u;
// Lambert alone (microfacet normal mapping keeps its own two-facet BRDF).
const bool kLambert = (kShadeBits & kShadeLambert) != 0u && !kMicrofacetNormals;

// The material's BRDF times the cosine, its pdf and its sampler (lib/path.glsl's), Lambert's
// alone for a Lambert key: the same numbers.
vec3 shadeReflected(BrdfSurface s, MicrofacetNormalFrame facets, vec3 n, vec3 ng, vec3 v, vec3 l) {
    return kLambert ? lambertBrdf(s, n, v, l) : reflectedToward(s, facets, n, ng, v, l);
}

float shadePdf(BrdfSurface s, MicrofacetNormalFrame facets, vec3 n, vec3 ng, vec3 v, vec3 l) {
    return kLambert ? lambertPdf(n, v, l) : materialPdfToward(s, facets, n, ng, v, l);
}

uint shadowRayCount = 0u;

// A light sample of path p: the shadow ray from the path's origin and what arrives along it.
void takeLightSample(uint p, vec3 l, float distance, vec3 arriving) {
    wfSetShadow(shadowRayCount, p, vec4(l, distance), arriving);
    ++shadowRayCount;
}

void main() {
    loadPathUniforms();
    uint key = params.kernel - kWfKernelShade;
    uint count = headsB[kWfQueueShade + key].count;
    wfCount(params.kernel, count, 1u);
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    uint p = wfQueued(kWfEntryShade + key, i);
    ivec2 pixel = wfPixel(p);
    pathSampleIndex = wfSample(p);
    uint depth = params.depth;
    uvec4 h = wfHit(p);
    BvhHitGpu hit = BvhHitGpu(h.x, uintBitsToFloat(h.y), uintBitsToFloat(h.zw), 0u);
    vec3 origin = wfRayOrigin(p), dir = wfRayDir(p);
    vec4 throughputPdf = wfThroughput(p);
    vec3 throughput = throughputPdf.xyz;
    float lastPdf = throughputPdf.w;
    uvec4 counts = wfPathCounts(p);
    bool lastDelta = (counts.w & kWfFlagDelta) != 0u;
    vec3 radiance = wfRadiance(p);
    ++counts.z;

    VertexGpu a, b, c;
    loadCorners(hit.triangle, a, b, c);
    vec3 w = vec3(1.0 - hit.barycentrics.x - hit.barycentrics.y, hit.barycentrics);
    // On the triangle, from its corners: exact on axis-aligned planes, where origin + t dir
    // would wander by rounding (and flip a procedural checker's cells).
    vec3 position = w.x * a.position + w.y * b.position + w.z * c.position;
    vec3 positionError = barycentricPointError(w, a.position, b.position, c.position);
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
    bool cutOut = kAnyAlphaMask && (m.flags & kMaterialAlphaMask) != 0u && base.a < m.alphaCutoff;
    bool extend = cutOut;
    if (cutOut) { // the path goes on through (an interaction all the same)
        wfSetRayOrigin(p, offsetRayOrigin(position, positionError, ng, -ng));
    } else {
        MaterialPoint mp = materialPoint(m, n, tangent, ng, v, uv0, uv1, kNoFootprint,
                                         kMicrofacetNormals ? kNormalStrategyNone : kNormalStrategy);
        n = mp.n;
        MicrofacetNormalFrame facets;
        if (kMicrofacetNormals) facets = microfacetNormalFrame(n, ng);
        if (kEmissive) {
            float emitWeight = 1.0; // camera rays see emitters as they are
            if (kEmitterSampling && depth > 0u && params.emitterCount > 0u && kSampling != kSamplingBrdf &&
                !lastDelta) {
                float lightPdf = emitterPdf(hit.triangle, 0.5 * twiceArea, hit.t, abs(dot(ngWinding, dir)));
                emitWeight = kSampling == kSamplingNee ? (lightPdf > 0.0 ? 0.0 : 1.0) : powerHeuristic(lastPdf, lightPdf);
            }
            radiance += throughput * mp.emitted * emitWeight;
        }
        BrdfSurface s =
            BrdfSurface(base.rgb, mp.metallic, m.specularColor, mp.roughness, m.specularFactor, kBrdfModel, 0.0);
        if (kEnergyCompensation) s.energyBoost = energyBoostAt(kBrdfModel, s.roughness, dot(n, v));
        if (mp.diffuse) s = lambertOf(s); // the switch strategy
        vec3 from = offsetRayOrigin(position, positionError, ng, ng); // shared/ray_offset.h
        wfSetRayOrigin(p, from);
        if (!kMirror) {
            // A metal mirror reflects nothing a light sample can find: no shadow rays for it.
            bool deltaOnly = brdfIsMirror(s.roughness) && s.metallic >= 1.0;
            for (uint k = 0u; kPunctualLights && k < scene.lightCount && !deltaOnly; ++k) {
                vec3 l;
                float distance;
                vec3 e = lightIncident(loadLight(k), position, l, distance);
                if (litFrom(n, ng, l))
                    takeLightSample(p, l, distance, throughput * shadeReflected(s, facets, n, ng, v, l) * e *
                                                        reflectedCosine(n, l));
            }
            const bool envLight = kEnvSampling != kEnvSamplingNone;
            if (envLight && kSampling != kSamplingBrdf && !deltaOnly) {
                vec4 ue = pathRandom(pixel, 3u * depth + 2u);
                float pdfLight;
                vec3 l = sampleLighting(ue.xyz, pdfLight);
                if (pdfLight > 0.0 && litFrom(n, ng, l)) {
                    float weight = kSampling == kSamplingMis
                                       ? powerHeuristic(pdfLight, shadePdf(s, facets, n, ng, v, l))
                                       : 1.0;
                    takeLightSample(p, l, kBvhInfinity,
                                    throughput * shadeReflected(s, facets, n, ng, v, l) *
                                        environmentRadianceOf(lighting, l) * reflectedCosine(n, l) * (weight / pdfLight));
                }
            }
            if (kEmitterSampling && params.emitterCount > 0u && kSampling != kSamplingBrdf &&
                depth + 1u < params.maxDepth && !deltaOnly) {
                vec4 ue = pathRandom(pixel, 3u * depth + 3u);
                vec3 l;
                float distance, pdfLight;
                vec3 le = sampleEmitter(ue.xyz, from, l, distance, pdfLight);
                if (pdfLight > 0.0 && litFrom(n, ng, l)) {
                    float weight = kSampling == kSamplingMis
                                       ? powerHeuristic(pdfLight, shadePdf(s, facets, n, ng, v, l))
                                       : 1.0;
                    takeLightSample(p, l, distance,
                                    throughput * shadeReflected(s, facets, n, ng, v, l) * le * reflectedCosine(n, l) *
                                        (weight / pdfLight));
                }
            }
        }
        vec4 u = pathRandom(pixel, 3u * depth + 1u);
        MaterialSample ms;
        if (kMicrofacetNormals) { // a walk over the two facets
            ms = sampleMicrofacetNormal(s, facets, ng, v, u.xyz, params.seed, uvec2(pixel), pathSampleIndex,
                                        0x10000u + 2u * kMicrofacetMaxVisits * depth);
        } else if (kLambert) {
            ms = sampleLambertWeighted(s, n, v, u.xyz);
        } else {
            ms = sampleMaterialWeighted(s, n, v, u.xyz);
        }
        vec3 l = ms.l;
        extend = ms.pdf > 0.0 && dot(ng, l) > 0.0; // else below the surface: the path ends
        if (extend) {
            throughput *= ms.weight;
            lastPdf = ms.pdf;
            lastDelta = ms.delta;
            if (depth + 1u >= params.rouletteDepth) {
                float survive = min(max(throughput.x, max(throughput.y, throughput.z)), 0.95);
                extend = u.w < survive;
                if (extend) throughput /= survive;
            }
        }
        if (extend) {
            wfSetRayDir(p, l);
            wfSetThroughput(p, vec4(throughput, lastPdf));
        }
    }
    wfSetRadiance(p, radiance);
    wfSetPathCounts(p, uvec4(counts.xyz, (lastDelta ? kWfFlagDelta : 0u) | (shadowRayCount << kWfShadowShift)));
    pushExtend(extend, p);
    pushShadow(shadowRayCount > 0u, p);
}
