// BVH traversal: closest hit (bvhClosestHit) and any hit for shadow rays (bvhAnyHit) over
// the layout in shared/bvh.h. Before including, define PENUMBRA_BVH_BINDING: the first of
// kBvhBindingCount consecutive uniform-texel-buffer bindings in set 0 (R32G32B32A32_UINT
// views), which this file declares:
//   + kBvhBindNodes      bvhNodeTexels:     BvhNodeGpu, kBvhNodeTexels texels each
//   + kBvhBindTriangles  bvhTriangleTexels: BvhTriangleGpu, kBvhTriangleTexels texels each
// One 4-wide node read per visit, nearest child first; the others (inner nodes or leaves)
// are pushed farthest first. Entries carry no entry distance and are not culled on pop: on
// lavapipe, storing the distances and looping over culled entries cost more than the node
// visits the culling saved (a popped node beyond tBest enters no child: its far distances are
// clamped to tBest).
// PENUMBRA_BVH_STACK_SIZE (default kBvhStackSize) exists so a test can shrink the stack
// and see overflows reported; with the default the builder's depth bound rules them out.
// With PENUMBRA_BVH_COUNT_VISITS defined, every node read adds 1 to the invocation's
// bvhNodeVisits (the path tracer's counters).
#ifndef PENUMBRA_LIB_BVH_GLSL
#define PENUMBRA_LIB_BVH_GLSL

#include "shared/bvh.h"
#include "shared/ray_triangle.h"

#ifndef PENUMBRA_BVH_BINDING
#error "define PENUMBRA_BVH_BINDING (first of kBvhBindingCount storage-buffer bindings) before lib/bvh.glsl"
#endif
#ifndef PENUMBRA_BVH_STACK_SIZE
#define PENUMBRA_BVH_STACK_SIZE kBvhStackSize
#endif

layout(set = 0, binding = PENUMBRA_BVH_BINDING + kBvhBindNodes) uniform usamplerBuffer bvhNodeTexels;
layout(set = 0, binding = PENUMBRA_BVH_BINDING + kBvhBindTriangles) uniform usamplerBuffer bvhTriangleTexels;

#ifdef PENUMBRA_BVH_COUNT_VISITS
uint bvhNodeVisits = 0u;
#endif

BvhNodeGpu bvhLoadNode(uint index) {
#ifdef PENUMBRA_BVH_COUNT_VISITS
    ++bvhNodeVisits;
#endif
    int base = int(index * kBvhNodeTexels);
    uvec4 t0 = texelFetch(bvhNodeTexels, base);
    return BvhNodeGpu(uintBitsToFloat(t0.xyz), t0.w, texelFetch(bvhNodeTexels, base + 1),
                      texelFetch(bvhNodeTexels, base + 2), texelFetch(bvhNodeTexels, base + 3));
}

// Texel `k` (0, 1, 2) of triangle `index`: corner k in xyz; texel 0's w is the triangle id.
uvec4 bvhTriangleTexel(uint index, uint k) {
    return texelFetch(bvhTriangleTexels, int(index * kBvhTriangleTexels + k));
}

const float kBvhInfinity = 3.4e38;
// Direction components smaller than this are replaced by it (with their sign) for the box
// test, so 1 / d stays finite and (lo - o) * (1 / d) is never 0 * inf = NaN.
const float kBvhTinyDirection = 1e-30;
// A box's far distance is stretched by 2^-18 of itself: more than the 1 + 2 gamma(3) that
// bounds the slab test's own rounding (Ize 2013, "Robust BVH Ray Traversal"), and enough
// to cover the watertight test's error for distant vertices (see accel/bvh_flatten.h).
const float kBvhFarSlack = 1.0 + 1.0 / 262144.0;

// min and max that are one instruction each on x86. GLSL's min and max must return the
// operand that is not NaN, which lavapipe spells as compare, min and masked move; the slab
// test's values are never NaN (invDir is finite, see kBvhTinyDirection), so a plain
// comparison gives the same results.
vec4 bvhMin(vec4 a, vec4 b) {
    return mix(b, a, lessThan(a, b));
}
vec4 bvhMax(vec4 a, vec4 b) {
    return mix(b, a, greaterThan(a, b));
}

bool bvhIsLeaf(uint link) {
    return (link & kBvhLeafBit) != 0u;
}

// The state of one trace. `index` is the hit's position in traversal order.
struct BvhTraceState {
    vec3 origin;
    RayShear shear;
    float tMin;
    float tBest;
    uint index;
    vec2 barycentrics;
};

