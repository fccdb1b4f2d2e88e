// The tessellated-sphere environment light (shared/env_sphere.h, precompute/env_sphere.h): the
// index mapping and the locator invert each other, the triangles tile the sphere, the pdf
// integrates to 1 and sampled directions follow it (chi-square on sub-triangles), the test
// rejects samplers that drop the area-to-solid-angle Jacobian or the sqrt, and no direction
// (axes, edges, vertices) or sample gives Inf or NaN.
#include <cmath>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "chi_square.h"
#include "env_test_maps.h"
#include "penumbra/environment.h"
#include "precompute/alias_table.h"
#include "precompute/env_sphere.h"
#include "shared/latlong.h"
#include "test_util.h"

using namespace penumbra;
using precompute::EnvironmentSphere;

namespace {

using test::constantMap;
using test::NamedMap;
using test::oneBrightTexel;
using test::randomMap;

std::vector<NamedMap> maps() {
    return test::testMaps();
}

struct Triangle {
    glm::dvec3 a, b, c;
};

Triangle triangle(uint32_t t, uint32_t n) {
    glm::vec3 a, b, c;
    gpu::envSphereTriangle(t, n, a, b, c);
    return {a, b, c};
}

// The k^2 equal-area sub-triangles of flat triangle `tri`, in the index order of one face of
// shared/env_sphere.h (row r^2 + 2 i + down), with their corners.
void forEachSubTriangle(const Triangle& tri, uint32_t k, const std::function<void(uint32_t, const Triangle&)>& fn) {
    const glm::dvec3 e1 = tri.b - tri.a, e2 = tri.c - tri.a; // b is lattice (0, 1), c is (1, 0)
    auto at = [&](uint32_t i, uint32_t j) { return tri.a + (double(i) / k) * e2 + (double(j) / k) * e1; };
    for (uint32_t row = 0; row < k; ++row)
        for (uint32_t slot = 0; slot < 2 * row + 1; ++slot) {
            const uint32_t i = slot / 2, down = slot % 2, j = row - i - down;
            fn(row * row + slot, {at(i + down, j), at(i, j + 1), at(i + 1, j + down)});
        }
}

glm::dvec3 centroid(const Triangle& t) {
    return (t.a + t.b + t.c) / 3.0;
}

// Integral of a solid-angle density over one flat triangle's cone: its k^2 sub-triangles'
// exact solid angles (Van Oosterom-Strackee) times the density at their centroids' directions.
double integrateOver(const Triangle& tri, uint32_t k, const std::function<double(glm::vec3)>& density) {
    double sum = 0.0;
    forEachSubTriangle(tri, k, [&](uint32_t, const Triangle& s) {
        sum += precompute::sphericalTriangleSolidAngle(s.a, s.b, s.c) * density(glm::vec3(glm::normalize(centroid(s))));
    });
    return sum;
}

// The sub-triangle (of k^2, numbered as forEachSubTriangle does) that direction d crosses in
// its triangle: d meets the flat triangle's plane at a + s e1 + t e2, located like the grid.
uint32_t subTriangleOf(glm::vec3 d, uint32_t tri, uint32_t n, uint32_t k) {
    const Triangle t = triangle(tri, n);
    const glm::dvec3 e1 = t.b - t.a, e2 = t.c - t.a, normal = glm::cross(e1, e2);
    const glm::dvec3 x = glm::dvec3(d) * (glm::dot(normal, t.a) / glm::dot(normal, glm::dvec3(d))) - t.a;
    const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
    const double det = d11 * d22 - d12 * d12;
    const double s = (d22 * glm::dot(x, e1) - d12 * glm::dot(x, e2)) / det; // along e1 (lattice j)
    const double r = (d11 * glm::dot(x, e2) - d12 * glm::dot(x, e1)) / det; // along e2 (lattice i)
    const double u = std::max(r, 0.0) * k, v = std::max(s, 0.0) * k;
    const uint32_t i = std::min(uint32_t(u), k - 1), j = std::min(uint32_t(v), k - 1 - i);
    const uint32_t down = (u - i) + (v - j) >= 1.0 && i + j + 1 < k ? 1 : 0;
    const uint32_t row = i + j + down;
    return row * row + 2 * i + down;
}

using Sampler = std::function<glm::vec3(glm::vec3 u)>;
using Density = std::function<double(glm::vec3 d)>;

// Chi-square of `samples` directions from `sampler` over the k^2 sub-triangles of every
// triangle, against the counts `density` predicts (integrated over each bin, then scaled to
// the sample count, so a density that is wrong only in shape fails too).
test::ChiSquareResult subTriangleChiSquare(const EnvironmentSphere& sphere, const Sampler& sampler,
                                           const Density& density, uint32_t k, uint32_t samples, uint64_t seed) {
    const uint32_t n = sphere.subdivisions, count = gpu::envSphereTriangleCount(n);
    std::vector<double> observed(size_t(count) * k * k, 0.0), expected(observed.size(), 0.0);
    double total = 0.0;
    for (uint32_t t = 0; t < count; ++t)
        forEachSubTriangle(triangle(t, n), k, [&](uint32_t sub, const Triangle& s) {
            total += expected[size_t(t) * k * k + sub] = integrateOver(s, 3, density);
        });
    for (double& e : expected)
        e *= samples / total;
    test::TestRng rng{seed};
    for (uint32_t i = 0; i < samples; ++i) {
        const glm::vec3 d = sampler({rng.uniform(), rng.uniform(), rng.uniform()});
        const uint32_t t = gpu::envSphereLocate(d, n);
        observed[size_t(t) * k * k + subTriangleOf(d, t, n, k)] += 1.0;
    }
    return test::chiSquare(observed, expected);
}

Sampler sphereSampler(const EnvironmentSphere& s) {
    return [&s](glm::vec3 u) {
        float pdf = 0.0f;
        return s.sample(u, pdf);
    };
}

Density sphereDensity(const EnvironmentSphere& s) {
    return [&s](glm::vec3 d) { return double(s.pdf(d)); };
}

} // namespace

