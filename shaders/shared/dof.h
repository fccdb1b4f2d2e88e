// Depth of field from G-buffer depth (passes/dof_gather.comp), the fast approximation set
// against the thin lens the path tracer traces (shared/lens.h). A point at axial depth z seen
// through a lens of radius R focused at F spreads over a disc on the focal plane of radius
// R |z - F| / z (the thin-lens circle of confusion); one pixel spans 2 F tan(fovY / 2) / H
// there, so in pixels
//   r(z) = R |z - F| / z * H / (2 F tan(fovY / 2)),
// tending to R H / (2 F tan(fovY / 2)) for the background at infinity.
// Phase 0 turns each pixel's G-buffer distance into (z, r) and records the largest r of each
// 8x8 tile; phase 1 gathers, for each pixel, the neighbours whose disc covers it, each
// weighted by coverage / its disc's area so that a spread point keeps its energy. How far a
// pixel looks is the largest r of the tiles around it: every neighbour up to 6 pixels away,
// beyond that 6 rings of 8, 16, ..., 48 taps (equal area per tap) out to that reach, so no
// pixel reads more than 169 neighbours. A neighbour behind the pixel may
// spread over it only as far as the pixel's own disc (a sharp foreground hides the blurred
// background behind it). What that cannot know: what a blurred foreground hides (the lens
// sees around it; the pinhole image has nothing there), and the aperture's shape (discs only).
#ifndef PENUMBRA_SHARED_DOF_H
#define PENUMBRA_SHARED_DOF_H
#include "shared/compat.h"
#include "shared/lens.h"

PENUMBRA_GPU_BEGIN

const uint kBindDofRadiance = 0; // storage buffer vec4[], read: the pinhole image's radiance
const uint kBindDofSurface = 1;  // storage image rgba32ui: the G-buffer's surface channel (phase 0)
const uint kBindDofCoc = 2;      // storage buffer vec2[]: axial depth and radius, by phase 0 for phase 1
const uint kBindDofOut = 3;      // storage buffer vec4[], written by phase 1
const uint kBindDofTiles = 4;    // storage buffer uint[]: per kDofTile^2 tile, ceil of its largest radius
const uint kDofTile = 8;         // 8x8 threads per workgroup, and the tiles' size
const int kDofDenseReach = 6;    // reaches up to this read every neighbour; larger ones, rings
const int kDofRings = 6;
// Discs are clamped to this radius in pixels: it bounds a pixel's gather to (2 x 16 + 1)^2
// neighbours.
const float kDofMaxRadius = 16.0f;
const float kDofFar = 1e30f; // the axial depth of pixels where nothing was drawn

// 96 bytes.
struct DofParams {
    LensCameraGpu camera;
    uvec2 size;  // image size, pixels
    uint phase;  // 0: depths and radii; 1: gather
    float scale; // H / (2 F tan(fovY / 2)): pixels per metre on the focal plane
};
PENUMBRA_GPU_SIZE(DofParams, 96);

// The circle of confusion's radius in pixels at axial depth z (kDofFar: the limit at
// infinity), unclamped.
PENUMBRA_FN float cocRadiusPixels(float apertureRadius, float focusDistance, float scale, float z) {
    float spread = z >= kDofFar ? 1.0f : abs(z - focusDistance) / z;
    return apertureRadius * spread * scale;
}

PENUMBRA_GPU_END
#endif
