// Binned SAH build (see bvh.h). Each node bins its triangles' centroids into binCount bins
// per axis, sweeps the binCount - 1 planes per axis and takes the cheapest split that keeps
// the depth bound reachable. Subtrees above a grain of triangles are built as tasks on a
// few threads, each into its own node list; one depth-first pass joins them, so the tree
// is the same bit for bit whatever the thread count or timing.
#include "accel/bvh.h"

#include "accel/float4.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace penumbra::accel {

namespace {

// Subtrees of fewer triangles than the grain stay in their parent's task. The grain aims at
// 8 tasks per thread, within 1024..16384. Tasks only decide where nodes wait for the final
// depth-first join, never how a node is split: the tree does not depend on them.
constexpr uint32_t kMinTaskGrain = 1024, kMaxTaskGrain = 16384;
constexpr uint32_t kMaxBins = 64;
// Up to this many triangles a node sorts its centroids and tries every split (exact SAH);
// that is cheaper than clearing 3 x binCount bins, and better.
constexpr uint32_t kSweepMax = 16;

// A triangle's box and number. 32 bytes, moved as a whole while partitioning; each half
// loads as one F4 (the fourth lane, id or pad, is carried along and never read).
struct alignas(16) PrimRef {
    glm::vec3 lo;
    uint32_t id;
    glm::vec3 hi;
    uint32_t pad;
    glm::vec3 centroid2() const { return lo + hi; } // twice the box centre: one add, same order
};

inline F4 loLanes(const PrimRef& p) {
    return F4::load(&p.lo.x);
}
inline F4 hiLanes(const PrimRef& p) {
    return F4::load(&p.hi.x);
}

// A range of PrimRefs with the boxes of their triangles and of their centroids (doubled).
struct Range {
    uint32_t begin = 0, end = 0, depth = 0;
    Aabb box, centroids;
    uint32_t size() const { return end - begin; }
};

enum class Kind : uint32_t { Inner, Leaf, Link };

// One node of a subtree under construction: Inner (a, b: local children), Leaf (a: first
// PrimRef, b: count) or Link (a: the subtree that continues here).
struct BuildNode {
    Aabb box;
    uint32_t a = 0, b = 0;
    Kind kind = Kind::Leaf;
};

struct Subtree {
    std::vector<BuildNode> nodes; // nodes[0] is the subtree's root
};

// A candidate split. Binned: left holds bins [0, plane) on `axis`. Sweep (small nodes):
// left holds the first `plane` triangles in centroid order on `axis`, listed in `order`.
struct Split {
    uint32_t axis = 0, plane = 0;
    float cost = 0.0f; // area(left) * count(left) + area(right) * count(right)
    Aabb left, right;
    bool valid = false;
    bool sweep = false;
    uint8_t order[kSweepMax] = {}; // offsets from Range::begin
};

// Levels below a node of n triangles that a balanced split needs to reach leaves of maxLeaf.
uint32_t levelsNeeded(uint32_t n, uint32_t maxLeaf) {
    const uint32_t leaves = (n + maxLeaf - 1) / maxLeaf;
    return leaves <= 1 ? 0 : uint32_t(std::bit_width(leaves - 1));
}

// Maps a triangle to its bin on each axis. Binning and partitioning both use it, so they
// agree on every triangle. An axis without centroid extent has scale 0: everything in bin 0.
struct Binning {
    uint32_t count; // bins per axis
    F4 lo, scale, last;
    // Up to binCount bins, fewer for small nodes: clearing and sweeping 3 x 32 bins costs more
    // than binning a few dozen triangles (measured: 13% faster builds, SAH cost +0.1%).
    Binning(const Range& r, uint32_t binCount) : count(std::min(binCount, 4 + r.size() / 16)) {
        float s[3];
        for (int a = 0; a < 3; ++a) {
            const float extent = r.centroids.hi[a] - r.centroids.lo[a];
            s[a] = extent > 0.0f ? float(count) * (1.0f - 1e-6f) / extent : 0.0f;
        }
        lo = F4::set(r.centroids.lo.x, r.centroids.lo.y, r.centroids.lo.z);
        scale = F4::set(s[0], s[1], s[2]);
        last = F4::set(float(count - 1), float(count - 1), float(count - 1));
    }
    bool splits(uint32_t axis) const { return scale.xyz()[int(axis)] > 0.0f; }
    void bins(const PrimRef& p, int32_t out[4]) const {
        const F4 f = ((loLanes(p) + hiLanes(p)) - lo) * scale; // doubled centroid, as centroid2()
        min(max(f, F4::set(0.0f, 0.0f, 0.0f)), last).truncate(out);
    }
};

class Builder {
public:
    Builder(const BvhBuildOptions& o, std::vector<PrimRef>& refs)
        : m_o(o), m_refs(refs),
          m_grain(std::clamp(uint32_t(refs.size() / (8 * o.threads)), kMinTaskGrain, kMaxTaskGrain)) {}
    void run(const Range& root);
    Bvh join() const;

private:
    struct Task {
        Subtree* subtree;
        Range range;
    };
    uint32_t buildNode(Subtree& st, const Range& r);
    void makeLeaf(Subtree& st, uint32_t node, const Range& r);
    bool allowed(const Range& r, uint32_t left, uint32_t right) const;
    Split binnedSplit(const Range& r) const;
    Split sweepSplit(const Range& r) const;
    std::pair<Range, Range> partition(const Range& r, const Split& s) const;
    std::pair<Range, Range> applySweep(const Range& r, const Split& s) const;
    std::pair<Range, Range> medianSplit(const Range& r) const;
    uint32_t child(Subtree& st, const Range& r);
    void worker();

