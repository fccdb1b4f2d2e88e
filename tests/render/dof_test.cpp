// Depth of field against the thin-lens formula (shared/dof.h): an edge on the focal plane
// stays sharp, an edge off it is blurred to the circle of confusion's width, a six-bladed
// aperture gives a bokeh with six corners and a round one none, focus-at finds the surface
// under a pixel; the G-buffer gather approximation is held to the same edge checks. Scenes
// are emitters and black surfaces without lights or environment, so a pixel is exactly the
// fraction of its lens rays that meet the emitter.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include <gtest/gtest.h>

#include "gpu_test.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"

using namespace penumbra;

namespace {

constexpr double kPi = 3.14159265358979;

Mesh quad(glm::vec2 lo, glm::vec2 hi, float z, uint32_t material) {
    Mesh m;
    m.positions = {{lo.x, lo.y, z}, {hi.x, lo.y, z}, {lo.x, hi.y, z}, {hi.x, hi.y, z}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 1, 3, 2};
    m.material = material;
    return m;
}

Material emitter() {
    Material m;
    m.baseColorFactor = glm::vec4(0, 0, 0, 1);
    m.specularFactor = 0.0f;
    m.emissiveFactor = glm::vec3(1.0f);
    return m;
}

Material black() {
    Material m;
    m.baseColorFactor = glm::vec4(0, 0, 0, 1);
    m.specularFactor = 0.0f;
    return m;
}

constexpr float kYFov = 0.8f;
constexpr float kPlaneDepth = 4.0f;

// At the origin, looking down -z.
Camera cameraAtTheOrigin() {
    Camera c;
    c.position = {0, 0, 0};
    c.target = {0, 0, -1};
    c.yFov = kYFov;
    return c;
}

// A plane at depth 4 facing the camera: emitting left of x = 0, black right of it.
Scene edgeScene() {
    Scene s;
    s.meshes = {quad({-20, -20}, {0, 20}, -kPlaneDepth, 0), quad({0, -20}, {20, 20}, -kPlaneDepth, 1)};
    s.instances = {{0, glm::mat4(1.0f)}, {1, glm::mat4(1.0f)}};
    s.materials = {emitter(), black()};
    s.cameras = {cameraAtTheOrigin()};
    return s;
}

RenderSettings lensSettings(uint32_t w, uint32_t h, uint32_t spp, float aperture, float focus) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.spp = spp;
    s.quality = Quality::Reference;
    s.maxDepth = 1;
    s.encoding = OutputEncoding::Linear;
    s.apertureRadius = aperture;
    s.focusDistance = focus;
    return s;
}

RenderOutput render(const Scene& scene, const RenderSettings& s, const char* png = nullptr) {
    auto out = test::renderer().render(scene, s);
    EXPECT_TRUE(out) << out.error().message;
    if (!out) return {};
    if (png) (void)writePng(std::string(PENUMBRA_TEST_OUTPUT_DIR) + "/" + png, out->display);
    return std::move(*out);
}

// The mean over rows of each column's green radiance.
std::vector<double> columnProfile(const ImageF& img) {
    std::vector<double> p(img.width, 0.0);
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = 0; x < img.width; ++x)
            p[x] += img.at(x, y)[1] / double(img.height);
    return p;
}

// Where a falling profile first drops below `level`, between pixel centres by linear
// interpolation (pixel x's centre is at x + 0.5).
double crossing(const std::vector<double>& p, double level) {
    for (size_t x = 1; x < p.size(); ++x)
        if (p[x] < level && p[x - 1] >= level) return double(x - 1) + 0.5 + (p[x - 1] - level) / (p[x - 1] - p[x]);
    return -1.0;
}

double edgeWidth(const std::vector<double>& p) {
    return crossing(p, 0.1) - crossing(p, 0.9);
}

