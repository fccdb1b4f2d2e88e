// Host and shader must agree on every shared struct byte for byte: member offsets from
// the SPIR-V that renders (OpMemberDecorate Offset) against offsetof in C++, and the
// member lists must match exactly, so a new member cannot be forgotten here. (BvhNodeGpu
// and BvhTriangleGpu, VertexGpu, MaterialGpu, TextureSlotGpu, LightGpu and IrradianceGpu (nine vec4
// texels, its size asserted) are read as texels, not through a
// block: their byte offsets are fixed by PENUMBRA_GPU_OFFSET static_asserts in shared/bvh.h,
// shared/scene_gpu.h and shared/textures.h instead.)
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/brdf_check.h"
#include "../shaders/brdf_sampling_check.h"
#include "../shaders/env_sampling_check.h"
#include "../shaders/env_sphere_check.h"
#include "../shaders/lens_check.h"
#include "../shaders/random_check.h"
#include "../shaders/tonemap_check.h"
#include "brdf_check.comp.spv.h"
#include "brdf_sampling_check.comp.spv.h"
#include "bvh_trace.comp.spv.h"
#include "cube_downsample.comp.spv.h"
#include "deferred.comp.spv.h"
#include "deferred_classify.comp.spv.h"
#include "dof_gather.comp.spv.h"
#include "encode.frag.spv.h"
#include "env_cube.comp.spv.h"
#include "env_prefilter.comp.spv.h"
#include "env_sampling_check.comp.spv.h"
#include "env_sphere_check.comp.spv.h"
#include "environment_check.comp.spv.h"
#include "exposure.comp.spv.h"
#include "fullscreen.vert.spv.h"
#include "gbuffer.frag.spv.h"
#include "gbuffer.vert.spv.h"
#include "lens_check.comp.spv.h"
#include "path_trace.comp.spv.h"
#include "random_check.comp.spv.h"
#include "render/passes/deferred.h"
#include "render/passes/encode.h"
#include "render/passes/pass.h"
#include "render/passes/path_trace.h"
#include "shared/bvh_trace.h"
#include "shared/cubemap.h"
#include "shared/deferred.h"
#include "shared/dof.h"
#include "shared/encode.h"
#include "shared/env_lighting.h"
#include "shared/environment_gpu.h"
#include "shared/exposure.h"
#include "shared/path_trace.h"
#include "shared/raster.h"
#include "shared/scene_gpu.h"
#include "shared/sky.h"
#include "shared/spec_constants.h"
#include "shared/textures.h"
#include "shared/wavefront.h"
#include "tonemap_check.comp.spv.h"
#include "wavefront_escape.comp.spv.h"
#include "wavefront_extend.comp.spv.h"
#include "wavefront_finish.comp.spv.h"
#include "wavefront_shade.comp.spv.h"
#include "wavefront_shadow.comp.spv.h"
#include "wavefront_start.comp.spv.h"

