// Depth of field as a post-process on the pinhole image (shared/dof.h has the model): phase 0
// turns the G-buffer's distances into axial depths and circle-of-confusion radii and records
// each tile's largest; phase 1 gathers within the reach of the tiles around each pixel.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/dof.h"
#include "shared/gbuffer.h"

layout(local_size_x = kDofTile, local_size_y = kDofTile) in;
layout(scalar, set = 0, binding = kBindDofRadiance) readonly buffer Radiance { vec4 radiance[]; };
layout(set = 0, binding = kBindDofSurface, rgba32ui) uniform readonly uimage2D surface;
layout(scalar, set = 0, binding = kBindDofCoc) buffer Cocs { vec2 cocs[]; }; // axial depth, radius
layout(scalar, set = 0, binding = kBindDofOut) writeonly buffer Out { vec4 result[]; };
layout(scalar, set = 0, binding = kBindDofTiles) buffer Tiles { uint tileReach[]; }; // cleared to 0
layout(scalar, push_constant) uniform Push { DofParams params; };

vec3 sum = vec3(0.0);
float weights = 0.0;

// Neighbour q at offset `offset` (pixels) from a pixel of depth and radius `own`, its taps
// `spacing` apart.
void gather(uint q, vec2 offset, vec2 own, float spacing) {
    vec2 other = cocs[q];
    // Behind this pixel: it spreads over it at most as far as this pixel's own disc.
    float r = other.x > own.x ? min(other.y, own.y) : other.y;
    // Coverage of this pixel by the disc, antialiased over one tap spacing at its rim.
    float cover = clamp((r - length(offset)) / spacing + 0.5, 0.0, 1.0);
    if (cover == 0.0) return;
    // The disc's area: its energy is spread over it (at least one tap's worth).
    float w = cover / max(r * r, 0.25 * spacing * spacing);
    sum += w * radiance[q].rgb;
    weights += w;
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(p), params.size))) return;
    int width = int(params.size.x), height = int(params.size.y);
    int tilesX = (width + int(kDofTile) - 1) / int(kDofTile), tilesY = (height + int(kDofTile) - 1) / int(kDofTile);
    uint index = uint(p.y * width + p.x);
    if (params.phase == 0u) {
        uvec4 s = imageLoad(surface, p);
        float z = kDofFar;
        if (s.w != kGBufferNoHit) {
            // The distance is along the view ray through the pixel centre; the axial depth is
            // its projection on the axis: focalOffset / F has length 1 / cos(off-axis angle).
            vec2 ndc = (vec2(p) + 0.5) / vec2(params.size) * 2.0 - 1.0;
            vec3 d = focalOffset(params.camera, ndc) / params.camera.focusDistance;
            z = uintBitsToFloat(s.x) / length(d);
        }
        float r = min(cocRadiusPixels(params.camera.apertureRadius, params.camera.focusDistance, params.scale, z),
                      kDofMaxRadius);
        cocs[index] = vec2(z, r);
        // (A shared-memory maximum per workgroup and one store was slower on lavapipe, whose
        // barriers split the shader.)
        atomicMax(tileReach[uint(p.y / int(kDofTile) * tilesX + p.x / int(kDofTile))], uint(ceil(r)));
        return;
    }
    // The reach: the largest radius of the tiles that can hold a disc covering this pixel.
    ivec2 tile = p / int(kDofTile);
    int tileSpan = (int(kDofMaxRadius) + int(kDofTile) - 1) / int(kDofTile);
    int reach = 0;
    for (int ty = max(tile.y - tileSpan, 0); ty <= min(tile.y + tileSpan, tilesY - 1); ++ty)
        for (int tx = max(tile.x - tileSpan, 0); tx <= min(tile.x + tileSpan, tilesX - 1); ++tx)
            reach = max(reach, int(tileReach[uint(ty * tilesX + tx)]));
    vec2 own = cocs[index];
    if (reach <= kDofDenseReach) {
        for (int dy = max(-reach, -p.y); dy <= min(reach, height - 1 - p.y); ++dy)
            for (int dx = max(-reach, -p.x); dx <= min(reach, width - 1 - p.x); ++dx)
                gather(uint((p.y + dy) * width + p.x + dx), vec2(dx, dy), own, 1.0);
    } else {
        // Ring k of 8k taps at radius k x spacing: each tap stands for the same area.
        float spacing = float(reach) / float(kDofRings);
        gather(index, vec2(0.0), own, spacing);
        for (int k = 1; k <= kDofRings; ++k) {
            int taps = 8 * k;
            float step = 6.2831853 / float(taps), start = 0.5 * float(k & 1) * step;
            vec2 rotate = vec2(cos(step), sin(step)); // tap to tap: one complex product
            vec2 offset = float(k) * spacing * vec2(cos(start), sin(start));
            for (int j = 0; j < taps; ++j, offset = vec2(offset.x * rotate.x - offset.y * rotate.y,
                                                           offset.x * rotate.y + offset.y * rotate.x)) {
                ivec2 q = p + ivec2(round(offset));
                if (any(lessThan(q, ivec2(0))) || q.x >= width || q.y >= height) continue;
                gather(uint(q.y * width + q.x), offset, own, spacing);
            }
        }
    }
    result[index] = vec4(weights > 0.0 ? sum / weights : radiance[index].rgb, 1.0);
}