TEST(EnvSphere, LocateInvertsTheIndexMapping) {
    for (uint32_t n : {1u, 2u, 3u, 5u, 32u, 64u}) {
        uint32_t wrongCell = 0, wrongLocate = 0;
        for (uint32_t t = 0; t < gpu::envSphereTriangleCount(n); ++t) {
            const glm::uvec4 cell = gpu::envSphereCellOf(t, n); // face, row, column, down
            const bool valid = cell.x < 8 && cell.y < n && cell.z + cell.w <= cell.y;
            wrongCell += !valid || gpu::envSphereIndex(cell.x, cell.y, cell.z, cell.w, n) != t;
            wrongLocate += gpu::envSphereLocate(glm::vec3(glm::normalize(centroid(triangle(t, n)))), n) != t;
        }
        EXPECT_EQ(wrongCell, 0u) << "N = " << n;
        EXPECT_EQ(wrongLocate, 0u) << "N = " << n << ": centroids located in another triangle";
    }
}

TEST(EnvSphere, SolidAnglesTileTheSphere) {
    EXPECT_NEAR(precompute::sphericalTriangleSolidAngle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}), M_PI / 2, 1e-12);
    for (uint32_t n : {1u, 2u, 3u, 7u, 32u}) {
        double sum = 0.0, smallest = INFINITY, largest = 0.0;
        for (uint32_t t = 0; t < gpu::envSphereTriangleCount(n); ++t) {
            const Triangle tri = triangle(t, n);
            const double omega = precompute::sphericalTriangleSolidAngle(tri.a, tri.b, tri.c);
            sum += omega;
            smallest = std::min(smallest, omega);
            largest = std::max(largest, omega);
        }
        std::printf("N = %u: solid angles sum to 4 pi x %.8f, largest / smallest %.3f\n", n, sum / (4 * M_PI),
                    largest / smallest);
        EXPECT_NEAR(sum / (4 * M_PI), 1.0, 1e-4) << "N = " << n;
        EXPECT_GT(smallest, 0.0);
    }
}

