// The G-buffer: what the raster pass leaves at each pixel's first hit, for the deferred
// shading pass and for the path tracer to continue a path from it. Six colour attachments
// and a depth attachment, all written by passes/gbuffer.frag:
//
//   #  name        format               contents
//   0  hit         R32G32B32A32_UINT    triangle id (kGBufferNoHit where nothing was drawn),
//                                       barycentrics b1, b2 (float bits), material id
//   1  position    R32G32B32A32_SFLOAT  world position xyz, distance from the eye along the view ray
//   2  normals     R32G32B32A32_SFLOAT  shading normal (after normal mapping and the normal
//                                       strategy), geometric normal (on the viewer's side):
//                                       both world space, octahedral (octEncode)
//   3  baseColor   R32G32B32A32_SFLOAT  base colour (linear, after textures), metallic
//   4  specular    R32G32B32A32_SFLOAT  KHR_materials_specular colour, specular factor
//   5  emission    R32G32B32A32_SFLOAT  emitted radiance, roughness
//   -  depth       D32_SFLOAT           the depth test's; not kept after the pass
//
// Why these formats:
//  - The hit is exact: the triangle id is the index the BVH stores (world triangle order), and
//    the barycentrics are the rasteriser's perspective-correct ones at the sample point, so
//    v0 + b1 (v1 - v0) + b2 (v2 - v0) is the point on that triangle the view ray meets, in
//    the path tracer's own float arithmetic. 32-bit floats, because a 16-bit barycentric
//    would move the point by 1/2048 of the triangle's size.
//  - The position is float32 as the rasteriser interpolates it: the shading pass needs it for
//    view and light vectors, and rebuilding it from a 24- or 32-bit depth loses metres at
//    the far plane.
//  - Normals are float32 octahedral: a 16-bit encoding moves a normal by up to 5e-5 rad, which
//    changes a GGX highlight of roughness 0.05 by several percent.
//  - Material values are float32 too, so deferred shading gives the bits shading at the
//    fragment would: half floats (11 significant bits) shifted smooth surfaces by 1e-4
//    relative, which a 16-sample image's Z-test against a 1024-sample reference detects,
//    and they cap emission at 65504. Six 16-byte channels cost no measurable time on
//    lavapipe against three 8-byte ones (the deferred pass is bound by shading).
// A pixel with kGBufferNoHit holds nothing else: the background shows through.
#ifndef PENUMBRA_SHARED_GBUFFER_H
#define PENUMBRA_SHARED_GBUFFER_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kGBufferHit = 0;
const uint kGBufferPosition = 1;
const uint kGBufferNormals = 2;
const uint kGBufferBaseColor = 3;
const uint kGBufferSpecular = 4;
const uint kGBufferEmission = 5;
const uint kGBufferAttachments = 6;

const uint kGBufferNoHit = 0xFFFFFFFFu;

// What the deferred pass writes: the shaded image, or one G-buffer channel to look at
// (`--debug-view`). Data views write values in [0, 1] meant to be shown as they are (the
// renderer turns off exposure, tone mapping and encoding for them); colour views write
// linear colour that goes through the output encoding like the shaded image.
const uint kViewShaded = 0;
const uint kViewDepth = 1;           // data: distance d as d / (d + focus distance)
const uint kViewShadingNormal = 2;   // data: n / 2 + 1/2
const uint kViewGeometricNormal = 3; // data: n / 2 + 1/2
const uint kViewBaseColor = 4;       // colour
const uint kViewMetallic = 5;        // data
const uint kViewRoughness = 6;       // data
const uint kViewSpecular = 7;        // colour: specular colour x factor
const uint kViewEmission = 8;        // colour
const uint kViewMaterialId = 9;      // data: a colour hashed from the id
const uint kViewTriangleId = 10;     // data: a colour hashed from the id
const uint kViewBarycentrics = 11;   // data: (1 - b1 - b2, b1, b2)
const uint kViewCount = 12;

// Octahedral encoding of a unit vector into [-1, 1]^2 (Cigolle et al. 2014) and back.
PENUMBRA_FN vec2 octEncode(vec3 n) {
    float l1 = abs(n.x) + abs(n.y) + abs(n.z);
    vec2 p = vec2(n.x, n.y) * (1.0f / max(l1, 1e-30f));
    if (n.z < 0.0f) {
        vec2 s = vec2(p.x >= 0.0f ? 1.0f : -1.0f, p.y >= 0.0f ? 1.0f : -1.0f);
        p = (vec2(1.0f) - abs(vec2(p.y, p.x))) * s;
    }
    return p;
}

PENUMBRA_FN vec3 octDecode(vec2 p) {
    vec3 n = vec3(p.x, p.y, 1.0f - abs(p.x) - abs(p.y));
    float t = max(-n.z, 0.0f);
    n.x += n.x >= 0.0f ? -t : t;
    n.y += n.y >= 0.0f ? -t : t;
    return normalize(n);
}

PENUMBRA_GPU_END
#endif
