// Embree 3 as the benchmark's reference: rtcBuildBVH making the same kind of tree as
// accel::buildBvh (binary, binned SAH, same leaf size, costs and depth bound), returned as
// an accel::Bvh so its SAH cost is computed by the same function; and an Embree scene
// traced with rtcIntersect1 from several threads.
#pragma once

#include <embree3/rtcore.h>

#include <span>

#include "accel/bvh.h"
#include "scene/procedural_meshes.h"
#include "shared/bvh.h"

namespace penumbra::bench {

class EmbreeDevice {
public:
    explicit EmbreeDevice(uint32_t threads); // "threads=N"
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;
    RTCDevice handle() const { return m_device; }
    Result<void> check(const char* what) const; // rtcGetDeviceError as a Result

private:
    RTCDevice m_device;
};

struct EmbreeBuild {
    accel::Bvh tree; // nodes in depth-first order, like accel::buildBvh's (stats.buildMs set)
};

// Primitive boxes from the triangles, then rtcBuildBVH; both inside the timed span.
Result<EmbreeBuild> embreeBuildBvh(const EmbreeDevice& device, const scene::TriangleMesh& mesh,
                                   const accel::BvhBuildOptions& options);

class EmbreeScene {
public:
    static Result<EmbreeScene> create(const EmbreeDevice& device, const scene::TriangleMesh& mesh);
    ~EmbreeScene();
    EmbreeScene(EmbreeScene&& o) noexcept : commitMs(o.commitMs), m_scene(o.m_scene) { o.m_scene = nullptr; }
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // Closest hits with rtcIntersect1, rays shared out in blocks over `threads` threads;
    // returns the wall-clock milliseconds.
    double intersect(std::span<const gpu::BvhRayGpu> rays, std::span<gpu::BvhHitGpu> hits, uint32_t threads) const;

    double commitMs = 0.0; // rtcCommitScene: Embree's own BVH for its traversal

private:
    EmbreeScene() = default;
    RTCScene m_scene = nullptr;
};

} // namespace penumbra::bench
