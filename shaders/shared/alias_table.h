// Walker's alias method (with Vose's construction, engine/src/precompute/alias_table.h): a
// discrete distribution over n items sampled in O(1) with one random number, no search. The
// environment's texels and the emissive triangles are both chosen this way. The functions
// are pure: each side fetches the entry itself (the CPU from an array, a shader from a
// buffer) between aliasSlot and aliasPick.
#ifndef PENUMBRA_SHARED_ALIAS_TABLE_H
#define PENUMBRA_SHARED_ALIAS_TABLE_H
#include "shared/compat.h"

// (No `const` on locals: in GLSL that means a compile-time constant.)
PENUMBRA_GPU_BEGIN

// One item's entry. 16 bytes (one R32G32B32A32 texel).
struct AliasEntry {
    float threshold; // keep this item when the slot's fraction is below it, else take `alias`
    uint alias;      // the item that fills the rest of this slot
    float pdf;       // this item's probability
    uint pad0;
};
PENUMBRA_GPU_SIZE(AliasEntry, 16);

// The slot u0 in [0, 1) falls in, of `count`, and the fraction within it (reused for the
// threshold test, so one random number chooses the item).
PENUMBRA_FN uint aliasSlot(float u0, uint count, PENUMBRA_OUT(float) fraction) {
    float scaled = u0 * float(count);
    float slot = min(floor(scaled), float(count) - 1.0f);
    fraction = min(scaled - slot, 1.0f);
    return uint(slot);
}

// The item the slot's entry picks for that fraction.
PENUMBRA_FN uint aliasPick(uint slot, AliasEntry e, float fraction) {
    return fraction < e.threshold ? slot : e.alias;
}

PENUMBRA_GPU_END
#endif
