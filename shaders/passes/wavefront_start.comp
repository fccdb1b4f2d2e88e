// Wavefront path tracer, start kernel: one invocation per path of the launch. The camera ray
// through a uniform point in the pixel (box filter) from the thin lens (shared/lens.h), into
// the extend queue; hybrid quality (kFromGBuffer) takes the G-buffer's hit for this sample
// instead (shared/gbuffer.h: the triangle and its barycentrics), with the ray from the
// camera toward the rasterised point, and classifies it at once. The path's throughput,
// radiance and counters start here.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/wavefront.h"
#define PENUMBRA_PATH_PARAMS WavefrontStartParams
#define PENUMBRA_PATH_SAMPLE_PER_PATH
#define PENUMBRA_PATH_NO_LIGHT_SAMPLES
#include "lib/path.glsl"
#include "lib/wavefront.glsl"

void main() {
    loadPathUniforms();
    uint p = gl_GlobalInvocationID.x;
    wfCount(kWfKernelStart, params.pathCount, 1u);
    if (p >= params.pathCount) return;
    ivec2 pixel = wfPixel(p);
    pathSampleIndex = wfSample(p);
    vec4 r0 = pathRandom(pixel, 0u);
    // Row 0 at the top, as in the raster's image. Hybrid: the G-buffer's sample point, the
    // pixel centre moved by this sample's jitter (geometry moved by +jitter, so the centre sees
    // the scene at ndc - jitter).
    vec2 ndc = kFromGBuffer ? (vec2(pixel) + 0.5) / vec2(params.size) * 2.0 - 1.0 - params.jitterNdc
                            : (vec2(pixel) + r0.xy) / vec2(params.size) * 2.0 - 1.0;
    vec3 origin, dir;
    if (kThinLens) {
        lensRay(params.camera, ndc, r0.zw, origin, dir);
    } else { // what lensRay gives with aperture 0, to the bit (shared/lens.h)
        origin = params.camera.position;
        dir = normalize(focalOffset(params.camera, ndc));
    }
    wfSetThroughput(p, vec4(1.0, 1.0, 1.0, 0.0));
    wfSetRadiance(p, vec3(0.0));
    wfSetPathCounts(p, uvec4(0u));
    wfSetRayOrigin(p, origin);
    if (kFromGBuffer) { // the first hit is the rasteriser's
        uvec4 first = imageLoad(gbufferHit, pixel);
        uint tri = first.x == kGBufferNoHit ? kBvhNoHit : first.x;
        float t = 0.0;
        if (tri != kBvhNoHit) { // the ray toward the rasterised point, and its length
            VertexGpu a, b, c;
            loadCorners(tri, a, b, c);
            vec2 bary = uintBitsToFloat(first.yz);
            vec3 w = vec3(1.0 - bary.x - bary.y, bary);
            vec3 position = w.x * a.position + w.y * b.position + w.z * c.position;
            t = length(position - origin);
            dir = (position - origin) / t;
        }
        wfSetRayDir(p, dir);
        wfSetHit(p, uvec4(tri, floatBitsToUint(t), first.yz));
        classify(p, tri, 0u);
    } else {
        wfSetRayDir(p, dir);
        pushExtend(true, p);
    }
}
