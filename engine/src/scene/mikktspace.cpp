// MikkTSpace for triangle lists, written from mikktspace.c's rules (Morten S. Mikkelsen,
// 2011; Blender's copy, and the mikktspace crate's port of it): every test and every
// floating-point step that decides a result is the original's, in the original's order, so
// that results match it bit for bit (tests/unit/tangents_test.cpp checks against the crate).
// The data structures are ours (hashed welding, edges bucketed by vertex, explicit stacks,
// a direction grid for vertices with many triangles), so that millions of triangles take
// linear time where the original has loops quadratic in the triangles or in a vertex's
// triangles. Only for hostile input (NaN, or a vertex with millions of triangles in opposed
// directions) may results differ, and then only in ways the original gives NaN or rounds.
//
// The steps: weld corners that agree in position, normal and uv; drop triangles with two
// corners at one position; per triangle, the unnormalised tangent and bitangent from the UV
// gradient and the orientation from the sign of the UV area; pair triangles across shared
// edges; grow groups of triangles around each vertex (connected, same orientation); within
// a group, average the tangents (weighted by the corner angle) of the triangles whose
// directions are not opposite; finally degenerate triangles copy a neighbouring corner.
#include "scene/mikktspace.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace penumbra::mikktspace {

namespace {

constexpr uint32_t kNone = UINT32_MAX;
// cos(180 degrees) as mikktspace.c computes it in float: -1 exactly. Two triangles of one
// group are averaged unless their tangents or bitangents have a cosine of -1 or below.
constexpr float kThresholdCos = -1.0f;
constexpr uint8_t kOrientPreserving = 1; // the UV mapping keeps orientation (UV area > 0)
constexpr uint8_t kGroupWithAny = 2;     // no usable UV gradient: joins any group that reaches it

struct Input {
    std::span<const glm::vec3> positions, normals;
    std::span<const glm::vec2> uvs;
    std::span<const uint32_t> indices;
};

// mikktspace.c's NotZero: larger in magnitude than the smallest normal float.
bool notZero(float x) {
    return std::abs(x) > std::numeric_limits<float>::min();
}
bool notZero(const glm::vec3& v) {
    return notZero(v.x) || notZero(v.y) || notZero(v.z);
}
// mikktspace.c's Normalize, operation for operation.
glm::vec3 normalized(const glm::vec3& v) {
    return (1.0f / glm::length(v)) * v;
}
// v without its part along the unit normal n, made unit length where it has a length.
glm::vec3 inPlane(const glm::vec3& v, const glm::vec3& n) {
    const glm::vec3 p = v - glm::dot(n, v) * n;
    return notZero(p) ? normalized(p) : p;
}
bool equal(const glm::vec3& a, const glm::vec3& b) { // float ==: -0 equals 0, NaN nothing
    return a.x == b.x && a.y == b.y && a.z == b.z;
}
uint32_t floatKey(float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    return f == 0.0f ? 0u : bits;
}

// Welding (GenerateSharedVerticesIndexList): vertices equal in position, normal and uv (by
// float ==, so -0 matches 0 and NaN matches nothing) are one. Returns each vertex's
// representative, the first vertex of its class; every later step reads through it.
std::vector<uint32_t> weld(const Input& in) {
    const size_t n = in.positions.size();
    size_t size = 16;
    while (size < 2 * n)
        size *= 2;
    std::vector<uint32_t> table(size, kNone), rep(n);
    const auto same = [&](size_t a, size_t b) {
        return equal(in.positions[a], in.positions[b]) && equal(in.normals[a], in.normals[b]) &&
               in.uvs[a].x == in.uvs[b].x && in.uvs[a].y == in.uvs[b].y;
    };
    for (size_t v = 0; v < n; ++v) {
        const glm::vec3 &p = in.positions[v], &nr = in.normals[v];
        const std::array<float, 8> f{p.x, p.y, p.z, nr.x, nr.y, nr.z, in.uvs[v].x, in.uvs[v].y};
        rep[v] = uint32_t(v);
        uint64_t h = 0xcbf29ce484222325ull; // FNV-1a over the words, then a final mix
        bool nan = false;
        for (float x : f) {
            nan |= x != x;
            h = (h ^ floatKey(x)) * 0x100000001b3ull;
        }
        if (nan) continue; // equal to nothing
        h ^= h >> 29;
        for (size_t slot = size_t(h) & (size - 1);; slot = (slot + 1) & (size - 1)) {
            if (table[slot] == kNone) {
                table[slot] = uint32_t(v);
                break;
            }
            if (same(table[slot], v)) {
                rep[v] = table[slot];
                break;
            }
        }
    }
    return rep;
}

// The non-degenerate triangles, in input order, and what the later steps learn about them.
struct Triangles {
    std::vector<uint32_t> source;   // the input triangle
    std::vector<uint32_t> vertex;   // 3 per triangle: each corner's welded vertex
    std::vector<glm::vec3> os, ot;  // unit tangent (along +u) and bitangent (+v), or zero
    std::vector<uint8_t> flags;     // kOrientPreserving, kGroupWithAny
    std::vector<uint32_t> neighbor; // 3 per triangle: across edge k (corner k to k+1), or kNone
    std::vector<uint32_t> group;    // 3 per triangle: the group holding corner k, or kNone
};

// Per triangle (InitTriInfo): solving [p1-p0 p2-p0] = [os ot] [uv1-uv0 uv2-uv0] gives os
// and ot, each times twice the signed UV area; its sign is the orientation. Triangles with
// no UV area or a zero-length os or ot get kGroupWithAny. A triangle with two corners at
// one position is degenerate and left out (DegenPrologue moves those to the end without
// reordering the others).
Triangles classify(const Input& in, const std::vector<uint32_t>& rep) {
    Triangles tris;
    const size_t count = in.indices.size() / 3;
    tris.source.reserve(count);
    tris.vertex.reserve(3 * count);
    tris.os.reserve(count);
    tris.ot.reserve(count);
    tris.flags.reserve(count);
    for (size_t f = 0; f < count; ++f) {
        const uint32_t v0 = rep[in.indices[3 * f]], v1 = rep[in.indices[3 * f + 1]], v2 = rep[in.indices[3 * f + 2]];
        const glm::vec3 &p0 = in.positions[v0], &p1 = in.positions[v1], &p2 = in.positions[v2];
        if (equal(p0, p1) || equal(p0, p2) || equal(p1, p2)) continue;
        const glm::vec2 t21 = in.uvs[v1] - in.uvs[v0], t31 = in.uvs[v2] - in.uvs[v0];
        const glm::vec3 d1 = p1 - p0, d2 = p2 - p0;
        const float area = t21.x * t31.y - t21.y * t31.x; // twice the signed UV area
        const glm::vec3 os = t31.y * d1 - t21.y * d2, ot = -t31.x * d1 + t21.x * d2;
        uint8_t flags = area > 0.0f ? kOrientPreserving : 0;
        glm::vec3 unitOs(0.0f), unitOt(0.0f);
        bool usable = false;
        if (notZero(area)) {
            const float absArea = std::abs(area), lenOs = glm::length(os), lenOt = glm::length(ot);
            const float sign = (flags & kOrientPreserving) ? 1.0f : -1.0f;
            if (notZero(lenOs)) unitOs = (sign / lenOs) * os;
            if (notZero(lenOt)) unitOt = (sign / lenOt) * ot;
            usable = notZero(lenOs / absArea) && notZero(lenOt / absArea);
        }
        tris.source.push_back(uint32_t(f));
        tris.vertex.insert(tris.vertex.end(), {v0, v1, v2});
        tris.os.push_back(unitOs);
        tris.ot.push_back(unitOt);
        tris.flags.push_back(uint8_t(flags | (usable ? 0 : kGroupWithAny)));
    }
    return tris;
}

uint32_t next(uint32_t corner) {
    return corner % 3 == 2 ? corner - 2 : corner + 1;
}
uint32_t prev(uint32_t corner) {
    return corner % 3 == 0 ? corner + 2 : corner - 1;
}

// Pairs the corners (edge starts) of one shared edge, in triangle order: `queue` holds the
// unpaired ones, all walking the edge the same way.
void pairEdge(Triangles& tris, const uint64_t* first, const uint64_t* last, std::vector<uint32_t>& queue) {
    const auto up = [&](uint32_t c) { return tris.vertex[c] < tris.vertex[next(c)]; };
    queue.clear();
    size_t head = 0;
    for (const uint64_t* e = first; e != last; ++e) {
        const uint32_t c = uint32_t(*e);
        if (head < queue.size() && up(c) != up(queue[head])) {
            tris.neighbor[queue[head]] = c / 3;
            tris.neighbor[c] = queue[head++] / 3;
        } else {
            queue.push_back(c);
        }
    }
}

// Neighbours (BuildNeighborsFast): triangles that walk a shared edge in opposite directions.
// Where more than two share an edge, mikktspace.c pairs them in triangle order, each with
// the first later unpaired one of the opposite direction; a first-in-first-out queue per
// edge gives the same pairs. Edges are bucketed by their lower vertex (counting sort).
void findNeighbors(Triangles& tris, size_t vertexCount) {
    const size_t corners = tris.vertex.size();
    tris.neighbor.assign(corners, kNone);
    const auto lo = [&](uint32_t c) { return std::min(tris.vertex[c], tris.vertex[next(c)]); };
    const auto hi = [&](uint32_t c) { return uint64_t(std::max(tris.vertex[c], tris.vertex[next(c)])); };
    std::vector<uint32_t> start(vertexCount + 1, 0);
    for (uint32_t c = 0; c < corners; ++c)
        ++start[lo(c) + 1];
    for (size_t v = 0; v < vertexCount; ++v)
        start[v + 1] += start[v];
    // Each bucket sorted by (higher vertex, corner): the corners of one edge in triangle order.
    std::vector<uint64_t> edges(corners);
    std::vector<uint32_t> fill(start.begin(), start.end() - 1), queue;
    for (uint32_t c = 0; c < corners; ++c)
        edges[fill[lo(c)]++] = hi(c) << 32 | c;
    for (size_t v = 0; v < vertexCount; ++v) {
        uint64_t *first = edges.data() + start[v], *last = edges.data() + start[v + 1];
        std::sort(first, last);
        for (uint64_t* run = first; run != last;) {
            uint64_t* end = run;
            while (end != last && *end >> 32 == *run >> 32)
                ++end;
            pairEdge(tris, run, end, queue);
            run = end;
        }
    }
}

struct Group {
    uint32_t vertex = 0; // the welded vertex every corner of the group is at
    uint32_t first = 0;  // its triangles: faces[first, first + count), in the order they joined
    uint32_t count = 0;
    bool orientPreserving = false;
};

struct Groups {
    std::vector<Group> groups;
    std::vector<uint32_t> faces;
};

uint32_t cornerAt(const Triangles& tris, uint32_t t, uint32_t vertex) {
    return tris.vertex[3 * t] == vertex ? 3 * t : tris.vertex[3 * t + 1] == vertex ? 3 * t + 1 : 3 * t + 2;
}

// Grows group g from its first triangle across the two edges at its vertex (AssignRecur, with
// an explicit stack that visits in the recursion's order). A triangle joins if its corner
// there is free and its orientation matches; a kGroupWithAny triangle with no corner in any
// group yet takes the group's orientation.
void grow(Triangles& tris, Groups& out, uint32_t g, uint32_t firstCorner, std::vector<uint32_t>& stack) {
    const Group group = out.groups[g];
    const auto push = [&](uint32_t corner) {
        if (tris.neighbor[prev(corner)] != kNone) stack.push_back(tris.neighbor[prev(corner)]);
        if (tris.neighbor[corner] != kNone) stack.push_back(tris.neighbor[corner]); // visited first
    };
    push(firstCorner);
    while (!stack.empty()) {
        const uint32_t t = stack.back(), c = cornerAt(tris, t, group.vertex);
        stack.pop_back();
        if (tris.group[c] != kNone) continue; // this group's already, or another's
        uint8_t& flags = tris.flags[t];
        if ((flags & kGroupWithAny) && tris.group[3 * t] == kNone && tris.group[3 * t + 1] == kNone &&
            tris.group[3 * t + 2] == kNone)
            flags = uint8_t((flags & ~kOrientPreserving) | (group.orientPreserving ? kOrientPreserving : 0));
        if (bool(flags & kOrientPreserving) != group.orientPreserving) continue;
        tris.group[c] = g;
        out.faces.push_back(t);
        push(c);
    }
}

// Groups (Build4RuleGroups): every corner of a triangle with a UV gradient starts a group
// unless an earlier group took it.
Groups buildGroups(Triangles& tris) {
    Groups out;
    tris.group.assign(tris.vertex.size(), kNone);
    out.faces.reserve(tris.vertex.size()); // each corner joins at most one group
    std::vector<uint32_t> stack;
    for (uint32_t c = 0; c < tris.vertex.size(); ++c) {
        if ((tris.flags[c / 3] & kGroupWithAny) || tris.group[c] != kNone) continue;
        const uint32_t g = uint32_t(out.groups.size());
        out.groups.push_back(
            {tris.vertex[c], uint32_t(out.faces.size()), 0, bool(tris.flags[c / 3] & kOrientPreserving)});
        tris.group[c] = g;
        out.faces.push_back(c / 3);
        grow(tris, out, g, c, stack);
        out.groups[g].count = uint32_t(out.faces.size() - out.groups[g].first);
    }
    return out;
}

// One triangle of a group, as the averaging sees it.
struct GroupFace {
    uint32_t triangle; // index into Triangles
    uint32_t corner;   // the corner at the group's vertex (index into Triangles::vertex)
    glm::vec3 os, ot;  // the triangle's directions in the plane of the group's normal
    float angle;       // the corner's angle in that plane, radians
    bool any;          // kGroupWithAny: averaged with every face, adds nothing
};

// Two faces of a group stay apart unless both their tangents and their bitangents have a
// cosine above the threshold (so NaN keeps them apart too).
bool opposed(const GroupFace& a, const GroupFace& b) {
    return !(glm::dot(a.os, b.os) > kThresholdCos && glm::dot(a.ot, b.ot) > kThresholdCos);
}

glm::vec3 unitOrAsIs(const glm::vec3& v) {
    return notZero(v) ? normalized(v) : v;
}

// The subgroup's tangent (EvalTspace): its faces' directions weighted by their corner
// angles, summed in triangle order; kGroupWithAny faces add nothing.
glm::vec3 subgroupTangent(const std::vector<GroupFace>& faces, uint64_t members) {
    glm::vec3 sum(0.0f);
    for (size_t j = 0; j < faces.size(); ++j)
        if ((members >> j & 1) && !faces[j].any) sum = sum + faces[j].angle * faces[j].os;
    return unitOrAsIs(sum);
}

// Up to 64 faces, exactly as mikktspace.c: face i averages the faces not opposed to it (its
// subgroup, as a bit mask); kGroupWithAny faces are opposed to none. Usually nothing is
// opposed and the group is one subgroup.
void averageFew(const std::vector<GroupFace>& faces, std::vector<glm::vec3>& result) {
    const size_t k = faces.size();
    const uint64_t all = k == 64 ? ~0ull : (1ull << k) - 1;
    std::array<uint64_t, 64> members;
    std::fill_n(members.begin(), k, all);
    bool split = false;
    for (size_t i = 0; i < k; ++i)
        for (size_t j = i + 1; j < k; ++j)
            if (!faces[i].any && !faces[j].any && opposed(faces[i], faces[j])) {
                members[i] &= ~(1ull << j);
                members[j] &= ~(1ull << i);
                split = true;
            }
    if (!split) {
        std::fill(result.begin(), result.end(), subgroupTangent(faces, all));
        return;
    }
    std::vector<std::pair<uint64_t, glm::vec3>> done; // the distinct subgroups so far
    for (size_t i = 0; i < k; ++i) {
        auto it = std::find_if(done.begin(), done.end(), [&](const auto& d) { return d.first == members[i]; });
        if (it == done.end()) it = done.insert(done.end(), {members[i], subgroupTangent(faces, members[i])});
        result[i] = it->second;
    }
}

// Directions whose cosine with a unit vector v can be -1 or below lie within about 1e-3 of
// -v: the 27 cells of 1/64 around -v hold them all.
uint32_t cellOf(const glm::vec3& v, int dx, int dy, int dz) {
    const auto q = [](float x, int d) { return uint32_t(int(std::floor(x * 64.0f)) + d + 128); };
    return q(v.x, dx) << 16 | q(v.y, dy) << 8 | q(v.z, dz);
}
bool isUnit(const glm::vec3& v) {
    return std::abs(glm::dot(v, v) - 1.0f) < 1e-5f; // then |a + b| < 5e-3 wherever a.b <= -1
}
bool isFinite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The opposed pairs among classes of faces (a face of each class in reps), each once, or
// none once more than `budget` direction tests were needed. Unit directions are found
// through sorted (cell, class) grids; other directions with a length are tested against
// every class; zero directions oppose nothing; NaN ones are left to the caller.
std::vector<std::pair<uint32_t, uint32_t>> opposedClasses(const std::vector<GroupFace>& faces,
                                                          const std::vector<uint32_t>& reps, size_t budget) {
    using Cells = std::vector<std::pair<uint32_t, uint32_t>>;
    Cells gridOs, gridOt, pairs;
    std::vector<uint32_t> finite, irregular;
    for (uint32_t c = 0; c < reps.size(); ++c) {
        const GroupFace& f = faces[reps[c]];
        if (!isFinite(f.os) || !isFinite(f.ot)) continue;
        finite.push_back(c);
        if (isUnit(f.os)) gridOs.push_back({cellOf(f.os, 0, 0, 0), c});
        if (isUnit(f.ot)) gridOt.push_back({cellOf(f.ot, 0, 0, 0), c});
        if ((!isUnit(f.os) && notZero(f.os)) || (!isUnit(f.ot) && notZero(f.ot))) irregular.push_back(c);
    }
    std::sort(gridOs.begin(), gridOs.end());
    std::sort(gridOt.begin(), gridOt.end());
    size_t tests = 0;
    const auto test = [&](uint32_t a, uint32_t b) {
        ++tests;
        if (a != b && opposed(faces[reps[a]], faces[reps[b]])) pairs.push_back(std::minmax(a, b));
    };
    const auto near = [&](const Cells& grid, uint32_t c, const glm::vec3& v) {
        for (int d = 0; d < 27; ++d) {
            const uint32_t cell = cellOf(-v, d % 3 - 1, d / 3 % 3 - 1, d / 9 - 1);
            auto it = std::lower_bound(grid.begin(), grid.end(), std::pair<uint32_t, uint32_t>(cell, 0));
            for (; it != grid.end() && it->first == cell; ++it)
                test(c, it->second);
        }
    };
    for (uint32_t c : finite) {
        const GroupFace& f = faces[reps[c]];
        if (isUnit(f.os)) near(gridOs, c, f.os);
        if (isUnit(f.ot)) near(gridOt, c, f.ot);
        if (tests > budget) return {};
    }
    for (uint32_t c : irregular)
        for (uint32_t d : finite) {
            test(c, d);
            if (tests > budget) return {};
        }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
}

// Classes of faces with bit-identical directions (which average alike): classOf per face,
// and a face of each class.
void directionClasses(const std::vector<GroupFace>& faces, std::vector<uint32_t>& classOf,
                      std::vector<uint32_t>& reps) {
    const auto bits = [&](size_t i) {
        std::array<uint32_t, 6> b;
        std::memcpy(b.data(), &faces[i].os, 12);
        std::memcpy(b.data() + 3, &faces[i].ot, 12);
        return b;
    };
    std::vector<uint32_t> order(faces.size());
    for (uint32_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return bits(a) < bits(b); });
    classOf.resize(faces.size());
    reps.clear();
    for (size_t i = 0; i < order.size(); ++i) {
        if (i == 0 || bits(order[i]) != bits(order[i - 1])) reps.push_back(order[i]);
        classOf[order[i]] = uint32_t(reps.size() - 1);
    }
}

