// A frame's view as the passes take it: the camera's matrices and thin lens, each sample's
// jitter, the depth under a pixel (focus-at), the skybox's automatic size. CPU only.
#pragma once

#include <cstdint>
#include <optional>

#include <glm/glm.hpp>

#include "penumbra/camera.h"
#include "penumbra/error.h"
#include "penumbra/settings.h"
#include "scene/world_triangles.h"
#include "shared/deferred.h"
#include "shared/lens.h"
#include "shared/raster.h"

namespace penumbra::precompute {

// Vulkan clip space: y down, depth 0..1.
glm::mat4 clipFromWorld(const Camera& cam, float aspect);

// The G-buffer pass's parameters for this camera (the jitter is set per sample).
gpu::RasterParams rasterParams(const Camera& camera, const RenderSettings& s);

// The deferred pass's parameters for this camera (jitter and sample index set per sample).
gpu::DeferredParams deferredParams(const Camera& camera, const RenderSettings& s, const gpu::RasterParams& raster);

// The thin lens the camera and settings describe, focused at `focus` metres.
gpu::LensCameraGpu lensCamera(const Camera& camera, const RenderSettings& s, float focus);

// The thin lens's focus distance: the settings' or the camera's, or (RenderSettings::focusAt)
// the axial depth of the first surface the pinhole ray through that pixel's centre meets
// (every triangle tested: one ray, no BVH needed), which must exist.
Result<float> focusDistance(const WorldTriangles& world, const Camera& camera, const RenderSettings& s);

// Sub-pixel offset of sample i, in pixels, the same for every pixel: the centre for a single
// sample (not accumulated), otherwise uniform in the pixel (an unbiased box-filter estimate).
// With the Sobol sampler the offsets of samples 0, 1, 2, ... are an Owen-scrambled (0,2)-
// sequence seeded by `seed`, stratified over the pixel at every power-of-two count as the path
// tracer's own pixel offsets are; with the independent sampler each is a hash of (seed, i).
glm::vec2 jitter(uint64_t seed, uint32_t i, const RenderSettings& s);

// The cube face size that gives about one texel per pixel at the camera's field of view
// (a face spans 90 degrees), as a power of two in 16..1024.
uint32_t automaticCubeSize(const Camera& camera, uint32_t height);

} // namespace penumbra::precompute