namespace {

using Layout = std::map<std::string, size_t>; // member name -> byte offset

// struct name -> member layout, from one SPIR-V module.
std::map<std::string, Layout> reflect(const uint32_t* words, size_t count) {
    constexpr uint32_t kOpName = 5, kOpMemberName = 6, kOpMemberDecorate = 72, kDecorationOffset = 35;
    std::map<uint32_t, std::string> names;
    std::map<uint32_t, std::map<uint32_t, std::string>> memberNames;
    std::map<uint32_t, std::map<uint32_t, size_t>> offsets;
    auto str = [](const uint32_t* w) { return std::string(reinterpret_cast<const char*>(w)); };
    for (size_t i = 5; i < count;) {
        const uint32_t op = words[i] & 0xFFFF, len = words[i] >> 16;
        if (len == 0 || i + len > count) break;
        const uint32_t* a = &words[i + 1];
        if (op == kOpName) names[a[0]] = str(a + 1);
        if (op == kOpMemberName) memberNames[a[0]][a[1]] = str(a + 2);
        if (op == kOpMemberDecorate && a[2] == kDecorationOffset) offsets[a[0]][a[1]] = a[3];
        i += len;
    }
    std::map<std::string, Layout> out;
    for (const auto& [id, members] : offsets)
        for (const auto& [index, offset] : members)
            out[names[id]][memberNames[id][index]] = offset;
    return out;
}

#define MEMBER(S, m)                                                                                                   \
    { #m, offsetof(penumbra::gpu::S, m) }
const std::map<std::string, Layout>& hostLayouts() {
    static const std::map<std::string, Layout> layouts = {
        {"SceneUniforms",
         {MEMBER(SceneUniforms, ambientSky), MEMBER(SceneUniforms, lightCount), MEMBER(SceneUniforms, ambientGround),
          MEMBER(SceneUniforms, pad0)}},
        {"RasterParams",
         {MEMBER(RasterParams, clipFromWorld), MEMBER(RasterParams, jitterNdc), MEMBER(RasterParams, eye),
          MEMBER(RasterParams, normalStrategy)}},
        {"EnvironmentGpu",
         {MEMBER(EnvironmentGpu, color), MEMBER(EnvironmentGpu, kind), MEMBER(EnvironmentGpu, intensity),
          MEMBER(EnvironmentGpu, cosRotation), MEMBER(EnvironmentGpu, sinRotation), MEMBER(EnvironmentGpu, pad0),
          MEMBER(EnvironmentGpu, sky)}},
        {"DeferredParams",
         {MEMBER(DeferredParams, worldFromClip), MEMBER(DeferredParams, eye), MEMBER(DeferredParams, brdf),
          MEMBER(DeferredParams, jitterNdc), MEMBER(DeferredParams, invSize), MEMBER(DeferredParams, size),
          MEMBER(DeferredParams, sampleIndex), MEMBER(DeferredParams, view), MEMBER(DeferredParams, focusDistance)}},
        {"DeferredTileListGpu",
         {MEMBER(DeferredTileListGpu, groupsX), MEMBER(DeferredTileListGpu, groupsY),
          MEMBER(DeferredTileListGpu, groupsZ), MEMBER(DeferredTileListGpu, pad0)}},
        {"DeferredClassifyParams",
         {MEMBER(DeferredClassifyParams, size), MEMBER(DeferredClassifyParams, tileCapacity),
          MEMBER(DeferredClassifyParams, pad0)}},
        {"EncodeParams", {MEMBER(EncodeParams, exposureScale), MEMBER(EncodeParams, width)}},
        {"ExposurePartialGpu", {MEMBER(ExposurePartialGpu, sumLog), MEMBER(ExposurePartialGpu, count)}},
        {"ExposureParams",
         {MEMBER(ExposureParams, pixels), MEMBER(ExposureParams, partials), MEMBER(ExposureParams, phase),
          MEMBER(ExposureParams, pad0)}},
        {"ExposureGpu",
         {MEMBER(ExposureGpu, ev), MEMBER(ExposureGpu, scale), MEMBER(ExposureGpu, logAverage),
          MEMBER(ExposureGpu, pixels)}},
        {"SkyGpu",
         {MEMBER(SkyGpu, zenith), MEMBER(SkyGpu, sunChord2Inner), MEMBER(SkyGpu, horizon),
          MEMBER(SkyGpu, sunChord2Outer), MEMBER(SkyGpu, ground), MEMBER(SkyGpu, horizonBlend), MEMBER(SkyGpu, toSun),
          MEMBER(SkyGpu, pad0), MEMBER(SkyGpu, sunRadiance), MEMBER(SkyGpu, pad1)}},
        {"BvhRayGpu",
         {MEMBER(BvhRayGpu, origin), MEMBER(BvhRayGpu, tMin), MEMBER(BvhRayGpu, direction), MEMBER(BvhRayGpu, tMax)}},
        {"BvhHitGpu",
         {MEMBER(BvhHitGpu, triangle), MEMBER(BvhHitGpu, t), MEMBER(BvhHitGpu, barycentrics),
          MEMBER(BvhHitGpu, flags)}},
        {"BvhTraceParams", {MEMBER(BvhTraceParams, rayCount), MEMBER(BvhTraceParams, anyHit)}},
        {"BvhTraceCounters", {MEMBER(BvhTraceCounters, stackOverflows)}},
        {"PrefilterParams",
         {MEMBER(PrefilterParams, size), MEMBER(PrefilterParams, roughness), MEMBER(PrefilterParams, sourceTexels),
          MEMBER(PrefilterParams, sourceLevels)}},
        {"EnvCubeParams",
         {MEMBER(EnvCubeParams, size), MEMBER(EnvCubeParams, samples), MEMBER(EnvCubeParams, pad0),
          MEMBER(EnvCubeParams, pad1)}},
        {"BrdfSurface",
         {MEMBER(BrdfSurface, baseColor), MEMBER(BrdfSurface, metallic), MEMBER(BrdfSurface, specularColor),
          MEMBER(BrdfSurface, roughness), MEMBER(BrdfSurface, specularWeight), MEMBER(BrdfSurface, model),
          MEMBER(BrdfSurface, energyBoost)}},
        {"RandomCheckCase",
         {MEMBER(RandomCheckCase, seed), MEMBER(RandomCheckCase, pixel), MEMBER(RandomCheckCase, sampleIndex),
          MEMBER(RandomCheckCase, group), MEMBER(RandomCheckCase, r), MEMBER(RandomCheckCase, weight),
          MEMBER(RandomCheckCase, sobol)}},
        {"TonemapCheckCase",
         {MEMBER(TonemapCheckCase, color), MEMBER(TonemapCheckCase, op), MEMBER(TonemapCheckCase, mapped)}},
        {"BrdfSamplingCase",
         {MEMBER(BrdfSamplingCase, surface), MEMBER(BrdfSamplingCase, n), MEMBER(BrdfSamplingCase, v),
          MEMBER(BrdfSamplingCase, u), MEMBER(BrdfSamplingCase, l), MEMBER(BrdfSamplingCase, pdf)}},
        {"AliasEntry",
         {MEMBER(AliasEntry, threshold), MEMBER(AliasEntry, alias), MEMBER(AliasEntry, pdf), MEMBER(AliasEntry, pad0)}},
        {"EnvSamplingCase",
         {MEMBER(EnvSamplingCase, u), MEMBER(EnvSamplingCase, width), MEMBER(EnvSamplingCase, height),
          MEMBER(EnvSamplingCase, direction), MEMBER(EnvSamplingCase, pdf)}},
        {"EnvSphereCase",
         {MEMBER(EnvSphereCase, u), MEMBER(EnvSphereCase, subdivisions), MEMBER(EnvSphereCase, probe),
          MEMBER(EnvSphereCase, probeTriangle), MEMBER(EnvSphereCase, direction), MEMBER(EnvSphereCase, pdf),
          MEMBER(EnvSphereCase, probePdf)}},
        {"PathTraceParams",
         {MEMBER(PathTraceParams, camera), MEMBER(PathTraceParams, size), MEMBER(PathTraceParams, sampleIndex),
          MEMBER(PathTraceParams, seed), MEMBER(PathTraceParams, maxDepth), MEMBER(PathTraceParams, rouletteDepth),
          MEMBER(PathTraceParams, jitterNdc), MEMBER(PathTraceParams, envTableSize),
          MEMBER(PathTraceParams, radianceClamp), MEMBER(PathTraceParams, emitterCount)}},
        {"DofParams",
         {MEMBER(DofParams, camera), MEMBER(DofParams, size), MEMBER(DofParams, phase), MEMBER(DofParams, scale)}},
        {"WavefrontParams", {MEMBER(WavefrontParams, size),          MEMBER(WavefrontParams, sampleIndex),
                             MEMBER(WavefrontParams, seed),          MEMBER(WavefrontParams, maxDepth),
                             MEMBER(WavefrontParams, rouletteDepth), MEMBER(WavefrontParams, jitterNdc),
                             MEMBER(WavefrontParams, envTableSize),  MEMBER(WavefrontParams, radianceClamp),
                             MEMBER(WavefrontParams, emitterCount),  MEMBER(WavefrontParams, depth),
                             MEMBER(WavefrontParams, pathBase),      MEMBER(WavefrontParams, pathCount),
                             MEMBER(WavefrontParams, capacity),      MEMBER(WavefrontParams, shadowSlots),
                             MEMBER(WavefrontParams, kernel),        MEMBER(WavefrontParams, stripePixels),
                             MEMBER(WavefrontParams, batch),         MEMBER(WavefrontParams, pad0),
                             MEMBER(WavefrontParams, pad1),          MEMBER(WavefrontParams, pad2),
                             MEMBER(WavefrontParams, pad3)}},
        {"WavefrontStartParams",
         {MEMBER(WavefrontStartParams, camera), MEMBER(WavefrontStartParams, size),
          MEMBER(WavefrontStartParams, sampleIndex), MEMBER(WavefrontStartParams, seed),
          MEMBER(WavefrontStartParams, jitterNdc), MEMBER(WavefrontStartParams, pathBase),
          MEMBER(WavefrontStartParams, pathCount), MEMBER(WavefrontStartParams, maxDepth),
          MEMBER(WavefrontStartParams, capacity), MEMBER(WavefrontStartParams, stripePixels),
          MEMBER(WavefrontStartParams, batch)}},
        {"QueueHeadGpu",
         {MEMBER(QueueHeadGpu, groupsX), MEMBER(QueueHeadGpu, groupsY), MEMBER(QueueHeadGpu, groupsZ),
          MEMBER(QueueHeadGpu, count)}},
        {"KernelStatsGpu",
         {MEMBER(KernelStatsGpu, dispatches), MEMBER(KernelStatsGpu, itemsLow), MEMBER(KernelStatsGpu, itemsHigh),
          MEMBER(KernelStatsGpu, lanesLow), MEMBER(KernelStatsGpu, lanesHigh), MEMBER(KernelStatsGpu, pad0),
          MEMBER(KernelStatsGpu, pad1), MEMBER(KernelStatsGpu, pad2)}},
        {"PathCountersGpu",
         {MEMBER(PathCountersGpu, rays), MEMBER(PathCountersGpu, nodeVisits), MEMBER(PathCountersGpu, interactions),
          MEMBER(PathCountersGpu, rejected)}},
        {"LensCameraGpu",
         {MEMBER(LensCameraGpu, position), MEMBER(LensCameraGpu, apertureRadius), MEMBER(LensCameraGpu, right),
          MEMBER(LensCameraGpu, focusDistance), MEMBER(LensCameraGpu, up), MEMBER(LensCameraGpu, tanHalfFovY),
          MEMBER(LensCameraGpu, forward), MEMBER(LensCameraGpu, aspect), MEMBER(LensCameraGpu, blades),
          MEMBER(LensCameraGpu, bladeRotation), MEMBER(LensCameraGpu, pad0), MEMBER(LensCameraGpu, pad1)}},
        {"LensCheckCase",
         {MEMBER(LensCheckCase, camera), MEMBER(LensCheckCase, ndc), MEMBER(LensCheckCase, u),
          MEMBER(LensCheckCase, origin), MEMBER(LensCheckCase, direction)}},
        {"BrdfCheckCase",
         {MEMBER(BrdfCheckCase, surface), MEMBER(BrdfCheckCase, n), MEMBER(BrdfCheckCase, v), MEMBER(BrdfCheckCase, l),
          MEMBER(BrdfCheckCase, f)}},
    };
    return layouts;
}
#undef MEMBER

#define SPIRV(x)                                                                                                       \
    { #x, x, sizeof(x) / 4 }
struct Module {
    const char* name;
    const uint32_t* words;
    size_t count;
};
const Module kModules[] = {SPIRV(kSpirv_gbuffer_vert),           SPIRV(kSpirv_gbuffer_frag),
                           SPIRV(kSpirv_deferred_comp),          SPIRV(kSpirv_deferred_classify_comp),
                           SPIRV(kSpirv_fullscreen_vert),        SPIRV(kSpirv_encode_frag),
                           SPIRV(kSpirv_environment_check_comp), SPIRV(kSpirv_bvh_trace_comp),
                           SPIRV(kSpirv_brdf_check_comp),        SPIRV(kSpirv_env_cube_comp),
                           SPIRV(kSpirv_cube_downsample_comp),   SPIRV(kSpirv_env_prefilter_comp),
                           SPIRV(kSpirv_lens_check_comp),        SPIRV(kSpirv_env_sampling_check_comp),
                           SPIRV(kSpirv_env_sphere_check_comp),  SPIRV(kSpirv_brdf_sampling_check_comp),
                           SPIRV(kSpirv_random_check_comp),      SPIRV(kSpirv_tonemap_check_comp),
                           SPIRV(kSpirv_path_trace_comp),        SPIRV(kSpirv_wavefront_start_comp),
                           SPIRV(kSpirv_wavefront_extend_comp),  SPIRV(kSpirv_wavefront_escape_comp),
                           SPIRV(kSpirv_wavefront_shade_comp),   SPIRV(kSpirv_wavefront_shadow_comp),
                           SPIRV(kSpirv_wavefront_finish_comp),  SPIRV(kSpirv_dof_gather_comp),
                           SPIRV(kSpirv_exposure_comp)};
#undef SPIRV

} // namespace

TEST(StructLayout, ReflectedOffsetsMatchOffsetof) {
    std::map<std::string, int> seen;
    for (const Module& m : kModules) {
        ASSERT_EQ(m.words[0], 0x07230203u) << m.name << " is not SPIR-V";
        for (const auto& [name, layout] : reflect(m.words, m.count)) {
            auto host = hostLayouts().find(name);
            if (host == hostLayouts().end()) continue; // a block wrapper, not a shared struct
            ++seen[name];
            EXPECT_EQ(layout, host->second) << name << " in " << m.name << " differs from the C++ layout";
        }
    }
    for (const auto& [name, layout] : hostLayouts()) {
        EXPECT_GT(seen[name], 0) << name << " is used by no shader: nothing checks its layout";
        std::printf("%s: checked in %d shader(s), %zu members\n", name.c_str(), seen[name], layout.size());
    }
}

TEST(StructLayout, ReflectionSeesADeliberateMismatch) {
    // The same comparison must fail when a host offset is wrong.
    auto layouts = reflect(kSpirv_deferred_comp, sizeof(kSpirv_deferred_comp) / 4);
    Layout wrong = hostLayouts().at("SceneUniforms");
    wrong["ambientGround"] = 12; // where a member that overlapped lightCount would be
    EXPECT_NE(layouts.at("SceneUniforms"), wrong);
    EXPECT_EQ(layouts.at("SceneUniforms").at("ambientGround"), 16u);
}

namespace {

using SpecIds = std::map<std::string, uint32_t>; // specialisation constant name -> SpecId

// Every SpecId decoration of one SPIR-V module, by the decorated constant's name.
SpecIds reflectSpecIds(const uint32_t* words, size_t count) {
    constexpr uint32_t kOpName = 5, kOpDecorate = 71, kDecorationSpecId = 1;
    std::map<uint32_t, std::string> names;
    std::map<uint32_t, uint32_t> ids;
    for (size_t i = 5; i < count;) {
        const uint32_t op = words[i] & 0xFFFF, len = words[i] >> 16;
        if (len == 0 || i + len > count) break;
        const uint32_t* a = &words[i + 1];
        if (op == kOpName) names[a[0]] = reinterpret_cast<const char*>(a + 1);
        if (op == kOpDecorate && a[1] == kDecorationSpecId) ids[a[0]] = a[2];
        i += len;
    }
    SpecIds out;
    for (const auto& [id, spec] : ids)
        out[names[id]] = spec;
    return out;
}

// The ids a pass sets, as the C++ side builds them.
std::set<uint32_t> idsOf(const std::vector<penumbra::vk::SpecConstant>& constants) {
    std::set<uint32_t> out;
    for (const penumbra::vk::SpecConstant& c : constants)
        EXPECT_TRUE(out.insert(c.id).second) << "id " << c.id << " set twice";
    return out;
}

std::set<uint32_t> idsOf(const SpecIds& ids) {
    std::set<uint32_t> out;
    for (const auto& [name, id] : ids)
        out.insert(id);
    return out;
}

} // namespace

// Each shader's constant_id decorations are the ids shared/spec_constants.h names, under the
// constants' own names, and the passes set exactly those ids.
TEST(StructLayout, SpecConstantIdsMatchTheSharedNames) {
    using namespace penumbra;
    const SpecIds material = {{"kBaseColorClasses", gpu::kSpecBaseColorClasses},
                              {"kEmissiveClasses", gpu::kSpecEmissiveClasses},
                              {"kNormalClasses", gpu::kSpecNormalClasses},
                              {"kMetallicRoughnessClasses", gpu::kSpecMetallicRoughnessClasses},
                              {"kAnyAlphaMask", gpu::kSpecAnyAlphaMask},
                              {"kAnyPattern", gpu::kSpecAnyPattern}};
    SpecIds path = material;
    path.insert({{"kBrdfModel", gpu::kSpecPathBrdfModel},
                 {"kNormalStrategy", gpu::kSpecPathNormalStrategy},
                 {"kFromGBuffer", gpu::kSpecPathFromGBuffer},
                 {"kEnvSampling", gpu::kSpecPathEnvSampling},
                 {"kEnvSphereN", gpu::kSpecPathEnvSphereN},
                 {"kSampling", gpu::kSpecPathSampling},
                 {"kEnergyCompensation", gpu::kSpecPathEnergyCompensation},
                 {"kPunctualLights", gpu::kSpecPathPunctualLights},
                 {"kEmitterSampling", gpu::kSpecPathEmitterSampling},
                 {"kThinLens", gpu::kSpecPathThinLens},
                 {"kSobol", gpu::kSpecPathSobol},
                 {"kEnvironmentKind", gpu::kSpecPathEnvironmentKind}});
    SpecIds wavefront = path;
    wavefront.insert({"kShadeKeys", gpu::kSpecWfShadeKeys});
    SpecIds shade = wavefront;
    shade.insert({"kShadeBits", gpu::kSpecWfShadeBits});
    const SpecIds deferred = {{"kView", gpu::kSpecDeferredView},
                              {"kBrdfModel", gpu::kSpecDeferredBrdfModel},
                              {"kEnvironmentLit", gpu::kSpecDeferredEnvironmentLit},
                              {"kEnergyCompensation", gpu::kSpecDeferredEnergyCompensation},
                              {"kSkybox", gpu::kSpecDeferredSkybox},
                              {"kLightCount", gpu::kSpecDeferredLightCount},
                              {"kLightKinds", gpu::kSpecDeferredLightKinds},
                              {"kFirstSample", gpu::kSpecDeferredFirstSample},
                              {"kTiles", gpu::kSpecDeferredTiles}};
    const SpecIds encode = {{"kMode", gpu::kSpecEncodeMode}, {"kTonemap", gpu::kSpecEncodeTonemap}};
    EXPECT_EQ(reflectSpecIds(kSpirv_path_trace_comp, sizeof(kSpirv_path_trace_comp) / 4), path);
    for (const Module& m : kModules) { // the wavefront's kernels: the path code's and their own
        const std::string name = m.name;
        if (name.find("wavefront_") == std::string::npos) continue;
        EXPECT_EQ(reflectSpecIds(m.words, m.count), name.find("_shade_") != std::string::npos ? shade : wavefront)
            << name;
    }
    EXPECT_EQ(reflectSpecIds(kSpirv_gbuffer_frag, sizeof(kSpirv_gbuffer_frag) / 4), material);
    EXPECT_EQ(reflectSpecIds(kSpirv_deferred_comp, sizeof(kSpirv_deferred_comp) / 4), deferred);
    EXPECT_EQ(idsOf(render::PathTracePass::constants({})), idsOf(path));
    EXPECT_EQ(idsOf(render::materialConstants({})), idsOf(material));
    EXPECT_EQ(idsOf(render::DeferredPass::constants({})), idsOf(deferred));
    EXPECT_EQ(reflectSpecIds(kSpirv_encode_frag, sizeof(kSpirv_encode_frag) / 4), encode);
    EXPECT_EQ(idsOf(render::EncodePass::constants({})), idsOf(encode));
    // The passes without specialisation constants have none in their shaders.
    const Module plain[] = {
        {"gbuffer.vert", kSpirv_gbuffer_vert, sizeof(kSpirv_gbuffer_vert) / 4},
        {"env_cube.comp", kSpirv_env_cube_comp, sizeof(kSpirv_env_cube_comp) / 4},
        {"deferred_classify.comp", kSpirv_deferred_classify_comp, sizeof(kSpirv_deferred_classify_comp) / 4},
        {"cube_downsample.comp", kSpirv_cube_downsample_comp, sizeof(kSpirv_cube_downsample_comp) / 4},
        {"env_prefilter.comp", kSpirv_env_prefilter_comp, sizeof(kSpirv_env_prefilter_comp) / 4},
        {"dof_gather.comp", kSpirv_dof_gather_comp, sizeof(kSpirv_dof_gather_comp) / 4}};
    for (const Module& m : plain)
        EXPECT_TRUE(reflectSpecIds(m.words, m.count).empty()) << m.name << " has specialisation constants";
}