// The sums the faces of each class average: every counted face's term but those of the
// classes opposed to it. Exact (in triangle order, as mikktspace.c) unless that costs more
// than kExactWork face visits; then the total minus the opposed classes' sums, in double.
std::vector<glm::vec3> classSums(const std::vector<GroupFace>& faces, const std::vector<bool>& counted,
                                 const std::vector<uint32_t>& classOf,
                                 const std::vector<std::vector<uint32_t>>& opposite, const glm::vec3& total) {
    constexpr size_t kExactWork = size_t(1) << 16;
    const size_t k = faces.size(), classes = opposite.size();
    std::vector<glm::vec3> sum(classes, total);
    size_t opposedClasses = 0;
    for (const auto& list : opposite)
        opposedClasses += !list.empty();
    if (opposedClasses * k <= kExactWork) {
        std::vector<bool> skip(classes, false);
        for (uint32_t c = 0; c < classes; ++c) {
            if (opposite[c].empty()) continue;
            for (uint32_t d : opposite[c])
                skip[d] = true;
            sum[c] = glm::vec3(0.0f);
            for (size_t i = 0; i < k; ++i)
                if (counted[i] && !skip[classOf[i]]) sum[c] = sum[c] + faces[i].angle * faces[i].os;
            for (uint32_t d : opposite[c])
                skip[d] = false;
        }
        return sum;
    }
    std::vector<glm::dvec3> classTotal(classes, glm::dvec3(0.0));
    glm::dvec3 all(0.0);
    for (size_t i = 0; i < k; ++i)
        if (counted[i]) {
            classTotal[classOf[i]] += double(faces[i].angle) * glm::dvec3(faces[i].os);
            all += double(faces[i].angle) * glm::dvec3(faces[i].os);
        }
    for (uint32_t c = 0; c < classes; ++c) {
        if (opposite[c].empty()) continue;
        glm::dvec3 s = all;
        for (uint32_t d : opposite[c])
            s -= classTotal[d];
        sum[c] = glm::vec3(s);
    }
    return sum;
}