// Tests the triangles of leaf `a`, then those of leaf `b` (kBvhNoHit: none), in one loop;
// true when one of them is hit (and shortens tBest).
bool bvhIntersectLeaves(uint a, uint b, inout BvhTraceState s) {
    uint i = a & kBvhFirstMask;
    uint end = i + ((a >> kBvhCountShift) & 7u);
    bool found = false;
    do { // a leaf holds at least one triangle
        vec3 v0 = uintBitsToFloat(bvhTriangleTexel(i, 0u).xyz);
        vec3 v1 = uintBitsToFloat(bvhTriangleTexel(i, 1u).xyz);
        vec3 v2 = uintBitsToFloat(bvhTriangleTexel(i, 2u).xyz);
        TriangleHit h = intersectTriangle(s.origin, s.shear, v0, v1, v2, s.tMin, s.tBest);
        if (h.hit != 0u) {
            s.tBest = h.t;
            s.index = i;
            s.barycentrics = h.barycentrics;
            found = true;
        }
        ++i;
        if (i == end && b != kBvhNoHit) {
            i = b & kBvhFirstMask;
            end = i + ((b >> kBvhCountShift) & 7u);
            b = kBvhNoHit;
        }
    } while (i < end);
    return found;
}

// Pops the top entry, or kBvhNoHit from an empty stack. A macro so the stack array is not
// copied in and out of a function; straight-line code, not a loop (lavapipe runs a loop's
// body once more than its lanes need).
#define PENUMBRA_BVH_POP(link)                                                                                         \
    {                                                                                                                  \
        link = sp > 0u ? stack[max(sp, 1u) - 1u] : kBvhNoHit;                                                          \
        sp = max(sp, 1u) - 1u;                                                                                         \
    }