    const BvhBuildOptions& m_o;
    std::vector<PrimRef>& m_refs;
    const uint32_t m_grain;                           // triangles: see kMinTaskGrain
    std::vector<std::unique_ptr<Subtree>> m_subtrees; // [0]: the root's
    std::vector<Task> m_tasks;                        // waiting, last in first out
    uint32_t m_busy = 0;                              // tasks running
    std::mutex m_mutex;
    std::condition_variable m_wake;
};

// Whether children of these sizes can still reach leaves within the depth bound.
bool Builder::allowed(const Range& r, uint32_t left, uint32_t right) const {
    const uint32_t budget = m_o.maxDepth - (r.depth + 1); // levels left below a child
    return levelsNeeded(left, m_o.maxLeafSize) <= budget && levelsNeeded(right, m_o.maxLeafSize) <= budget;
}

Split Builder::binnedSplit(const Range& r) const {
    const Binning binning(r, m_o.binCount);
    const uint32_t nb = binning.count;
    const F4 emptyLo = F4::set(Aabb{}.lo.x, Aabb{}.lo.y, Aabb{}.lo.z);
    const F4 emptyHi = F4::set(Aabb{}.hi.x, Aabb{}.hi.y, Aabb{}.hi.z);
    // Two sets of bins, for even and odd triangles: neighbours often share a bin, and one
    // set would chain every update on the previous one's store. Merged after the loop.
    F4 binLo[2][3][kMaxBins], binHi[2][3][kMaxBins]; // only the first nb per axis are used
    uint32_t binCount[2][3][kMaxBins] = {};
    for (int set = 0; set < 2; ++set)
        for (int a = 0; a < 3; ++a)
            for (uint32_t b = 0; b < nb; ++b) {
                binLo[set][a][b] = emptyLo;
                binHi[set][a][b] = emptyHi;
            }
    for (uint32_t i = r.begin; i < r.end; ++i) {
        const PrimRef& p = m_refs[i];
        const uint32_t set = i & 1;
        int32_t bin[4];
        binning.bins(p, bin);
        const F4 lo = loLanes(p), hi = hiLanes(p);
        for (int a = 0; a < 3; ++a) {
            binLo[set][a][bin[a]] = min(binLo[set][a][bin[a]], lo);
            binHi[set][a][bin[a]] = max(binHi[set][a][bin[a]], hi);
            ++binCount[set][a][bin[a]];
        }
    }
    for (int a = 0; a < 3; ++a)
        for (uint32_t b = 0; b < nb; ++b) {
            binLo[0][a][b] = min(binLo[0][a][b], binLo[1][a][b]);
            binHi[0][a][b] = max(binHi[0][a][b], binHi[1][a][b]);
            binCount[0][a][b] += binCount[1][a][b];
        }
    auto box = [&](uint32_t a, uint32_t b) { return Aabb{binLo[0][a][b].xyz(), binHi[0][a][b].xyz()}; };
    // Sweep each axis from the right to get the right side of every plane, then from the left.
    Split best;
    for (uint32_t a = 0; a < 3; ++a) {
        if (!binning.splits(a)) continue;
        float rightArea[kMaxBins];
        uint32_t rightCount[kMaxBins];
        Aabb acc;
        uint32_t count = 0;
        for (uint32_t p = nb - 1; p > 0; --p) {
            acc.grow(box(a, p));
            count += binCount[0][a][p];
            rightArea[p] = acc.halfArea();
            rightCount[p] = count;
        }
        acc = Aabb{};
        count = 0;
        for (uint32_t p = 1; p < nb; ++p) {
            acc.grow(box(a, p - 1));
            count += binCount[0][a][p - 1];
            const uint32_t nr = rightCount[p];
            if (count == 0 || nr == 0 || !allowed(r, count, nr)) continue;
            const float cost = acc.halfArea() * float(count) + rightArea[p] * float(nr);
            if (!best.valid || cost < best.cost) best = {a, p, cost, acc, {}, true};
        }
    }
    if (best.valid)
        for (uint32_t p = best.plane; p < nb; ++p)
            best.right.grow(box(best.axis, p));
    return best;
}

// Exact SAH for a small node: every split between consecutive centroids on every axis.
Split Builder::sweepSplit(const Range& r) const {
    const uint32_t n = r.size();
    F4 lo[kSweepMax], hi[kSweepMax];
    for (uint32_t i = 0; i < n; ++i) {
        lo[i] = loLanes(m_refs[r.begin + i]);
        hi[i] = hiLanes(m_refs[r.begin + i]);
    }
    auto halfArea = [](F4 l, F4 h) {
        const glm::vec3 e = (h - l).xyz();
        return e.x * e.y + e.y * e.z + e.z * e.x;
    };
    Split best;
    for (uint32_t a = 0; a < 3; ++a) {
        if (!(r.centroids.hi[a] > r.centroids.lo[a])) continue;
        float key[kSweepMax];
        uint8_t order[kSweepMax];
        for (uint32_t i = 0; i < n; ++i) { // insertion sort: stable, so ties keep their order
            key[i] = m_refs[r.begin + i].centroid2()[a];
            uint32_t j = i;
            for (; j > 0 && key[order[j - 1]] > key[i]; --j)
                order[j] = order[j - 1];
            order[j] = uint8_t(i);
        }
        float rightArea[kSweepMax];
        F4 accLo = lo[order[n - 1]], accHi = hi[order[n - 1]];
        rightArea[n - 1] = halfArea(accLo, accHi);
        for (uint32_t k = n - 2; k > 0; --k) {
            accLo = min(accLo, lo[order[k]]);
            accHi = max(accHi, hi[order[k]]);
            rightArea[k] = halfArea(accLo, accHi);
        }
        accLo = lo[order[0]];
        accHi = hi[order[0]];
        for (uint32_t k = 1; k < n; ++k) {
            if (k > 1) {
                accLo = min(accLo, lo[order[k - 1]]);
                accHi = max(accHi, hi[order[k - 1]]);
            }
            if (!allowed(r, k, n - k)) continue;
            const float cost = halfArea(accLo, accHi) * float(k) + rightArea[k] * float(n - k);
            if (!best.valid || cost < best.cost) {
                best = {a, k, cost, {accLo.xyz(), accHi.xyz()}, {}, true, true, {}};
                std::copy(order, order + n, best.order);
            }
        }
    }
    return best;
}

// Writes the sweep's order back, so the left side is [begin, begin + plane).
std::pair<Range, Range> Builder::applySweep(const Range& r, const Split& s) const {
    PrimRef sorted[kSweepMax];
    for (uint32_t i = 0; i < r.size(); ++i)
        sorted[i] = m_refs[r.begin + s.order[i]];
    std::copy(sorted, sorted + r.size(), m_refs.begin() + r.begin);
    Range left{r.begin, r.begin + s.plane, r.depth + 1, s.left, {}}, right{left.end, r.end, r.depth + 1, {}, {}};
    for (uint32_t i = left.begin; i < left.end; ++i)
        left.centroids.grow(m_refs[i].centroid2());
    for (uint32_t i = right.begin; i < right.end; ++i) {
        right.box.grow(Aabb{m_refs[i].lo, m_refs[i].hi});
        right.centroids.grow(m_refs[i].centroid2());
    }
    return {left, right};
}

// In-place two-way partition by the split's plane; also gathers each side's centroid box.
std::pair<Range, Range> Builder::partition(const Range& r, const Split& s) const {
    const Binning binning(r, m_o.binCount); // as in binnedSplit
    auto isLeft = [&](const PrimRef& p) {
        int32_t bin[4];
        binning.bins(p, bin);
        return uint32_t(bin[s.axis]) < s.plane;
    };
    Range left{r.begin, r.begin, r.depth + 1, s.left, {}}, right{r.end, r.end, r.depth + 1, s.right, {}};
    F4 leftLo = F4::set(Aabb{}.lo.x, Aabb{}.lo.y, Aabb{}.lo.z), leftHi = F4::set(Aabb{}.hi.x, Aabb{}.hi.y, Aabb{}.hi.z);
    F4 rightLo = leftLo, rightHi = leftHi;
    auto grow = [](F4& lo, F4& hi, const PrimRef& p) {
        const F4 c = loLanes(p) + hiLanes(p); // centroid2(), lane for lane
        lo = min(lo, c);
        hi = max(hi, c);
    };
    uint32_t i = r.begin, j = r.end;
    for (;;) {
        while (i < j && isLeft(m_refs[i]))
            grow(leftLo, leftHi, m_refs[i++]);
        while (i < j && !isLeft(m_refs[j - 1]))
            grow(rightLo, rightHi, m_refs[--j]);
        if (i >= j) break;
        std::swap(m_refs[i], m_refs[j - 1]);
    }
    left.centroids = {leftLo.xyz(), leftHi.xyz()};
    right.centroids = {rightLo.xyz(), rightHi.xyz()};
    left.end = right.begin = i;
    return {left, right};
}

// Object median on the widest centroid axis: the fallback when binning finds no split
// (all centroids equal) or none within the depth bound. Halving keeps the bound reachable.
std::pair<Range, Range> Builder::medianSplit(const Range& r) const {
    const glm::vec3 e = r.centroids.hi - r.centroids.lo;
    const int a = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    const uint32_t mid = r.begin + r.size() / 2;
    auto first = m_refs.begin();
    if (e[a] > 0.0f)
        std::nth_element(first + r.begin, first + mid, first + r.end, [a](const PrimRef& p, const PrimRef& q) {
            const float cp = p.centroid2()[a], cq = q.centroid2()[a];
            return cp < cq || (cp == cq && p.id < q.id);
        });
    Range left{r.begin, mid, r.depth + 1, {}, {}}, right{mid, r.end, r.depth + 1, {}, {}};
    for (Range* side : {&left, &right})
        for (uint32_t i = side->begin; i < side->end; ++i) {
            side->box.grow(Aabb{m_refs[i].lo, m_refs[i].hi});
            side->centroids.grow(m_refs[i].centroid2());
        }
    return {left, right};
}

void Builder::makeLeaf(Subtree& st, uint32_t node, const Range& r) {
    st.nodes[node].kind = Kind::Leaf;
    st.nodes[node].a = r.begin;
    st.nodes[node].b = r.size();
}

// A child that is big enough becomes a task of its own, linked from here.
uint32_t Builder::child(Subtree& st, const Range& r) {
    if (m_o.threads <= 1 || r.size() < m_grain) return buildNode(st, r);
    const auto index = uint32_t(st.nodes.size());
    Task task{nullptr, r};
    {
        std::lock_guard lock(m_mutex);
        st.nodes.push_back({r.box, uint32_t(m_subtrees.size()), 0, Kind::Link});
        m_subtrees.push_back(std::make_unique<Subtree>());
        m_subtrees.back()->nodes.reserve(r.size()); // about 2 n / (mean leaf size 2) nodes
        task.subtree = m_subtrees.back().get();
        m_tasks.push_back(task);
    }
    m_wake.notify_one();
    return index;
}

// Builds the node for `r` and everything below it that stays in this task; returns its index.
uint32_t Builder::buildNode(Subtree& st, const Range& r) {
    const auto node = uint32_t(st.nodes.size());
    st.nodes.push_back({r.box, 0, 0, Kind::Leaf});
    const uint32_t n = r.size();
    // At the depth bound n <= maxLeafSize holds (every split kept levelsNeeded within budget).
    if (n == 1 || r.depth >= m_o.maxDepth) {
        makeLeaf(st, node, r);
        return node;
    }
    const Split s = n <= kSweepMax ? sweepSplit(r) : binnedSplit(r);
    // Un-normalised SAH: cost of a leaf here against a split plus its two leaves-to-be.
    const float area = r.box.halfArea();
    const float leafCost = m_o.intersectionCost * float(n) * area;
    const float splitCost = m_o.traversalCost * area + m_o.intersectionCost * s.cost;
    if (n <= m_o.maxLeafSize && (!s.valid || leafCost <= splitCost)) {
        makeLeaf(st, node, r);
        return node;
    }
    const auto [left, right] = !s.valid ? medianSplit(r) : s.sweep ? applySweep(r, s) : partition(r, s);
    const uint32_t a = child(st, left);
    const uint32_t b = child(st, right);
    st.nodes[node].kind = Kind::Inner;
    st.nodes[node].a = a;
    st.nodes[node].b = b;
    return node;
}

void Builder::worker() {
    std::unique_lock lock(m_mutex);
    for (;;) {
        m_wake.wait(lock, [&] { return !m_tasks.empty() || m_busy == 0; });
        if (m_tasks.empty()) break; // nothing waiting and nothing running that could add more
        const Task task = m_tasks.back();
        m_tasks.pop_back();
        ++m_busy;
        lock.unlock();
        buildNode(*task.subtree, task.range);
        lock.lock();
        if (--m_busy == 0 && m_tasks.empty()) m_wake.notify_all();
    }
}

void Builder::run(const Range& root) {
    m_subtrees.push_back(std::make_unique<Subtree>());
    m_tasks.push_back({m_subtrees.back().get(), root});
    std::vector<std::thread> helpers;
    for (uint32_t i = 1; i < m_o.threads; ++i)
        helpers.emplace_back([this] { worker(); });
    worker();
    for (std::thread& t : helpers)
        t.join();
}

// Depth-first pre-order over all subtrees: the left child follows its parent, the right
// child's index is patched in when it is written.
Bvh Builder::join() const {
    struct Item {
        const Subtree* st;
        uint32_t local, patch, depth; // patch: output node whose `index` is this node, or UINT32_MAX
    };
    Bvh bvh;
    std::vector<Item> stack{{m_subtrees[0].get(), 0, UINT32_MAX, 0}};
    while (!stack.empty()) {
        Item it = stack.back();
        stack.pop_back();
        while (it.st->nodes[it.local].kind == Kind::Link)
            it = {m_subtrees[it.st->nodes[it.local].a].get(), 0, it.patch, it.depth};
        const BuildNode& n = it.st->nodes[it.local];
        const auto out = uint32_t(bvh.nodes.size());
        if (it.patch != UINT32_MAX) bvh.nodes[it.patch].index = out;
        bvh.stats.maxDepth = std::max(bvh.stats.maxDepth, it.depth);
        if (n.kind == Kind::Leaf) {
            bvh.nodes.push_back({n.box, n.a, n.b});
            ++bvh.stats.leafCount;
            continue;
        }
        bvh.nodes.push_back({n.box, 0, 0});
        stack.push_back({it.st, n.b, out, it.depth + 1});
        stack.push_back({it.st, n.a, UINT32_MAX, it.depth + 1});
    }
    bvh.triangles.resize(m_refs.size());
    for (size_t i = 0; i < m_refs.size(); ++i)
        bvh.triangles[i] = m_refs[i].id;
    bvh.stats.nodeCount = uint32_t(bvh.nodes.size());
    return bvh;
}

Result<void> checkOptions(const BvhBuildOptions& o) {
    if (o.binCount < 2 || o.binCount > kMaxBins) return badInput("bvh: binCount must be in 2..64");
    if (o.maxLeafSize < 1 || o.maxLeafSize > gpu::kBvhMaxLeafSize) return badInput("bvh: maxLeafSize must be in 1..7");
    if (o.maxDepth > gpu::kBvhMaxDepth) return badInput("bvh: maxDepth exceeds the traversal stack (48)");
    if (!(o.traversalCost > 0.0f) || !(o.intersectionCost > 0.0f)) return badInput("bvh: SAH costs must be > 0");
    return {};
}

// PrimRefs for triangles [begin, end); grows `part` by their boxes and centroids.
Result<void> makeRefs(std::span<const glm::vec3> positions, std::span<const uint32_t> indices, size_t begin, size_t end,
                      PrimRef* refs, Range& part) {
    for (size_t t = begin; t < end; ++t) {
        Aabb box;
        for (size_t k = 0; k < 3; ++k) {
            const uint32_t v = indices[3 * t + k];
            if (v >= positions.size())
                return badInput("bvh: triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) + " of " +
                                std::to_string(positions.size()));
            const glm::vec3& p = positions[v];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                return badInput("bvh: triangle " + std::to_string(t) + " has a non-finite vertex (" +
                                std::to_string(v) + ")");
            box.grow(p);
        }
        refs[t] = {box.lo, uint32_t(t), box.hi, 0};
        part.box.grow(box);
        part.centroids.grow(refs[t].centroid2());
    }
    return {};
}

// One PrimRef per triangle, in slices over the threads for big inputs. The slices' boxes
// merge by min and max, which are exact, and the error reported is the first triangle's.
Result<std::vector<PrimRef>> makeRefs(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                                      uint32_t threads, Range& root) {
    const size_t count = indices.size() / 3;
    std::vector<PrimRef> refs(count);
    const size_t slices = count < 65536 ? 1 : threads;
    std::vector<Range> parts(slices);
    std::vector<Result<void>> results(slices);
    auto slice = [&](size_t i) {
        results[i] = makeRefs(positions, indices, count * i / slices, count * (i + 1) / slices, refs.data(), parts[i]);
    };
    std::vector<std::thread> helpers;
    for (size_t i = 1; i < slices; ++i)
        helpers.emplace_back(slice, i);
    slice(0);
    for (std::thread& t : helpers)
        t.join();
    for (size_t i = 0; i < slices; ++i) {
        PENUMBRA_TRY(results[i]);
        root.box.grow(parts[i].box);
        root.centroids.grow(parts[i].centroids);
    }
    return refs;
}

} // namespace