// 10-90% width of an edge seen through a uniform disc of radius r pixels and a one-pixel box
// (the pixel filter): the disc's edge-spread function convolved with the box, numerically.
double predictedWidth(double r) {
    auto disc = [r](double x) { // share of the disc left of x
        if (x <= -r) return 0.0;
        if (x >= r) return 1.0;
        return (r * r * std::acos(-x / r) + x * std::sqrt(r * r - x * x)) / (kPi * r * r);
    };
    auto blurred = [&](double x) {
        double sum = 0;
        const int n = 256;
        for (int i = 0; i < n; ++i)
            sum += disc(x - 0.5 + (i + 0.5) / n);
        return sum / n;
    };
    auto solve = [&](double level) {
        double lo = -r - 1, hi = r + 1;
        for (int i = 0; i < 80; ++i) {
            const double mid = 0.5 * (lo + hi);
            (blurred(mid) < level ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
    };
    return solve(0.9) - solve(0.1);
}

// The thin-lens circle of confusion's radius in pixels for depth z (shared/dof.h).
double cocRadius(double aperture, double focus, double z, uint32_t height) {
    return aperture * std::abs(z - focus) / z * height / (2.0 * focus * std::tan(0.5 * kYFov));
}

class DepthOfFieldTest : public test::GpuTest {};

} // namespace

TEST_F(DepthOfFieldTest, AnEdgeOnTheFocalPlaneStaysSharp) {
    const RenderOutput out = render(edgeScene(), lensSettings(96, 64, 64, 1.0f, kPlaneDepth), "dof_sharp.png");
    const std::vector<double> p = columnProfile(out.mean);
    EXPECT_NEAR(p.front(), 1.0, 1e-6);
    EXPECT_NEAR(p.back(), 0.0, 1e-6);
    const double w = edgeWidth(p);
    std::printf("aperture 1 m focused on the plane: 10-90%% edge width %.3f px\n", w);
    EXPECT_GT(w, 0.0);
    EXPECT_LE(w, 1.5);
}

TEST_F(DepthOfFieldTest, AnEdgeOffTheFocalPlaneBlursToTheCircleOfConfusion) {
    const float focus = 2.5f;
    const RenderOutput out = render(edgeScene(), lensSettings(96, 64, 64, 1.0f, focus), "dof_blurred.png");
    const double r = cocRadius(1.0, focus, kPlaneDepth, 64);
    const double w = edgeWidth(columnProfile(out.mean)), expected = predictedWidth(r);
    std::printf("focused at %.1f m, plane at %.1f m: circle of confusion radius %.2f px; 10-90%% width %.2f px, "
                "thin-lens formula %.2f px (%+.1f%%)\n",
                focus, kPlaneDepth, r, w, expected, 100.0 * (w / expected - 1.0));
    EXPECT_NEAR(w / expected, 1.0, 0.10);
    // And a pinhole would have kept it sharp: the blur is the lens's.
    EXPECT_GT(w, 10.0);
}

TEST_F(DepthOfFieldTest, FocusAtFocusesOnTheSurfaceUnderThePixel) {
    RenderSettings s = lensSettings(96, 64, 64, 1.0f, 1.0f); // focus 1 m: far off the plane...
    s.focusAt = glm::uvec2(10, 40);                          // ...until focus-at finds it at 4 m
    const RenderOutput out = render(edgeScene(), s, "dof_focus_at.png");
    const double w = edgeWidth(columnProfile(out.mean));
    std::printf("focus-at (10, 40): 10-90%% edge width %.3f px\n", w);
    EXPECT_GT(w, 0.0);
    EXPECT_LE(w, 1.5);

    Scene empty = edgeScene();
    empty.meshes[0] = quad({-20, -20}, {0, 0}, -kPlaneDepth, 0); // nothing left of the lower half
    empty.meshes[1] = quad({0, -20}, {20, 0}, -kPlaneDepth, 1);
    s.focusAt = glm::uvec2(10, 5); // the top of the image: nothing there
    auto failed = test::renderer().render(empty, s);
    ASSERT_FALSE(failed);
    EXPECT_NE(failed.error().message.find("no surface"), std::string::npos) << failed.error().message;
    s.focusAt = glm::uvec2(96, 0);
    failed = test::renderer().render(empty, s);
    ASSERT_FALSE(failed);
    EXPECT_NE(failed.error().message.find("outside"), std::string::npos) << failed.error().message;
}

TEST_F(DepthOfFieldTest, GatherKeepsTheFocalPlaneSharpAndBlursToTheCircleOfConfusion) {
    // Hybrid quality: the pinhole image from the G-buffer's hits, then the gather.
    RenderSettings s = lensSettings(96, 64, 16, 1.0f, kPlaneDepth);
    s.quality = Quality::Hybrid;
    s.depthOfField = DepthOfField::Gather;
    const double sharp = edgeWidth(columnProfile(render(edgeScene(), s, "dof_gather_sharp.png").mean));
    s.focusDistance = 2.5f;
    const RenderOutput blurredOut = render(edgeScene(), s, "dof_gather_blurred.png");
    const std::vector<double> profile = columnProfile(blurredOut.mean);
    const double r = cocRadius(1.0, 2.5, kPlaneDepth, 64);
    const double blurred = edgeWidth(profile), expected = predictedWidth(r);
    std::printf("gather: focal-plane edge %.3f px; off the plane %.2f px against the thin lens's %.2f px (%+.1f%%)\n",
                sharp, blurred, expected, 100.0 * (blurred / expected - 1.0));
    EXPECT_GT(sharp, 0.0);
    EXPECT_LE(sharp, 1.5);
    EXPECT_NEAR(blurred / expected, 1.0, 0.10);
    // A blur moves light, it makes none: far from the edge the plane keeps its radiance.
    EXPECT_NEAR(profile.front(), 1.0, 1e-5);
    EXPECT_NEAR(profile.back(), 0.0, 1e-6);
}

namespace {

// A small emitting disc far behind the focal plane, in front of nothing.
Scene bokehScene() {
    Scene s;
    Mesh disc;
    const int segments = 32;
    const float radius = 0.3f, z = -8.0f;
    disc.positions.push_back({0, 0, z});
    for (int i = 0; i < segments; ++i) {
        const float a = float(2.0 * kPi * i / segments);
        disc.positions.push_back({radius * std::cos(a), radius * std::sin(a), z});
    }
    disc.normals.assign(disc.positions.size(), glm::vec3(0, 0, 1));
    for (int i = 0; i < segments; ++i)
        disc.indices.insert(disc.indices.end(), {0u, uint32_t(1 + i), uint32_t(1 + (i + 1) % segments)});
    s.meshes = {disc};
    s.instances = {{0, glm::mat4(1.0f)}};
    s.materials = {emitter()};
    s.materials[0].emissiveFactor = glm::vec3(15.0f); // bright enough to see in the PNG
    s.cameras = {cameraAtTheOrigin()};
    return s;
}

struct BokehShape {
    int corners = 0;      // sectors whose radius is the largest within +-20 degrees
    double sixfold = 0;   // amplitude of the radius's 6th angular harmonic over its mean
    double strongest = 0; // the largest of harmonics 1..5 and 7..12, over the mean
};

// The bokeh's outline radius by angle: around the intensity centroid, a 10-degree sector's
// energy is proportional to its radius squared (the bokeh is uniformly bright inside).
BokehShape bokehShape(const ImageF& img) {
    double cx = 0, cy = 0, total = 0;
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = 0; x < img.width; ++x) {
            const double v = img.at(x, y)[1];
            cx += v * (x + 0.5), cy += v * (y + 0.5), total += v;
        }
    cx /= total, cy /= total;
    constexpr int kSectors = 36;
    std::vector<double> energy(kSectors, 0.0);
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = 0; x < img.width; ++x) {
            double a = std::atan2(-(y + 0.5 - cy), x + 0.5 - cx); // counter-clockwise, y up
            if (a < 0) a += 2 * kPi;
            energy[std::min(int(a / (2 * kPi) * kSectors), kSectors - 1)] += img.at(x, y)[1];
        }
    std::vector<double> r(kSectors);
    double mean = 0;
    for (int k = 0; k < kSectors; ++k)
        mean += (r[k] = std::sqrt(energy[k])) / kSectors;
    BokehShape shape;
    for (int k = 0; k < kSectors; ++k) {
        bool peak = true;
        for (int d = -2; d <= 2; ++d)
            if (d != 0 && r[(k + d + kSectors) % kSectors] >= r[k]) peak = false;
        shape.corners += peak;
    }
    for (int h = 1; h <= 12; ++h) {
        std::complex<double> c = 0;
        for (int k = 0; k < kSectors; ++k)
            c += r[k] * std::polar(1.0, -2 * kPi * h * (k + 0.5) / kSectors);
        const double amplitude = 2.0 * std::abs(c) / kSectors / mean;
        if (h == 6)
            shape.sixfold = amplitude;
        else
            shape.strongest = std::max(shape.strongest, amplitude);
    }
    return shape;
}

} // namespace

TEST_F(DepthOfFieldTest, SixBladesGiveABokehWithSixCorners) {
    RenderSettings s = lensSettings(96, 96, 512, 0.45f, 1.5f);
    s.apertureBlades = 6;
    const BokehShape hexagon = bokehShape(render(bokehScene(), s, "dof_bokeh_6.png").mean);
    s.apertureBlades = 0;
    const BokehShape disc = bokehShape(render(bokehScene(), s, "dof_bokeh_disc.png").mean);
    std::printf("6 blades: %d corners, 6th harmonic %.4f (others at most %.4f); disc: 6th harmonic %.4f\n",
                hexagon.corners, hexagon.sixfold, hexagon.strongest, disc.sixfold);
    EXPECT_EQ(hexagon.corners, 6);
    // A hexagon's outline swings between its circumradius and 0.866 of it, rounded here by
    // the emitter's own image: a sixfold harmonic of a few percent.
    EXPECT_GT(hexagon.sixfold, 0.02);
    EXPECT_GT(hexagon.sixfold, 3.0 * hexagon.strongest);
    EXPECT_LT(disc.sixfold, 0.25 * hexagon.sixfold);
}