TEST(EnvSphere, ThePdfIntegratesToOne) {
    for (const NamedMap& m : maps())
        for (uint32_t n : {2u, precompute::kEnvSphereSubdivisions}) {
            const EnvironmentSphere s = precompute::buildEnvironmentSphere(m.map, n);
            // Per triangle: exact sub-triangle solid angles times the pdf at their centroids.
            double perTriangle = 0.0;
            for (uint32_t t = 0; t < gpu::envSphereTriangleCount(n); ++t)
                perTriangle += integrateOver(triangle(t, n), n < 8 ? 48 : 8, sphereDensity(s));
            // Cross-check: midpoints of a 2048 x 1024 lat-long grid (blind to the triangles).
            const uint32_t gw = 2048, gh = 1024;
            double latLong = 0.0;
            for (uint32_t y = 0; y < gh; ++y)
                for (uint32_t x = 0; x < gw; ++x) {
                    const glm::vec2 st(float((x + 0.5) / gw), float((y + 0.5) / gh));
                    latLong += s.pdf(gpu::latLongDirectionFromImage(st)) * std::sin(M_PI * (y + 0.5) / gh);
                }
            latLong *= (2.0 * M_PI / gw) * (M_PI / gh);
            std::printf("%s, N = %u: integral of the pdf %.7f per triangle, %.6f on a lat-long grid\n", m.name, n,
                        perTriangle, latLong);
            EXPECT_NEAR(perTriangle, 1.0, 1e-3) << m.name << " N = " << n;
            EXPECT_NEAR(latLong, 1.0, 1e-3) << m.name << " N = " << n;
        }
}

TEST(EnvSphere, SamplesFollowThePdf) {
    uint64_t seed = 300; // one random stream per case
    for (const NamedMap& m : maps())
        for (auto [n, k] : {std::pair{2u, 8u}, std::pair{precompute::kEnvSphereSubdivisions, 2u}}) {
            const EnvironmentSphere s = precompute::buildEnvironmentSphere(m.map, n);
            const test::ChiSquareResult r =
                subTriangleChiSquare(s, sphereSampler(s), sphereDensity(s), k, 1000000, ++seed);
            std::printf("%s, N = %u, %u sub-triangles each: chi-square %.1f with %d degrees of freedom, p = %.3f\n",
                        m.name, n, k * k, r.statistic, r.degreesOfFreedom, r.pValue);
            EXPECT_GT(r.pValue, 1e-3) << m.name << " N = " << n;
        }
}

TEST(EnvSphere, ChiSquareRejectsWrongSamplers) {
    // At N = 2 the Jacobian |x|^2 / cos varies by a factor of about 2 over a triangle (at N = 32
    // by 0.1%), so dropping it, or the sqrt that makes points uniform in area, must show.
    const ImageF map = randomMap(16, 8, 4);
    const EnvironmentSphere s = precompute::buildEnvironmentSphere(map, 2);
    const Density noJacobian = [&s](glm::vec3 d) { // P / A: the area density taken for solid angle
        const uint32_t t = gpu::envSphereLocate(d, 2);
        const Triangle tri = triangle(t, 2);
        return s.table[t].pdf / (0.5 * glm::length(glm::cross(tri.b - tri.a, tri.c - tri.a)));
    };
    const Sampler noSqrt = [&s](glm::vec3 u) { // barycentrics (1 - u, u (1 - v), u v): not uniform
        const uint32_t t = precompute::sampleAlias(s.table, u.x);
        glm::vec3 a, b, c;
        gpu::envSphereTriangle(t, 2, a, b, c);
        return glm::normalize((1.0f - u.y) * a + u.y * (1.0f - u.z) * b + u.y * u.z * c);
    };
    const test::ChiSquareResult jacobian = subTriangleChiSquare(s, sphereSampler(s), noJacobian, 8, 400000, 41);
    const test::ChiSquareResult sqrtless = subTriangleChiSquare(s, noSqrt, sphereDensity(s), 8, 400000, 42);
    const test::ChiSquareResult right = subTriangleChiSquare(s, sphereSampler(s), sphereDensity(s), 8, 400000, 43);
    std::printf("negative controls: no Jacobian chi-square %.0f (p = %.2e), no sqrt %.0f (p = %.2e); "
                "the right sampler %.0f (p = %.3f), %d degrees of freedom\n",
                jacobian.statistic, jacobian.pValue, sqrtless.statistic, sqrtless.pValue, right.statistic, right.pValue,
                right.degreesOfFreedom);
    EXPECT_LT(jacobian.pValue, 1e-6);
    EXPECT_LT(sqrtless.pValue, 1e-6);
    EXPECT_GT(right.pValue, 1e-3);
}