// Closest hit, or (anyHit) the first hit found. Call with a constant anyHit: the
// compiler then removes the other variant's code. "While-while" (Aila, Laine 2009): the
// inner loop walks inner nodes, putting off the first two leaves this ray reaches, so the
// 8 SIMD lanes of lavapipe test their leaves together instead of each lane's leaf stalling
// the others. Leaves are still tested in the order the walk reaches them; a put-off leaf
// only lets the walk go on with an older (larger) tBest, so it may read nodes and test
// leaves that a nearer hit would have ruled out, never fewer.
BvhHitGpu bvhTrace(BvhRayGpu ray, bool anyHit) {
    BvhTraceState s = BvhTraceState(ray.origin, rayShear(ray.direction), ray.tMin, ray.tMax, kBvhNoHit, vec2(0.0));
    vec3 d = ray.direction;
    vec3 safe = mix(d, mix(vec3(kBvhTinyDirection), vec3(-kBvhTinyDirection), lessThan(d, vec3(0.0))),
                    lessThan(abs(d), vec3(kBvhTinyDirection)));
    vec3 invDir = 1.0 / safe;
    bool negX = invDir.x < 0.0, negY = invDir.y < 0.0, negZ = invDir.z < 0.0; // the near plane is hi
    uint flags = 0u;
    // Children waiting. Each visit pushes at most three, and a node at level k is visited with
    // at most 3k entries below it: never more than kBvhStackSize.
    uint stack[PENUMBRA_BVH_STACK_SIZE + 2];
    uint sp = 0u;
    uint link = 0u; // the root: an inner node
    // Loops test at the end (do-while): lavapipe runs a loop until no lane is left in it, so a
    // test at the start costs one more pass over the body, with every lane masked off.
    do {
        // Up to two leaves reached are put off while the walk goes on, and tested together
        // when every lane has put off two (or is done): the lanes then test leaves side by
        // side instead of each lane's leaf stopping the others' node visits (Aila, Laine
        // 2009, "speculative traversal", here without a vote across lanes).
        uint leafA = kBvhNoHit, leafB = kBvhNoHit;
        bool walking;
        do {
            if (link != kBvhNoHit && bvhIsLeaf(link) && leafB == kBvhNoHit) {
                if (leafA == kBvhNoHit)
                    leafA = link;
                else
                    leafB = link;
                PENUMBRA_BVH_POP(link)
            }
            if (link != kBvhNoHit && !bvhIsLeaf(link)) {
                BvhNodeGpu n = bvhLoadNode(link);
                // The four slab tests side by side (component k: child k), each axis's near and far
                // plane picked by the direction's sign (negX...): the same values as min and max of
                // the two, since a child's lo <= hi and rounding keeps their order.
                float cx = bvhCellSize(n.exponents, 0u), cy = bvhCellSize(n.exponents, 1u);
                float cz = bvhCellSize(n.exponents, 2u);
                uint nearXq = negX ? n.planesA.w : n.planesA.x, farXq = negX ? n.planesA.x : n.planesA.w;
                uint nearYq = negY ? n.planesB.x : n.planesA.y, farYq = negY ? n.planesA.y : n.planesB.x;
                uint nearZq = negZ ? n.planesB.y : n.planesA.z, farZq = negZ ? n.planesA.z : n.planesB.y;
                vec4 nearX = (bvhDequantize(nearXq, n.origin.x, cx) - s.origin.x) * invDir.x;
                vec4 farX = (bvhDequantize(farXq, n.origin.x, cx) - s.origin.x) * invDir.x;
                vec4 nearY = (bvhDequantize(nearYq, n.origin.y, cy) - s.origin.y) * invDir.y;
                vec4 farY = (bvhDequantize(farYq, n.origin.y, cy) - s.origin.y) * invDir.y;
                vec4 nearZ = (bvhDequantize(nearZq, n.origin.z, cz) - s.origin.z) * invDir.z;
                vec4 farZ = (bvhDequantize(farZq, n.origin.z, cz) - s.origin.z) * invDir.z;
                vec4 tNear = bvhMax(bvhMax(nearX, nearY), bvhMax(nearZ, vec4(s.tMin)));
                vec4 tFar = bvhMin(bvhMin(farX, farY), farZ);
                vec4 slack = mix(vec4(1.0 / kBvhFarSlack), vec4(kBvhFarSlack), greaterThanEqual(tFar, vec4(0.0)));
                tFar = bvhMin(tFar * slack, vec4(s.tBest));
                uvec4 real = uvec4(notEqual(n.child, uvec4(kBvhEmptyChild)));
                bvec4 enter = bvec4(uvec4(lessThanEqual(tNear, tFar)) & real);
                vec4 t = mix(vec4(kBvhInfinity), tNear, enter);
                uvec4 c = n.child;
                // Sort the four by entry distance (a miss, kBvhInfinity, sorts last): 5 exchanges.
#define PENUMBRA_BVH_SORT(i, j)                                                                                        \
    if (t[j] < t[i]) {                                                                                                 \
        float tt = t[i];                                                                                               \
        t[i] = t[j];                                                                                                   \
        t[j] = tt;                                                                                                     \
        uint cc = c[i];                                                                                                \
        c[i] = c[j];                                                                                                   \
        c[j] = cc;                                                                                                     \
    }
                PENUMBRA_BVH_SORT(0, 1)
                PENUMBRA_BVH_SORT(2, 3)
                PENUMBRA_BVH_SORT(0, 2)
                PENUMBRA_BVH_SORT(1, 3)
                PENUMBRA_BVH_SORT(1, 2)
#undef PENUMBRA_BVH_SORT
                // Children 1..3 that are entered wait on the stack, farthest deepest, so the nearest
                // is popped first. All three slots are written without branching (lavapipe stores
                // per lane either way); sp then moves past the entered ones only.
                uint waiting = uint(t[1] < kBvhInfinity) + uint(t[2] < kBvhInfinity) + uint(t[3] < kBvhInfinity);
                if (sp + waiting > PENUMBRA_BVH_STACK_SIZE) {
                    flags |= kBvhFlagStackOverflow; // not reachable with the builder's depth bound
                    waiting = PENUMBRA_BVH_STACK_SIZE - sp;
                }
                stack[sp] = waiting == 3u ? c[3] : (waiting == 2u ? c[2] : c[1]);
                stack[sp + 1u] = waiting == 3u ? c[2] : c[1];
                stack[sp + 2u] = c[1];
                sp += waiting;
                link = t[0] < kBvhInfinity ? c[0] : kBvhNoHit;
                if (link == kBvhNoHit) PENUMBRA_BVH_POP(link)
            }
            walking = link != kBvhNoHit && (!bvhIsLeaf(link) || leafB == kBvhNoHit);
        } while (walking);
        if (leafA == kBvhNoHit) break; // then link is kBvhNoHit: the walk is over
        if (bvhIntersectLeaves(leafA, leafB, s) && anyHit) break;
    } while (link != kBvhNoHit);
    uint triangle = s.index == kBvhNoHit ? kBvhNoHit : bvhTriangleTexel(s.index, 0u).w;
    return BvhHitGpu(triangle, s.index == kBvhNoHit ? ray.tMax : s.tBest, s.barycentrics, flags);
}

// The nearest hit in (tMin, tMax); triangle is kBvhNoHit for a miss.
BvhHitGpu bvhClosestHit(BvhRayGpu ray) {
    return bvhTrace(ray, false);
}

// Whether anything is hit in (tMin, tMax): shadow rays. Stops at the first hit found, so
// the returned triangle and t are some hit, not the nearest.
BvhHitGpu bvhAnyHit(BvhRayGpu ray) {
    return bvhTrace(ray, true);
}

#endif
