// What every pass shares. A pass is a class in render/passes/<name>.{h,cpp} with
//   using Variant = ...;                       // what decides its pipeline's code (ordered)
//   static constexpr const char* kName = ...;  // its name in FrameTimings (timestamps)
//   static Result<Pass> create(const PassContext&, const Variant&);
//   void record(vk::Recorder&, <what it reads and writes>, <its parameters>) const;
// record() declares every resource it binds with its Access (vk::Bindings, vk/recorder.h);
// the recorder places the barriers. PassCache (render/pass_cache.h) makes each variant once.
#pragma once

#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "render/gpu_scene.h"
#include "shared/spec_constants.h"
#include "vk/pipeline.h"

namespace penumbra::vk {
class Context;
}

namespace penumbra::render {

// What a pass's pipeline is made with.
struct PassContext {
    vk::Context& ctx;
    VkDescriptorSetLayout textures; // set gpu::kTextureSet of the passes that read materials
};

// The running mean and M2 (one vec4 per pixel) that the deferred and path passes fold their
// samples into: written as storage buffers and read through their R32G32B32A32_SFLOAT views
// (lib/accumulate.glsl; docs/techniques.md 5.12: on lavapipe a storage-buffer load costs many
// times a texel fetch, a storage-buffer store less than an image store).
struct Accumulation {
    const vk::Buffer& mean;
    const vk::BufferView& meanTexels;
    const vk::Buffer& m2;
    const vk::BufferView& m2Texels;
};

// Workgroups covering `size` with tile x tile threads each, for each of `layers` (a cube's faces).
inline glm::uvec3 groupsFor(glm::uvec2 size, uint32_t tile, uint32_t layers = 1) {
    return {(size.x + tile - 1) / tile, (size.y + tile - 1) / tile, layers};
}

// The material code's specialisation constants (lib/textures.glsl, lib/materials.glsl) for
// these materials.
inline std::vector<vk::SpecConstant> materialConstants(const MaterialFeatures& f) {
    return {{gpu::kSpecBaseColorClasses, f.baseColorClasses},
            {gpu::kSpecEmissiveClasses, f.emissiveClasses},
            {gpu::kSpecNormalClasses, f.normalClasses},
            {gpu::kSpecMetallicRoughnessClasses, f.metallicRoughnessClasses},
            {gpu::kSpecAnyAlphaMask, uint32_t(f.anyAlphaMask)},
            {gpu::kSpecAnyPattern, uint32_t(f.anyPattern)}};
}

} // namespace penumbra::render