TEST(EnvSphere, AxesEdgesAndVerticesGiveNoInfOrNan) {
    std::vector<NamedMap> cases;
    cases.push_back({"constant", constantMap(8, 4, 1.0f)});
    cases.push_back({"bright texel in the top row", oneBrightTexel(16, 8, 11, 0)});
    cases.push_back({"black", constantMap(8, 4, 0.0f)});
    cases.push_back({"one bright texel on black", oneBrightTexel(16, 8, 3, 5, 0.0f)});
    for (const NamedMap& m : cases)
        for (uint32_t n : {1u, 2u, 5u, precompute::kEnvSphereSubdivisions}) {
            const EnvironmentSphere s = precompute::buildEnvironmentSphere(m.map, n);
            std::vector<glm::vec3> probes = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},         {0, -1, 0},
                                             {0, 0, 1}, {0, 0, -1}, {-0.0f, 1, -0.0f}, {0.70710678f, 0.70710678f, 0}};
            for (uint32_t t = 0; t < gpu::envSphereTriangleCount(n); ++t) {
                const Triangle tri = triangle(t, n);
                for (glm::dvec3 p :
                     {tri.a, tri.b, tri.c, (tri.a + tri.b) / 2.0, (tri.b + tri.c) / 2.0, (tri.c + tri.a) / 2.0})
                    probes.push_back(glm::vec3(glm::normalize(p)));
            }
            size_t bad = 0;
            for (glm::vec3 d : probes) {
                const float pdf = s.pdf(d);
                // Triangles the map gives no light have probability 0; all others must be > 0.
                const bool lit = s.table[gpu::envSphereLocate(d, n)].pdf > 0.0f;
                bad += !std::isfinite(pdf) || pdf < 0.0f || (lit && !(pdf > 0.0f));
            }
            EXPECT_EQ(bad, 0u) << m.name << " N = " << n << ", of " << probes.size() << " probes";
            for (float ux : {0.0f, 1e-7f, 0.3f, 0.7071f, 0.99999994f})
                for (float uy : {0.0f, 1e-7f, 0.5f, 0.99999994f})
                    for (float uz : {0.0f, 0.5f, 0.99999994f}) {
                        float pdf = -1.0f;
                        const glm::vec3 d = s.sample({ux, uy, uz}, pdf);
                        ASSERT_NEAR(glm::length(d), 1.0f, 1e-6f) << ux << " " << uy << " " << uz;
                        ASSERT_TRUE(std::isfinite(pdf) && pdf > 0.0f) << m.name << " " << ux << " " << uy << " " << uz;
                    }
        }
}

