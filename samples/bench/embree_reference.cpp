// Embree 3 build and traversal for the benchmark (see embree_reference.h).
#include "embree_reference.h"

#include <atomic>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace penumbra::bench {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A node of the tree rtcBuildBVH makes through the callbacks below (in Embree's arena).
struct Node {
    bool leaf;
    uint32_t count;       // leaf: triangles in `ids`
    accel::Aabb boxes[2]; // inner: the children's boxes
    Node* children[2];    // inner
    uint32_t ids[gpu::kBvhMaxLeafSize];
};

void* createNode(RTCThreadLocalAllocator alloc, unsigned int, void*) {
    auto* n = static_cast<Node*>(rtcThreadLocalAlloc(alloc, sizeof(Node), 16));
    n->leaf = false;
    return n;
}
void setChildren(void* node, void** children, unsigned int count, void*) {
    for (unsigned i = 0; i < count; ++i)
        static_cast<Node*>(node)->children[i] = static_cast<Node*>(children[i]);
}
void setBounds(void* node, const RTCBounds** b, unsigned int count, void*) {
    for (unsigned i = 0; i < count; ++i)
        static_cast<Node*>(node)->boxes[i] = {{b[i]->lower_x, b[i]->lower_y, b[i]->lower_z},
                                              {b[i]->upper_x, b[i]->upper_y, b[i]->upper_z}};
}
void* createLeaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
    auto* n = static_cast<Node*>(rtcThreadLocalAlloc(alloc, sizeof(Node), 16));
    n->leaf = true;
    n->count = uint32_t(count);
    for (size_t i = 0; i < count; ++i)
        n->ids[i] = prims[i].primID;
    return n;
}

// Embree's tree in accel::Bvh form: depth-first, a node's box is the one its parent holds.
accel::Bvh toBvh(const Node* root, const accel::Aabb& rootBox) {
    accel::Bvh bvh;
    struct Item {
        const Node* node;
        accel::Aabb box;
        uint32_t patch; // output node whose right-child index is this one, or UINT32_MAX
    };
    std::vector<Item> stack{{root, rootBox, UINT32_MAX}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const auto out = uint32_t(bvh.nodes.size());
        if (it.patch != UINT32_MAX) bvh.nodes[it.patch].index = out;
        if (it.node->leaf) {
            bvh.nodes.push_back({it.box, uint32_t(bvh.triangles.size()), it.node->count});
            bvh.triangles.insert(bvh.triangles.end(), it.node->ids, it.node->ids + it.node->count);
            ++bvh.stats.leafCount;
            continue;
        }
        bvh.nodes.push_back({it.box, 0, 0});
        stack.push_back({it.node->children[1], it.node->boxes[1], out});
        stack.push_back({it.node->children[0], it.node->boxes[0], UINT32_MAX});
    }
    bvh.stats.nodeCount = uint32_t(bvh.nodes.size());
    bvh.stats.maxDepth = accel::maxDepth(bvh);
    return bvh;
}

} // namespace

EmbreeDevice::EmbreeDevice(uint32_t threads) : m_device(rtcNewDevice(("threads=" + std::to_string(threads)).c_str())) {}

EmbreeDevice::~EmbreeDevice() {
    if (m_device) rtcReleaseDevice(m_device);
}

Result<void> EmbreeDevice::check(const char* what) const {
    if (!m_device) return unsupported(std::string("Embree: ") + what + ": no device");
    if (const RTCError e = rtcGetDeviceError(m_device); e != RTC_ERROR_NONE)
        return renderFailure(std::string("Embree: ") + what + " failed with error " + std::to_string(int(e)));
    return {};
}