// Many faces (a high-valence vertex): faces with bit-identical directions form classes, and
// opposed classes are found through a grid of directions instead of by all pairs; a face
// averages every face but those of the classes opposed to its own (mikktspace.c's
// subgroups). Past a budget of direction tests the group is averaged as one. Faces with NaN
// directions (from non-finite input) are left out of every sum and get NaN.
void averageMany(const std::vector<GroupFace>& faces, std::vector<glm::vec3>& result) {
    const size_t k = faces.size();
    std::vector<uint32_t> classOf, reps;
    directionClasses(faces, classOf, reps);
    std::vector<std::vector<uint32_t>> opposite(reps.size());
    for (const auto& [a, b] : opposedClasses(faces, reps, 32 * k + 4096)) {
        opposite[a].push_back(b);
        opposite[b].push_back(a);
    }
    std::vector<bool> counted(k);
    glm::vec3 total(0.0f); // in triangle order: exactly mikktspace.c's sum where nothing is opposed
    for (size_t i = 0; i < k; ++i) {
        counted[i] = !faces[i].any && isFinite(faces[i].os) && isFinite(faces[i].ot);
        if (counted[i]) total = total + faces[i].angle * faces[i].os;
    }
    const std::vector<glm::vec3> sum = classSums(faces, counted, classOf, opposite, total);
    for (size_t i = 0; i < k; ++i) {
        const bool nan = !faces[i].any && !counted[i];
        result[i] = nan ? glm::vec3(std::numeric_limits<float>::quiet_NaN())
                        : unitOrAsIs(faces[i].any ? total : sum[classOf[i]]);
    }
}