TEST(EnvSphere, SamplePdfMatchesPdfOfTheDirection) {
    // sample() takes the pdf from the triangle it chose; pdf(d) locates d again. They agree
    // wherever d locates back to that triangle (all but directions within rounding of an edge),
    // and both match P |x|^2 / (A cos) in double precision, the formula before simplifying.
    uint64_t seed = 500;
    for (const NamedMap& m : maps())
        for (uint32_t n : {3u, precompute::kEnvSphereSubdivisions}) {
            const EnvironmentSphere s = precompute::buildEnvironmentSphere(m.map, n);
            test::TestRng rng{++seed};
            double worstSelf = 0.0, worstFormula = 0.0;
            uint32_t onEdges = 0;
            const uint32_t count = 200000;
            for (uint32_t i = 0; i < count; ++i) {
                const glm::vec3 u(rng.uniform(), rng.uniform(), rng.uniform());
                float pdf = 0.0f;
                const glm::vec3 d = s.sample(u, pdf);
                const uint32_t t = precompute::sampleAlias(s.table, u.x);
                const Triangle tri = triangle(t, n);
                const glm::dvec3 x = glm::dvec3(gpu::envSpherePoint(tri.a, tri.b, tri.c, {u.y, u.z}));
                const glm::dvec3 areaNormal = glm::cross(tri.b - tri.a, tri.c - tri.a);
                const double cosine = std::fabs(glm::dot(glm::normalize(areaNormal), glm::normalize(x)));
                const double reference = s.table[t].pdf * glm::dot(x, x) / (0.5 * glm::length(areaNormal) * cosine);
                worstFormula = std::max(worstFormula, std::fabs(pdf - reference) / reference);
                if (gpu::envSphereLocate(d, n) != t) {
                    ++onEdges;
                    continue;
                }
                worstSelf = std::max(worstSelf, std::fabs(double(pdf) - s.pdf(d)) / pdf);
            }
            std::printf("%s, N = %u: sample vs pdf(d) worst %.2e, vs the double formula %.2e, %u of %u on an edge\n",
                        m.name, n, worstSelf, worstFormula, onEdges, count);
            EXPECT_LT(worstSelf, 1e-4) << m.name;
            EXPECT_LT(worstFormula, 1e-4) << m.name;
            EXPECT_LT(onEdges, count / 10000) << m.name;
        }
}

TEST(EnvSphere, LightingSphereFollowsTheEnvironmentKind) {
    EXPECT_TRUE(precompute::buildLightingSphere(Environment{}).table.empty());
    // A uniform colour: probabilities are the solid angles, every average is the colour.
    Environment uniform;
    uniform.kind = EnvironmentKind::Uniform;
    uniform.color = {0.5f, 1.0f, 2.0f};
    const EnvironmentSphere u = precompute::buildLightingSphere(uniform, 8);
    double worstShare = 0.0, worstRadiance = 0.0;
    for (uint32_t t = 0; t < gpu::envSphereTriangleCount(8); ++t) {
        const Triangle tri = triangle(t, 8);
        const double share = precompute::sphericalTriangleSolidAngle(tri.a, tri.b, tri.c) / (4 * M_PI);
        worstShare = std::max(worstShare, std::fabs(u.table[t].pdf - share) / share);
        worstRadiance = std::max(worstRadiance, double(glm::length(u.averageRadiance[t] - uniform.color)));
    }
    EXPECT_LT(worstShare, 1e-4); // the 24-bit realisation moves a 1 / 512 share by < 2^-24
    EXPECT_LT(worstRadiance, 1e-5);
    // A sky: brighter up than down. A lat-long map: the same sphere as from the map itself.
    Environment sky;
    sky.kind = EnvironmentKind::Sky;
    const EnvironmentSphere s = precompute::buildLightingSphere(sky, 8);
    EXPECT_GT(s.pdf({0, 1, 0}), s.pdf({0, -1, 0}));
    const ImageF map = randomMap(16, 8, 3);
    Environment latLong;
    latLong.kind = EnvironmentKind::LatLong;
    latLong.map = std::make_shared<ImageF>(map);
    latLong.rotationDegrees = 90.0f; // map space: the rotation is the caller's
    const EnvironmentSphere a = precompute::buildLightingSphere(latLong, 8),
                            b = precompute::buildEnvironmentSphere(map, 8);
    for (uint32_t t = 0; t < gpu::envSphereTriangleCount(8); ++t)
        ASSERT_EQ(a.table[t].pdf, b.table[t].pdf) << t;
}