Result<EmbreeBuild> embreeBuildBvh(const EmbreeDevice& device, const scene::TriangleMesh& mesh,
                                   const accel::BvhBuildOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<RTCBuildPrimitive> prims(mesh.triangleCount());
    accel::Aabb root;
    for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
        accel::Aabb b;
        for (uint32_t k = 0; k < 3; ++k)
            b.grow(mesh.positions[mesh.indices[3 * t + k]]);
        prims[t] = {b.lo.x, b.lo.y, b.lo.z, 0, b.hi.x, b.hi.y, b.hi.z, t};
        root.grow(b);
    }
    RTCBVH bvh = rtcNewBVH(device.handle());
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_MEDIUM; // binned SAH, no spatial splits
    args.maxBranchingFactor = 2;
    args.maxDepth = options.maxDepth;
    args.minLeafSize = 1;
    args.maxLeafSize = options.maxLeafSize;
    args.traversalCost = options.traversalCost;
    args.intersectionCost = options.intersectionCost;
    args.bvh = bvh;
    args.primitives = prims.data();
    args.primitiveCount = prims.size();
    args.primitiveArrayCapacity = prims.size();
    args.createNode = createNode;
    args.setNodeChildren = setChildren;
    args.setNodeBounds = setBounds;
    args.createLeaf = createLeaf;
    const auto* tree = static_cast<const Node*>(rtcBuildBVH(&args));
    const double ms = msSince(t0);
    if (auto ok = device.check("rtcBuildBVH"); !ok || !tree) {
        rtcReleaseBVH(bvh);
        return ok ? renderFailure("Embree: rtcBuildBVH returned no tree") : ok.error();
    }
    EmbreeBuild out{toBvh(tree, root)};
    out.tree.stats.buildMs = ms;
    out.tree.stats.sahCost = accel::sahCost(out.tree, options.traversalCost, options.intersectionCost);
    rtcReleaseBVH(bvh); // frees the nodes: toBvh copied what it needs
    return out;
}

Result<EmbreeScene> EmbreeScene::create(const EmbreeDevice& device, const scene::TriangleMesh& mesh) {
    EmbreeScene s;
    s.m_scene = rtcNewScene(device.handle());
    RTCGeometry geom = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.positions.size()));
    auto* i = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), mesh.triangleCount()));
    PENUMBRA_TRY(device.check("rtcSetNewGeometryBuffer"));
    std::memcpy(v, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
    std::memcpy(i, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(s.m_scene, geom);
    rtcReleaseGeometry(geom);
    const auto t0 = std::chrono::steady_clock::now();
    rtcCommitScene(s.m_scene);
    s.commitMs = msSince(t0);
    PENUMBRA_TRY(device.check("rtcCommitScene"));
    return s;
}

EmbreeScene::~EmbreeScene() {
    if (m_scene) rtcReleaseScene(m_scene);
}

double EmbreeScene::intersect(std::span<const gpu::BvhRayGpu> rays, std::span<gpu::BvhHitGpu> hits,
                              uint32_t threads) const {
    constexpr size_t kBlock = 1024;
    std::atomic<size_t> next{0};
    auto work = [&] {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (size_t first; (first = next.fetch_add(kBlock)) < rays.size();)
            for (size_t r = first; r < std::min(first + kBlock, rays.size()); ++r) {
                const gpu::BvhRayGpu& ray = rays[r];
                RTCRayHit rh{};
                rh.ray = {ray.origin.x,
                          ray.origin.y,
                          ray.origin.z,
                          ray.tMin,
                          ray.direction.x,
                          ray.direction.y,
                          ray.direction.z,
                          0.0f,
                          ray.tMax,
                          ~0u,
                          0,
                          0};
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(m_scene, &context, &rh);
                const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                hits[r] = {hit ? rh.hit.primID : gpu::kBvhNoHit, rh.ray.tfar, {rh.hit.u, rh.hit.v}, 0};
            }
    };
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> helpers;
    for (uint32_t t = 1; t < threads; ++t)
        helpers.emplace_back(work);
    work();
    for (std::thread& t : helpers)
        t.join();
    return msSince(t0);
}

} // namespace penumbra::bench
