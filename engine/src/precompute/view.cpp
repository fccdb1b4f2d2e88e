// A frame's view (view.h).
#include "precompute/view.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "core/random.h"
#include "shared/random.h"
#include "shared/ray_triangle.h"

namespace penumbra::precompute {

namespace {

// The axial depth of the first surface the pinhole ray through pixel's centre meets, or nothing.
std::optional<float> depthUnderPixel(const WorldTriangles& world, const gpu::LensCameraGpu& lens, glm::uvec2 pixel,
                                     glm::uvec2 size) {
    const glm::vec2 ndc = (glm::vec2(pixel) + 0.5f) / glm::vec2(size) * 2.0f - 1.0f;
    const glm::vec3 offset = gpu::focalOffset(lens, ndc);
    const glm::vec3 dir = glm::normalize(offset);
    const gpu::RayShear shear = gpu::rayShear(dir);
    float nearest = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i + 2 < world.indices.size(); i += 3) {
        const gpu::TriangleHit h = gpu::intersectTriangle(lens.position, shear, world.positions[world.indices[i]],
                                                          world.positions[world.indices[i + 1]],
                                                          world.positions[world.indices[i + 2]], 0.0f, nearest);
        if (h.hit) nearest = h.t;
    }
    if (!std::isfinite(nearest)) return std::nullopt;
    return nearest * glm::dot(dir, lens.forward);
}

} // namespace

glm::mat4 clipFromWorld(const Camera& cam, float aspect) {
    glm::mat4 proj = glm::perspectiveRH_ZO(cam.yFov, aspect, cam.zNear, cam.zFar);
    proj[1][1] *= -1.0f;
    return proj * glm::lookAtRH(cam.position, cam.target, cam.up);
}

gpu::RasterParams rasterParams(const Camera& camera, const RenderSettings& s) {
    gpu::RasterParams p{};
    p.clipFromWorld = clipFromWorld(camera, float(s.width) / float(s.height));
    p.eye = camera.position;
    p.normalStrategy = uint32_t(s.normalStrategy);
    return p;
}

gpu::DeferredParams deferredParams(const Camera& camera, const RenderSettings& s, const gpu::RasterParams& raster) {
    gpu::DeferredParams shade{};
    // The background needs directions only: the inverse without the camera's translation.
    shade.worldFromClip = glm::inverse(raster.clipFromWorld * glm::translate(glm::mat4(1.0f), camera.position));
    shade.eye = camera.position;
    shade.brdf = uint32_t(s.brdf);
    shade.invSize = 1.0f / glm::vec2(float(s.width), float(s.height));
    shade.size = {s.width, s.height};
    shade.view = uint32_t(s.debugView);
    shade.focusDistance = std::max(glm::length(camera.target - camera.position), 1e-6f);
    return shade;
}

gpu::LensCameraGpu lensCamera(const Camera& camera, const RenderSettings& s, float focus) {
    gpu::LensCameraGpu c{};
    c.position = camera.position;
    c.forward = glm::normalize(camera.target - camera.position);
    c.right = glm::normalize(glm::cross(c.forward, camera.up));
    c.up = glm::cross(c.right, c.forward);
    c.apertureRadius = s.apertureRadius.value_or(camera.apertureRadius);
    c.focusDistance = focus;
    c.blades = s.apertureBlades;
    c.tanHalfFovY = std::tan(0.5f * camera.yFov);
    c.aspect = float(s.width) / float(s.height);
    return c;
}

Result<float> focusDistance(const WorldTriangles& world, const Camera& camera, const RenderSettings& s) {
    const float focus = s.focusDistance.value_or(camera.focusDistance);
    if (!s.focusAt) return focus;
    const std::optional<float> depth =
        depthUnderPixel(world, lensCamera(camera, s, focus), *s.focusAt, {s.width, s.height});
    if (!depth)
        return badInput("focus-at pixel (" + std::to_string(s.focusAt->x) + ", " + std::to_string(s.focusAt->y) +
                        ") shows no surface to focus on");
    return std::max(*depth, 1e-4f);
}

glm::vec2 jitter(uint64_t seed, uint32_t i, const RenderSettings& s) {
    if (s.spp == 1 && !s.accumulate) return glm::vec2(0.0f);
    if (s.sampleSequence == SampleSequence::Independent) {
        const uint64_t key = splitMix64(seed ^ splitMix64(i));
        return glm::vec2(uniformFloat(key), uniformFloat(splitMix64(key))) - 0.5f;
    }
    // Sobol dimensions 0 and 1 (a (0,2)-sequence), the index shuffled and each coordinate
    // nested-uniform scrambled as in sobol4Owen (shared/random.h), by hashes of the seed alone:
    // every power-of-two prefix of the samples is stratified over the pixel, in every pixel.
    // The path tracer's per-pixel groups shuffle their indices by hashes of the pixel, so
    // the jitter is paired with them at random, as its own pixel offsets (group 0) are.
    const uint64_t key = splitMix64(seed ^ 0x6a09e667f3bcc909ull);
    const uint64_t scramble = splitMix64(key);
    const glm::uvec4 x = gpu::sobol4(gpu::nestedUniformScramble(i, uint32_t(key)));
    return glm::vec2(gpu::unitFloat(gpu::nestedUniformScramble(x.x, uint32_t(scramble))),
                     gpu::unitFloat(gpu::nestedUniformScramble(x.y, uint32_t(scramble >> 32)))) -
           0.5f;
}

uint32_t automaticCubeSize(const Camera& camera, uint32_t height) {
    const float texels = 1.5707963f * float(height) / std::max(camera.yFov, 1e-3f);
    uint32_t size = 16;
    while (size < 1024 && float(size) < texels)
        size *= 2;
    return size;
}

} // namespace penumbra::precompute