Result<Bvh> buildBvh(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                     const BvhBuildOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    PENUMBRA_TRY(checkOptions(options));
    if (indices.size() % 3)
        return badInput("bvh: index count " + std::to_string(indices.size()) + " is not a multiple of 3");
    if (indices.size() / 3 > gpu::kBvhMaxTriangles)
        return unsupported("bvh: " + std::to_string(indices.size() / 3) +
                           " triangles; at most 2^28 fit the node links");
    BvhBuildOptions o = options;
    if (o.threads == 0) o.threads = std::max(1u, std::thread::hardware_concurrency());
    Range root;
    auto refs = makeRefs(positions, indices, o.threads, root);
    PENUMBRA_TRY(refs);
    if (refs->empty()) return Bvh{};
    root.end = uint32_t(refs->size());
    if (levelsNeeded(root.end, o.maxLeafSize) > o.maxDepth)
        return badInput("bvh: maxDepth " + std::to_string(o.maxDepth) + " is too small for " +
                        std::to_string(root.end) + " triangles in leaves of " + std::to_string(o.maxLeafSize));
    Builder builder(o, *refs);
    builder.run(root);
    Bvh bvh = builder.join();
    bvh.stats.buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    bvh.stats.sahCost = sahCost(bvh, o.traversalCost, o.intersectionCost); // a report, not part of the build
    return bvh;
}

double sahCost(const Bvh& bvh, float traversalCost, float intersectionCost) {
    if (bvh.nodes.empty()) return 0.0;
    const double rootArea = bvh.nodes[0].box.halfArea();
    double cost = 0.0;
    for (const BvhNode& n : bvh.nodes) {
        const double ratio = rootArea > 0.0 ? n.box.halfArea() / rootArea : 1.0;
        cost += ratio * (n.leaf() ? double(intersectionCost) * n.count : double(traversalCost));
    }
    return cost;
}

uint32_t maxDepth(const Bvh& bvh) {
    if (bvh.nodes.empty()) return 0;
    std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}}; // node, depth
    uint32_t deepest = 0;
    while (!stack.empty()) {
        const auto [i, d] = stack.back();
        stack.pop_back();
        deepest = std::max(deepest, d);
        if (!bvh.nodes[i].leaf()) {
            stack.push_back({i + 1, d + 1});
            stack.push_back({bvh.nodes[i].index, d + 1});
        }
    }
    return deepest;
}

} // namespace penumbra::accel
