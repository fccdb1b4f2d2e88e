// The output encodings on a linear ramp: a screen-filling Lambert quad whose vertex colours
// run from 0 at the left edge to 1 at the right, under a uniform ambient of radiance 1, so
// pixel x holds linear radiance (x + 1/2) / width. Every encoding sees the same radiance
// (the renders' means agree to the bit) and is compared with its formula and the others.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

constexpr uint32_t kWidth = 256, kHeight = 8;

Scene ramp() {
    Scene s;
    Mesh quad;
    quad.positions = {{-1, 1, 0}, {1, 1, 0}, {-1, -1, 0}, {1, -1, 0}};
    quad.normals.assign(4, glm::vec3(0, 0, 1));
    quad.colors = {glm::vec4(0, 0, 0, 1), glm::vec4(1), glm::vec4(0, 0, 0, 1), glm::vec4(1)};
    quad.indices = {0, 2, 1, 1, 2, 3};
    s.meshes = {quad};
    s.instances = {{0, glm::mat4(1.0f)}};
    Material m;
    m.baseColorFactor = glm::vec4(1.0f);
    m.metallicFactor = 0.0f;
    m.specularFactor = 0.0f; // pure Lambert: L = base colour x ambient radiance
    s.materials = {m};
    Camera c; // the quad [-1, 1]^2 fills the view exactly; the image is wider than tall
    c.position = {0, 0, 1};
    c.target = {0, 0, 0};
    c.yFov = 2.0f * std::atan(float(kHeight) / float(kWidth));
    s.cameras = {c};
    // Squash the quad vertically to the image's aspect, so it still fills the view.
    s.instances[0].worldFromLocal[1][1] = float(kHeight) / float(kWidth);
    s.ambient = {glm::vec3(1.0f), glm::vec3(1.0f)};
    return s;
}

RenderOutput render(OutputEncoding e) {
    RenderSettings s;
    s.width = kWidth;
    s.height = kHeight;
    s.encoding = e;
    auto out = test::renderer().render(ramp(), s);
    EXPECT_TRUE(out) << out.error().message;
    return out ? std::move(*out) : RenderOutput{};
}

double srgbExact(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

double pow22(double x) {
    return std::pow(std::clamp(x, 0.0, 1.0), 1.0 / 2.2);
}

class Encoding : public test::GpuTest {};

} // namespace

TEST_F(Encoding, TheRampIsLinear) {
    const RenderOutput out = render(OutputEncoding::Linear);
    double worst = 0;
    for (uint32_t y = 0; y < kHeight; ++y)
        for (uint32_t x = 0; x < kWidth; ++x)
            worst = std::max(worst, std::fabs(out.mean.at(x, y)[0] - (x + 0.5) / kWidth));
    std::printf("ramp: worst deviation from (x + 1/2) / width %.2e\n", worst);
    EXPECT_LT(worst, 1e-5);
}

TEST_F(Encoding, SrgbFramebufferAndSrgbExactAgreeWithinOneCode) {
    const RenderOutput fb = render(OutputEncoding::SrgbFramebuffer), exact = render(OutputEncoding::SrgbExact);
    int worst = 0, worstFormula = 0;
    for (size_t p = 0; p < fb.display.pixelCount(); ++p)
        for (int c = 0; c < 3; ++c) {
            const size_t i = p * 4 + c;
            ASSERT_EQ(fb.mean.pixels[i], exact.mean.pixels[i]) << "both encode the same radiance";
            worst = std::max(worst, std::abs(int(fb.display.pixels[i]) - int(exact.display.pixels[i])));
            const int formula = int(std::lround(255.0 * srgbExact(exact.mean.pixels[i])));
            worstFormula = std::max(worstFormula, std::abs(formula - int(exact.display.pixels[i])));
        }
    std::printf("srgb-framebuffer vs srgb-exact: worst %d codes; srgb-exact vs the formula: worst %d\n", worst,
                worstFormula);
    EXPECT_LE(worst, 1);
    EXPECT_LE(worstFormula, 1);
}

TEST_F(Encoding, Pow22DiffersFromSrgbByTheCurvesDifference) {
    const RenderOutput pow = render(OutputEncoding::Pow22), exact = render(OutputEncoding::SrgbExact);
    int worst = 0;
    double largestGap = 0, gapAt = 0;
    for (size_t p = 0; p < pow.display.pixelCount(); ++p) {
        const size_t i = p * 4;
        const double L = exact.mean.pixels[i];
        const double analytic = 255.0 * (pow22(L) - srgbExact(L)); // in codes, unrounded
        const int measured = int(pow.display.pixels[i]) - int(exact.display.pixels[i]);
        // Each side rounds to the nearest code: the measured difference is within 1 of the analytic one.
        worst = std::max(worst, int(std::ceil(std::fabs(measured - analytic) - 1e-9)));
        if (std::fabs(analytic) > std::fabs(largestGap)) largestGap = analytic, gapAt = L;
    }
    std::printf("pow22 - srgb-exact: worst %d codes from the curves' difference; the curves differ most, by %.2f "
                "codes, at L = %.4f\n",
                worst, largestGap, gapAt);
    EXPECT_LE(worst, 1);
    EXPECT_GT(std::fabs(largestGap), 3.0) << "the ramp must reach where the routes differ";
}