// The subgroups of one group: result[i] is the tangent of faces[i] (sorted by triangle).
void averageGroup(const std::vector<GroupFace>& faces, std::vector<glm::vec3>& result) {
    result.resize(faces.size());
    if (faces.size() <= 64)
        averageFew(faces, result);
    else
        averageMany(faces, result);
}

// Triangle t as a face of the group at `vertex` with normal n: its directions in the plane
// of n and, where it will be summed, its corner's angle in that plane (EvalTspace).
GroupFace groupFace(const Input& in, const Triangles& tris, uint32_t t, uint32_t vertex, const glm::vec3& n) {
    const uint32_t c = cornerAt(tris, t, vertex);
    GroupFace f{t, c, inPlane(tris.os[t], n), inPlane(tris.ot[t], n), 0.0f, bool(tris.flags[t] & kGroupWithAny)};
    if (f.any) return f;
    const glm::vec3& p1 = in.positions[vertex];
    const glm::vec3 v1 = inPlane(in.positions[tris.vertex[prev(c)]] - p1, n);
    const glm::vec3 v2 = inPlane(in.positions[tris.vertex[next(c)]] - p1, n);
    f.angle = float(std::acos(double(std::clamp(glm::dot(v1, v2), -1.0f, 1.0f))));
    return f;
}

