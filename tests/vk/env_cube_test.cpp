// The environment cube (render/passes/env_cube.h EnvCubePass, shaders/passes/env_cube.comp and
// cube_downsample.comp) against the CPU reference: every level-0 texel of every face equals
// penumbra::environmentRadiance (Penumbra's lat-long mapping, rotation, intensity) averaged
// over the same sub-texel directions, for OrientationLatLong.exr turned 30 degrees and for
// the procedural sky; and every texel of each further level is the mean of the 2x2 it covers.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "compute_device.h"
#include "penumbra/environment.h"
#include "render/environment_map.h"
#include "render/gpu_scene.h"
#include "render/passes/env_cube.h"
#include "shared/cubemap.h"
#include "vk/recorder.h"
#include "vk/upload.h"

using namespace penumbra;
using glm::vec3;

namespace {

struct CubeLevels {
    uint32_t size = 0;
    std::vector<std::vector<float>> levels; // level -> face-major rgba texels
};

Result<CubeLevels> buildAndRead(test::ComputeDevice& d, const Environment& env, uint32_t size, uint32_t& samples) {
    render::GpuScene scene;
    const gpu::EnvironmentGpu uniforms = render::environmentUniforms(env);
    const vk::BufferUpload parts[] = {
        {&uniforms, sizeof(uniforms), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, &scene.environment}};
    PENUMBRA_TRY(vk::uploadBuffers(*d.ctx, *d.alloc, d.submitter, parts));
    PENUMBRA_ASSIGN(scene.environmentMap, render::EnvironmentMap::upload(*d.ctx, *d.alloc, d.submitter, env));
    auto pass = render::EnvCubePass::create(render::PassContext{*d.ctx, VK_NULL_HANDLE}, {});
    PENUMBRA_TRY(pass);
    auto cube = render::EnvironmentCube::create(*d.ctx, *d.alloc, size);
    PENUMBRA_TRY(cube);
    samples = render::EnvCubePass::samplesFor(env, size);
    VkDeviceSize bytes = 0;
    for (uint32_t l = 0; l < cube->levels(); ++l)
        bytes += VkDeviceSize(std::max(size >> l, 1u)) * std::max(size >> l, 1u) * 6 * 16;
    auto readback = vk::Buffer::create(d.ctx->device(), *d.alloc, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                       vk::MemoryUsage::Readback);
    PENUMBRA_TRY(readback);
    std::vector<VkBufferImageCopy> regions;
    VkDeviceSize offset = 0;
    for (uint32_t l = 0; l < cube->levels(); ++l) {
        const uint32_t s = std::max(size >> l, 1u);
        VkBufferImageCopy r{};
        r.bufferOffset = offset;
        r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 6};
        r.imageExtent = {s, s, 1};
        regions.push_back(r);
        offset += VkDeviceSize(s) * s * 6 * 16;
    }
    PENUMBRA_TRY(vk::recordAndWait(*d.ctx, d.submitter, [&](vk::Recorder& rec) {
        pass->record(rec, scene.environment, scene.environmentMap, *cube, samples);
        rec.copy(cube->image(), *readback, regions);
        rec.require(vk::Use::of(*readback, vk::use::kHostRead));
    }));
    CubeLevels out;
    out.size = size;
    const float* p = static_cast<const float*>(readback->mapped());
    for (uint32_t l = 0; l < cube->levels(); ++l) {
        const size_t n = size_t(std::max(size >> l, 1u)) * std::max(size >> l, 1u) * 6 * 4;
        out.levels.emplace_back(p, p + n);
        p += n;
    }
    return out;
}

