// Deferred tile classification: each 8x8 tile of the G-buffer (one thread) goes into one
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

// One thread per tile, a row of kClassifyTilesPerGroup tiles per workgroup: each thread reads
// its tile's 64 pixels itself, so nothing is shared and no barrier is needed (on lavapipe a
// workgroup barrier and a shared atomic per pixel cost more than the loads; measured with
// callgrind, docs/techniques.md 5.12).
layout(local_size_x = kClassifyTilesPerGroup) in;
layout(set = 0, binding = kBindClassifySurface, rgba32ui) uniform readonly uimage2D surfaceImage;
layout(scalar, set = 0, binding = kBindClassifyHeads) buffer Heads { DeferredTileListGpu heads[kDeferredTileLists]; };
layout(scalar, set = 0, binding = kBindClassifyTiles) writeonly buffer Tiles { uint tiles[]; };
layout(scalar, push_constant) uniform Push { DeferredClassifyParams params; };

void main() {
    uvec2 tile = uvec2(gl_GlobalInvocationID.x, gl_WorkGroupID.y);
    if (tile.x >= deferredTileGrid(params.size).x) return;
    uvec2 origin = tile * kDeferredTile;
    uvec2 end = min(origin + kDeferredTile, params.size); // a partial tile at the right and bottom edges
    uint seen = 0u; // bit 0: a pixel without a hit; bit 1: a pixel with one
    for (uint y = origin.y; y < end.y; ++y)
        for (uint x = origin.x; x < end.x; ++x)
            seen |= imageLoad(surfaceImage, ivec2(x, y)).w == kGBufferNoHit ? 1u : 2u;
    uint list = seen == 3u ? kDeferredTilesMixed : seen == 2u ? kDeferredTilesSurface : kDeferredTilesSky;
    uint slot = atomicAdd(heads[list - 1u].groupsX, 1u);
    if (slot == 0u) { // the list's first tile: the dispatch gets its other two sizes
        heads[list - 1u].groupsY = 1u;
        heads[list - 1u].groupsZ = 1u;
    }
    tiles[(list - 1u) * params.tileCapacity + slot] = tile.x | (tile.y << 16u);
}