// Tangent spaces (GenerateTSpaces): per group, its faces sorted by triangle (the order
// mikktspace.c sums in), averaged by subgroup; w from the group's orientation.
void evaluateGroups(const Input& in, const Triangles& tris, const Groups& groups, std::vector<glm::vec4>& out) {
    std::vector<GroupFace> faces;
    std::vector<glm::vec3> result;
    std::vector<uint32_t> order;
    for (const Group& g : groups.groups) {
        order.assign(groups.faces.begin() + g.first, groups.faces.begin() + g.first + g.count);
        std::sort(order.begin(), order.end());
        faces.clear();
        for (uint32_t t : order)
            faces.push_back(groupFace(in, tris, t, g.vertex, in.normals[g.vertex]));
        averageGroup(faces, result);
        const float w = g.orientPreserving ? 1.0f : -1.0f;
        for (size_t i = 0; i < faces.size(); ++i)
            out[3 * tris.source[faces[i].triangle] + faces[i].corner % 3] = glm::vec4(result[i], w);
    }
}

// Degenerate triangles (DegenEpilogue): each corner copies the first non-degenerate corner
// at its welded vertex, else keeps the default.
void copyToDegenerate(const Input& in, const std::vector<uint32_t>& rep, const Triangles& tris,
                      std::vector<glm::vec4>& out) {
    std::vector<uint32_t> firstCorner(in.positions.size(), kNone);
    for (uint32_t c = 0; c < tris.vertex.size(); ++c)
        if (firstCorner[tris.vertex[c]] == kNone) firstCorner[tris.vertex[c]] = 3 * tris.source[c / 3] + c % 3;
    std::vector<bool> kept(in.indices.size() / 3, false);
    for (uint32_t s : tris.source)
        kept[s] = true;
    for (size_t c = 0; c < kept.size() * 3; ++c)
        if (!kept[c / 3] && firstCorner[rep[in.indices[c]]] != kNone) out[c] = out[firstCorner[rep[in.indices[c]]]];
}

} // namespace

std::vector<glm::vec4> cornerTangents(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                                      std::span<const glm::vec2> uvs, std::span<const uint32_t> indices) {
    const Input in{positions, normals, uvs, indices};
    const std::vector<uint32_t> rep = weld(in);
    Triangles tris = classify(in, rep);
    findNeighbors(tris, positions.size());
    const Groups groups = buildGroups(tris);
    // Done with (8 bytes per corner) before the output (16 bytes per corner) exists.
    std::vector<uint32_t>().swap(tris.neighbor);
    std::vector<uint32_t>().swap(tris.group);
    // mikktspace.c's initial tangent space, kept by corners no group reaches: (1, 0, 0),
    // orientation not preserved.
    std::vector<glm::vec4> out(indices.size() / 3 * 3, glm::vec4(1.0f, 0.0f, 0.0f, -1.0f));
    evaluateGroups(in, tris, groups, out);
    copyToDegenerate(in, rep, tris, out);
    return out;
}

} // namespace penumbra::mikktspace
