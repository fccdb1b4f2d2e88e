// Deferred tile classification: each 8x8 tile of the G-buffer (one workgroup) goes into one
// list by what its pixels hold: only the background (sky), only surfaces, or both (mixed);
// the deferred pass then shades each list with a pipeline that has only that kind's code
// (lavapipe runs every branch a shader has for every lane: without lists every pixel paid
// for the skybox's cube sample and for the whole shading). A list is a count with the
// dispatch's other two sizes beside it (DeferredTileListGpu), read by vkCmdDispatchIndirect,
// and the tiles' places (x | y << 16, in tiles).
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/deferred.h"
#include "shared/gbuffer.h"

layout(local_size_x = kDeferredTile, local_size_y = kDeferredTile) in;
layout(set = 0, binding = kBindClassifySurface, rgba32ui) uniform readonly uimage2D surfaceImage;
layout(scalar, set = 0, binding = kBindClassifyHeads) buffer Heads { DeferredTileListGpu heads[kDeferredTileLists]; };
layout(scalar, set = 0, binding = kBindClassifyTiles) writeonly buffer Tiles { uint tiles[]; };
layout(scalar, push_constant) uniform Push { DeferredClassifyParams params; };

shared uint seen; // bit 0: a pixel without a hit; bit 1: a pixel with one

void main() {
    if (gl_LocalInvocationIndex == 0u) seen = 0u;
    barrier();
    uvec2 p = gl_GlobalInvocationID.xy;
    if (all(lessThan(p, params.size))) atomicOr(seen, imageLoad(surfaceImage, ivec2(p)).w == kGBufferNoHit ? 1u : 2u);
    barrier();
    if (gl_LocalInvocationIndex != 0u) return;
    uint list = seen == 3u ? kDeferredTilesMixed : seen == 2u ? kDeferredTilesSurface : kDeferredTilesSky;
    uint slot = atomicAdd(heads[list - 1u].groupsX, 1u);
    if (slot == 0u) { // the list's first tile: the dispatch gets its other two sizes
        heads[list - 1u].groupsY = 1u;
        heads[list - 1u].groupsZ = 1u;
    }
    tiles[(list - 1u) * params.tileCapacity + slot] = gl_WorkGroupID.x | (gl_WorkGroupID.y << 16u);
}
