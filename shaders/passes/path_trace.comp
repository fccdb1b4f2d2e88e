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
#define PENUMBRA_PATH_PARAMS PathTraceParams
#include "lib/path.glsl"

layout(local_size_x = kPathTile, local_size_y = kPathTile) in;

void main() {
    loadPathUniforms();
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
    bool finite;
    vec3 x = sampleRadiance(radiance, params.radianceClamp, finite);
    uvec4 sums = uvec4(raysTraced, bvhNodeVisits, interactions, finite ? 0u : 1u);
    if (params.sampleIndex != 0u) sums += loadCounters(index); // the first sample starts the sums
    storeCounters(index, sums);
    accumulateSample(index, params.sampleIndex, vec4(x, 1.0));
}
