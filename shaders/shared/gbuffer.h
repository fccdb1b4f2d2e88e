// The G-buffer: what the raster pass leaves at each pixel's first hit, for the deferred
// shading pass and for the path tracer to continue a path from it. Four R32G32B32A32_UINT
// colour attachments (bit patterns: an integer target stores them untouched) and a depth
// attachment, all written by passes/gbuffer.frag:
//
//   #  name      contents (32-bit words x, y, z, w)
//   0  hit       triangle id, barycentrics b1, b2 (float), geometric normal (octahedral,
//                snorm16 x 2, on the viewer's side)
//   1  surface   distance from the eye along the view ray (float), shading normal (octahedral,
//                float x 2; after normal mapping and the normal strategy), material id
//   2  albedo    base colour (linear, after textures and vertex colour), metallic (floats;
//                kGBufferDiffuseOnly where the switch normal strategy shades as Lambert)
//   3  emission  emitted radiance, roughness (floats)
//   -  depth     D32_SFLOAT, the depth test's; not kept after the pass
//
// Where nothing was drawn, hit.x and surface.w are kGBufferNoHit and the rest is undefined.
// Why this layout:
//  - The hit names its triangle exactly: the id is the index the BVH stores (world triangle
//    order). The barycentrics are the rasteriser's perspective-correct ones at the sample
//    point, so v0 + b1 (v1 - v0) + b2 (v2 - v0), in the path tracer's own float arithmetic,
//    is a point of that triangle's plane within 2e-5 of the distance from the point the view
//    ray meets (tests/render/raster_test.cpp measures it). The rasteriser decides coverage
//    on vertices snapped to its sub-pixel grid, so on triangles much narrower than a pixel
//    the point can lie just outside the triangle; it is not clamped, because clamping moves
//    it along the sliver, off the view ray. 32-bit floats: 16-bit barycentrics would move
//    the point by up to 1/65536 of the triangle's size.
//  - Shading reads `surface`, `albedo` and `emission`: on lavapipe each 16-byte channel load
//    costs the deferred pass about 4 ms at 1280x720, so the hit stays out of its way. The position is eye + distance x
//    the view ray's direction, which the shading pass has anyway; a depth buffer would lose metres at the far plane.
//  - The shading normal is float32 octahedral: 16 bits would move it by up to 5e-5 rad, which
//    changes a GGX highlight of roughness 0.05 by several percent. The geometric normal only
//    decides sides (and the path tracer can recompute it from the triangle): 16 bits.
//  - Material values are floats, so deferred shading gives the bits shading at the fragment
//    would. Half floats (11 significant bits) were tried: they shift smooth surfaces by 1e-4
//    relative, which a 16-sample image's Z-test against a 1024-sample reference detects, and
//    cap emission at 65504; they saved no measurable time. The KHR_materials_specular
//    factors are the material's, read by id.
#ifndef PENUMBRA_SHARED_GBUFFER_H
#define PENUMBRA_SHARED_GBUFFER_H
#include "shared/compat.h"

PENUMBRA_GPU_BEGIN

const uint kGBufferHit = 0;
const uint kGBufferSurface = 1;
const uint kGBufferAlbedo = 2;
const uint kGBufferEmission = 3;
const uint kGBufferAttachments = 4;

const uint kGBufferNoHit = 0xFFFFFFFFu;
// The metallic word where the switch normal strategy gave up the mapped normal: the pixel is
// Lambert of its base colour about the (geometric) shading normal.
const float kGBufferDiffuseOnly = -1.0f;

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
const uint kViewSpecular = 7;        // colour: KHR_materials_specular colour x factor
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
