// The thin-lens camera (shared/lens.h): rays from anywhere on the aperture meet at the
// focal plane, the centre ray follows the axis, aperture 0 is the pinhole to the bit, and
// both apertures (disc and n-gon) are sampled uniformly (chi-square over cells of exactly
// known area).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "chi_square.h"
#include "shared/lens.h"
#include "test_util.h"

using namespace penumbra;
using gpu::LensCameraGpu;

namespace {

LensCameraGpu camera(float aperture, uint32_t blades = 0) {
    LensCameraGpu c{};
    c.position = {120.0f, 30.0f, -400.0f}; // far from the origin: no cancellation allowed
    c.forward = glm::normalize(glm::vec3(0.3f, -0.2f, -1.0f));
    c.right = glm::normalize(glm::cross(c.forward, glm::vec3(0, 1, 0)));
    c.up = glm::cross(c.right, c.forward);
    c.apertureRadius = aperture;
    c.focusDistance = 7.3f;
    c.tanHalfFovY = std::tan(0.4f);
    c.aspect = 16.0f / 9.0f;
    c.blades = blades;
    c.bladeRotation = 0.3f;
    return c;
}

// Where the ray meets the focal plane (through position + focusDistance forward, normal forward).
glm::vec3 onFocalPlane(const LensCameraGpu& c, glm::vec3 o, glm::vec3 d) {
    const glm::vec3 planePoint = c.position + c.focusDistance * c.forward;
    const float t = glm::dot(planePoint - o, c.forward) / glm::dot(d, c.forward);
    return o + t * d;
}

// Chi-square of samples over a 16 x 16 grid on [-1, 1]^2, on the cells entirely inside the
// shape (`inside` tests a point), whose expected share is their area over the shape's.
test::ChiSquareResult gridChiSquare(const std::vector<glm::vec2>& samples, double shapeArea,
                                    bool (*inside)(glm::vec2, const LensCameraGpu&), const LensCameraGpu& cam) {
    constexpr int kGrid = 16;
    const double cell = 2.0 / kGrid;
    std::vector<double> observed, expected;
    double insideShare = 0, inCells = 0;
    std::vector<int> index(kGrid * kGrid, -1);
    for (int y = 0; y < kGrid; ++y)
        for (int x = 0; x < kGrid; ++x) {
            const glm::vec2 lo(-1.0 + x * cell, -1.0 + y * cell);
            const bool full = inside(lo, cam) && inside(lo + glm::vec2(cell, 0), cam) &&
                              inside(lo + glm::vec2(0, cell), cam) && inside(lo + glm::vec2(cell, cell), cam);
            if (!full) continue; // convex shapes: all four corners inside means the whole cell is
            index[y * kGrid + x] = int(observed.size());
            observed.push_back(0);
            expected.push_back(cell * cell / shapeArea * double(samples.size()));
            insideShare += cell * cell / shapeArea;
        }
    for (const glm::vec2& p : samples) {
        const int x = int(std::floor((p.x + 1.0) / cell)), y = int(std::floor((p.y + 1.0) / cell));
        if (x < 0 || y < 0 || x >= kGrid || y >= kGrid || index[y * kGrid + x] < 0) continue;
        observed[index[y * kGrid + x]] += 1;
        inCells += 1;
    }
    // The rest of the shape (cells it cuts) as one more cell.
    observed.push_back(double(samples.size()) - inCells);
    expected.push_back((1.0 - insideShare) * double(samples.size()));
    return test::chiSquare(observed, expected);
}

bool inDisc(glm::vec2 p, const LensCameraGpu&) {
    return glm::dot(p, p) <= 1.0f;
}

bool inPolygon(glm::vec2 p, const LensCameraGpu& c) {
    for (uint32_t k = 0; k < c.blades; ++k) {
        const float a0 = c.bladeRotation + 2.0f * gpu::kLensPi * float(k) / float(c.blades);
        const float a1 = c.bladeRotation + 2.0f * gpu::kLensPi * float(k + 1) / float(c.blades);
        const glm::vec2 e0(std::cos(a0), std::sin(a0)), e1(std::cos(a1), std::sin(a1));
        const glm::vec2 edge = e1 - e0, rel = p - e0;
        if (edge.x * rel.y - edge.y * rel.x < -1e-6f) return false; // right of a counter-clockwise edge
    }
    return true;
}

} // namespace