// Worst |GPU - CPU| / max(scale, |CPU|) over level 0, the CPU averaging the same directions.
double worstLevel0Error(const CubeLevels& c, const Environment& env, uint32_t samples, double scale) {
    double worst = 0.0;
    const uint32_t n = c.size;
    for (uint32_t f = 0; f < 6; ++f)
        for (uint32_t y = 0; y < n; ++y)
            for (uint32_t x = 0; x < n; ++x) {
                glm::dvec3 sum(0.0);
                for (uint32_t j = 0; j < samples; ++j)
                    for (uint32_t i = 0; i < samples; ++i) {
                        const glm::vec2 st =
                            (glm::vec2(float(x), float(y)) + (glm::vec2(float(i), float(j)) + 0.5f) / float(samples)) /
                            float(n);
                        sum += glm::dvec3(environmentRadiance(env, glm::normalize(gpu::cubeDirection(f, st))));
                    }
                const glm::dvec3 want = sum / double(samples * samples);
                const float* g = &c.levels[0][((size_t(f) * n + y) * n + x) * 4];
                const double err = glm::length(glm::dvec3(g[0], g[1], g[2]) - want);
                worst = std::max(worst, err / std::max(scale, glm::length(want)));
            }
    return worst;
}

// Worst relative difference between each texel of levels 1.. and the mean of its 2x2.
double worstMipError(const CubeLevels& c) {
    double worst = 0.0;
    for (size_t l = 1; l < c.levels.size(); ++l) {
        const uint32_t n = std::max(c.size >> l, 1u), m = std::max(c.size >> (l - 1), 1u);
        for (uint32_t f = 0; f < 6; ++f)
            for (uint32_t y = 0; y < n; ++y)
                for (uint32_t x = 0; x < n; ++x)
                    for (int k = 0; k < 3; ++k) {
                        double mean = 0.0;
                        for (uint32_t dy = 0; dy < 2; ++dy)
                            for (uint32_t dx = 0; dx < 2; ++dx)
                                mean += c.levels[l - 1][((size_t(f) * m + 2 * y + dy) * m + 2 * x + dx) * 4 + k];
                        mean *= 0.25;
                        const double got = c.levels[l][((size_t(f) * n + y) * n + x) * 4 + k];
                        worst = std::max(worst, std::abs(got - mean) / std::max(1e-3, std::abs(mean)));
                    }
    }
    return worst;
}

} // namespace

TEST(EnvCube, OrientationMapThroughTheCubeMatchesTheLatLongFormula) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    {
        auto load = loadLatLongMap(PENUMBRA_TEST_DATA_DIR "/env/OrientationLatLong.exr");
        ASSERT_TRUE(load) << load.error().message;
        Environment env = load->environment;
        env.rotationDegrees = 30.0f;
        env.intensity = 2.0f;
        uint32_t samples = 0;
        auto cube = buildAndRead(*d, env, 64, samples);
        ASSERT_TRUE(cube) << cube.error().message;
        const double level0 = worstLevel0Error(*cube, env, samples, 0.1), mips = worstMipError(*cube);
        std::printf("orientation map (%ux%u) in a 64-texel cube, %u x %u samples per texel: worst level-0 error %.2e "
                    "(relative, floor 0.1), worst mip error %.2e, %zu levels\n",
                    env.map->width, env.map->height, samples, samples, level0, mips, cube->levels.size());
        EXPECT_GT(samples, 1u) << "the map is wider than 4 faces: supersampled";
        EXPECT_LT(level0, 1e-3);
        EXPECT_LT(mips, 1e-5);
        EXPECT_EQ(cube->levels.size(), 7u);
    }
    EXPECT_TRUE(test::noValidationMessagesSince(d->ctx->validationLog(), before));
}

TEST(EnvCube, SkyThroughTheCubeMatchesTheCpuSky) {
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    {
        Environment env;
        env.kind = EnvironmentKind::Sky;
        env.sky.toSun = glm::normalize(vec3(0.3f, 0.4f, -1.0f));
        env.sky.sunRadiusDegrees = 4.0f;
        env.intensity = 1.5f;
        uint32_t samples = 0;
        auto cube = buildAndRead(*d, env, 32, samples);
        ASSERT_TRUE(cube) << cube.error().message;
        const double level0 = worstLevel0Error(*cube, env, samples, 1.0), mips = worstMipError(*cube);
        std::printf("sky in a 32-texel cube, %u x %u samples: worst level-0 error %.2e, worst mip error %.2e\n",
                    samples, samples, level0, mips);
        EXPECT_LT(level0, 1e-3);
        EXPECT_LT(mips, 1e-5);
    }
    EXPECT_TRUE(test::noValidationMessagesSince(d->ctx->validationLog(), before));
}