TEST(Lens, RaysFromTheLensMeetAtTheFocalPlane) {
    test::TestRng rng{7};
    for (uint32_t blades : {0u, 6u}) {
        const LensCameraGpu c = camera(0.08f, blades);
        double worst = 0, spread = 0;
        for (int pixel = 0; pixel < 64; ++pixel) {
            const glm::vec2 ndc(rng.uniform() * 2 - 1, rng.uniform() * 2 - 1);
            glm::vec3 o, d;
            gpu::lensRay(camera(0.0f), ndc, {0.5f, 0.5f}, o, d);
            const glm::vec3 target = onFocalPlane(c, o, d);
            for (int s = 0; s < 64; ++s) {
                gpu::lensRay(c, ndc, {rng.uniform(), rng.uniform()}, o, d);
                EXPECT_NEAR(glm::length(d), 1.0f, 1e-6f);
                worst = std::max(worst, double(glm::length(onFocalPlane(c, o, d) - target)));
                spread = std::max(spread, double(glm::length(o - c.position)));
            }
        }
        std::printf("blades %u: worst distance from the pinhole's focal point %.2e m; origins up to %.4f m off "
                    "the centre\n",
                    blades, worst, spread);
        EXPECT_LT(worst, 1e-4);
        EXPECT_GT(spread, 0.07) << "the origins must cover the aperture";
        EXPECT_LE(spread, 0.08 * (1 + 1e-5));
    }
}

TEST(Lens, TheCentreRayFollowsTheAxis) {
    const LensCameraGpu c = camera(0.05f);
    glm::vec3 o, d;
    gpu::lensRay(c, {0.0f, 0.0f}, {0.5f, 0.5f}, o, d); // the disc's centre
    EXPECT_EQ(o, c.position);
    EXPECT_LT(glm::length(d - c.forward), 1e-6f);
}

TEST(Lens, ApertureZeroIsThePinholeToTheBit) {
    test::TestRng rng{3};
    const LensCameraGpu pinhole = camera(0.0f), hexagon = camera(0.0f, 6);
    for (int i = 0; i < 1000; ++i) {
        const glm::vec2 ndc(rng.uniform() * 2 - 1, rng.uniform() * 2 - 1);
        const glm::vec3 expected = glm::normalize(gpu::focalOffset(pinhole, ndc));
        for (const LensCameraGpu* c : {&pinhole, &hexagon}) {
            glm::vec3 o, d;
            gpu::lensRay(*c, ndc, {rng.uniform(), rng.uniform()}, o, d);
            ASSERT_EQ(o, pinhole.position);
            ASSERT_EQ(d, expected);
        }
    }
}

TEST(Lens, TheDiscIsSampledUniformly) {
    test::TestRng rng{11};
    std::vector<glm::vec2> samples;
    for (int i = 0; i < 200000; ++i)
        samples.push_back(gpu::concentricDisc({rng.uniform(), rng.uniform()}));
    for (const glm::vec2& p : samples)
        ASSERT_LE(glm::dot(p, p), 1.0f + 1e-6f);
    const test::ChiSquareResult r = gridChiSquare(samples, gpu::kLensPi, inDisc, camera(1.0f));
    std::printf("disc: chi-square %.1f with %d degrees of freedom, p = %.3f\n", r.statistic, r.degreesOfFreedom,
                r.pValue);
    EXPECT_GT(r.pValue, 1e-3);
}

TEST(Lens, RegularPolygonsAreSampledUniformly) {
    for (uint32_t n : {3u, 6u, 9u}) {
        const LensCameraGpu c = camera(1.0f, n);
        test::TestRng rng{n};
        std::vector<glm::vec2> samples;
        for (int i = 0; i < 200000; ++i)
            samples.push_back(gpu::regularPolygon({rng.uniform(), rng.uniform()}, n, c.bladeRotation));
        for (const glm::vec2& p : samples)
            ASSERT_TRUE(inPolygon(p, c)) << p.x << "," << p.y;
        const double area = 0.5 * n * std::sin(2.0 * gpu::kLensPi / n); // circumradius 1
        const test::ChiSquareResult r = gridChiSquare(samples, area, inPolygon, c);
        std::printf("%u-gon: chi-square %.1f with %d degrees of freedom, p = %.3f\n", n, r.statistic,
                    r.degreesOfFreedom, r.pValue);
        EXPECT_GT(r.pValue, 1e-3);
    }
}

TEST(Lens, ChiSquareRejectsABiasedSampler) {
    // The same test on a disc sampler that crowds the centre (r = u instead of sqrt u).
    test::TestRng rng{5};
    std::vector<glm::vec2> samples;
    for (int i = 0; i < 200000; ++i) {
        const float r = rng.uniform(), phi = 2.0f * gpu::kLensPi * rng.uniform();
        samples.push_back(r * glm::vec2(std::cos(phi), std::sin(phi)));
    }
    EXPECT_LT(gridChiSquare(samples, gpu::kLensPi, inDisc, camera(1.0f)).pValue, 1e-6);
}
