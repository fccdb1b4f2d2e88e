// The microfacet lobe samplers against their pdf, on the device: for every normal distribution
// (GGX in both Smith forms, Blinn-Phong, Beckmann), alpha and angle of incidence, 10^6 directions
// drawn by shared/brdf_sampling.h's sampleMaterial compiled as GLSL (brdf_lobe_samples.comp) are
// binned and compared by Pearson's chi-square test with the counts that the C++ compilation of
// the same header's materialPdf predicts, at a significance of 0.01 Sidak-corrected over cases.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../shaders/brdf_lobe_samples.h"
#include "brdf_lobe_samples.comp.spv.h"
#include "chi_square.h"
#include "compute_device.h"

using namespace penumbra;
using glm::dvec3;
using glm::vec3;
using glm::vec4;

namespace {

constexpr double kPi = 3.14159265358979323846;
// The grid is given in alpha = roughness^2 (shared/brdf.h's brdfAlpha; the surfaces get
// roughness sqrt(alpha)), not in roughness: below roughness 0.0316 (kBrdfMirrorAlpha) the lobe is
// an exact mirror, a delta with no pdf to test, and alpha 0.01 stays a lobe however that
// threshold moves about roughness 0.03.
constexpr double kAlphas[] = {0.01, 0.1, 0.5, 1.0};
constexpr double kIncidences[] = {0.0, 45.0, 80.0, 89.9}; // degrees between v and n
constexpr uint32_t kModels[] = {gpu::kBrdfGgx, gpu::kBrdfBlinnPhong, gpu::kBrdfBeckmann, gpu::kBrdfGgxCorrelated};
constexpr int kRings = 32, kSectors = 32; // ~1000 samples a cell where the lobe spans every azimuth
constexpr size_t kCasesPerDispatch = 2;   // 2 x 10^6 samples of 16 bytes: 32 MB buffers
constexpr double kSignificance = 0.01;
// The quadrature's error bound per cell, in probability: one count in 10^6 samples, a thirtieth of
// the standard deviation of a cell that expects 1000.
constexpr double kCellTolerance = 1e-6;
// n is an axis, so that l.z is exactly the N.L with which the shader decides "below the surface".
const vec3 kN(0.0f, 0.0f, 1.0f);

const char* modelName(uint32_t m) {
    return m == gpu::kBrdfGgx          ? "ggx"
           : m == gpu::kBrdfBlinnPhong ? "blinn-phong"
           : m == gpu::kBrdfBeckmann   ? "beckmann"
                                       : "ggx-correlated";
}

struct LobeCase {
    uint32_t model;
    double alpha, incidence; // incidence in degrees
    gpu::BrdfLobeSamplesCase gpu;
};

// A white metal, so that specularLobeProbability is 1 and every sample comes from the lobe; v in
// the x-z plane (azimuth 0).
std::vector<LobeCase> allCases() {
    std::vector<LobeCase> cases;
    for (uint32_t model : kModels)
        for (double alpha : kAlphas)
            for (double incidence : kIncidences) {
                const double theta = incidence * kPi / 180.0;
                const gpu::BrdfSurface s{vec3(1.0f), 1.0f, vec3(1.0f), float(std::sqrt(alpha)), 1.0f, model};
                const vec3 v(float(std::sin(theta)), 0.0f, float(std::cos(theta)));
                cases.push_back({model, alpha, incidence, {s, kN, v, 1000u + uint32_t(cases.size())}});
            }
    return cases;
}

// Gauss-Legendre, 5 points, on [a, b].
template <typename F> double gauss(const F& f, double a, double b) {
    constexpr double x[] = {0.9061798459386640, 0.5384693101056831};
    constexpr double w[] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889};
    const double m = 0.5 * (a + b), r = 0.5 * (b - a);
    return r * (w[0] * (f(m - r * x[0]) + f(m + r * x[0])) + w[1] * (f(m - r * x[1]) + f(m + r * x[1])) + w[2] * f(m));
}

// Halves [a, b] until the halves agree with the whole within tol. Each half gets tol / sqrt(2), not
// tol / 2: at grazing incidence materialPdf's float rounding is a noise of up to a few 1e-4 that
// halved tolerances would chase down to the depth limit.
template <typename F> double adaptive(const F& f, double a, double b, double whole, double tol, int depth) {
    const double m = 0.5 * (a + b), left = gauss(f, a, m), right = gauss(f, m, b);
    if (depth == 0 || std::fabs(left + right - whole) <= tol) return left + right;
    return adaptive(f, a, m, left, 0.7 * tol, depth - 1) + adaptive(f, m, b, right, 0.7 * tol, depth - 1);
}

template <typename F> double integrate(const F& f, double a, double b, double tol) {
    return adaptive(f, a, b, gauss(f, a, b), tol, 8);
}

// The same over [a, b] cut at a, 1.5 a, 1.5^2 a, ... (a > 0): a tail that falls off steeply
// from a, across a wide outer ring, is not missed by points that all lie far out in it.
template <typename F> double integrateRadially(const F& f, double a, double b, double tol) {
    if (a <= 0.0) return integrate(f, a, b, tol);
    double sum = 0.0;
    for (double lo = a; lo < b; lo *= 1.5) {
        const double hi = std::min(b, 1.5 * lo);
        sum += integrate(f, lo, hi, tol * (hi - lo) / (b - a));
    }
    return sum;
}

// The lobe in half-vector coordinates about n: h = (sin theta cos phi, sin theta sin phi, cos
// theta), phi from the plane of incidence. l = reflect(-v, h) is one to one with h (V.H > 0),
// so cells in (theta, phi) are cells over directions, and they follow the lobe where it goes:
// at normal incidence they are rings and sectors about the mirror direction (theta_l = 2
// theta_h), and at grazing incidence, where the lobe in l shrinks to a thin arc (the Jacobian
// 4 V.H), they stay as wide as the microfacets' spread. Every direction above the surface lies
// in one of them, so the window is the whole hemisphere for narrow and wide lobes alike.
struct HalfVectorLobe {
    gpu::BrdfSurface surface;
    vec3 v;   // as the device got it, for materialPdf
    dvec3 vd; // v made unit length, for the geometry

    // The probability per d theta d phi: materialPdf(l) (solid angle of l) times
    // d omega_l / d omega_h = 4 V.H, times sin theta; 0 where l falls below the surface.
    double density(double theta, double cosPhi, double sinPhi) const {
        const double st = std::sin(theta);
        const dvec3 h(st * cosPhi, st * sinPhi, std::cos(theta));
        const double vh = glm::dot(vd, h);
        const dvec3 l = 2.0 * vh * h - vd;
        if (vh <= 0.0 || l.z <= 0.0) return 0.0;
        return double(gpu::materialPdf(surface, kN, v, vec3(glm::normalize(l)))) * 4.0 * vh * st;
    }

    // L.N = a sin 2 theta + v.z cos 2 theta, with a = v's tangential part along phi: l is above
    // the surface for theta below pi / 4 + atan2(a, v.z) / 2.
    double horizon(double cosPhi, double sinPhi) const {
        return 0.25 * kPi + 0.5 * std::atan2(vd.x * cosPhi + vd.y * sinPhi, vd.z);
    }

    // The azimuths at which horizon(phi) = theta, in [0, 2 pi).
    std::vector<double> horizonCrossings(double theta) const {
        const double rho = std::hypot(vd.x, vd.y);
        if (theta <= 0.0 || theta >= 0.5 * kPi || rho == 0.0) return {};
        const double c = -vd.z * std::cos(2.0 * theta) / (std::sin(2.0 * theta) * rho);
        if (!(std::fabs(c) < 1.0)) return {};
        const double phiV = std::atan2(vd.y, vd.x), delta = std::acos(c);
        std::vector<double> out;
        for (double phi : {phiV - delta, phiV + delta})
            out.push_back(phi - 2.0 * kPi * std::floor(phi / (2.0 * kPi)));
        return out;
    }

    // The probability of the cell [theta0, theta1] x [phi0, phi1] above the surface: theta is
    // integrated up to the horizon, and phi split where the horizon crosses a ring edge, so that
    // both integrands are smooth.
    double cellProbability(double theta0, double theta1, double phi0, double phi1) const {
        std::vector<double> cuts = {phi0, phi1};
        for (double theta : {theta0, theta1})
            for (double phi : horizonCrossings(theta))
                if (phi > phi0 && phi < phi1) cuts.push_back(phi);
        std::sort(cuts.begin(), cuts.end());
        const double innerTolerance = 0.5 * kCellTolerance / (phi1 - phi0);
        auto alongTheta = [&](double phi) {
            const double c = std::cos(phi), s = std::sin(phi);
            const double top = std::min(theta1, horizon(c, s));
            if (top <= theta0) return 0.0;
            return integrateRadially([&](double theta) { return density(theta, c, s); }, theta0, top, innerTolerance);
        };
        double sum = 0.0;
        for (size_t k = 0; k + 1 < cuts.size(); ++k)
            sum += integrate(alongTheta, cuts[k], cuts[k + 1],
                             0.5 * kCellTolerance * (cuts[k + 1] - cuts[k]) / (phi1 - phi0));
        return sum;
    }

    // Ring edges in theta at equal quantiles of the expected marginal, so that every ring expects
    // as many samples however narrow the lobe. The marginal comes from a grid uniform in
    // w = tan^2 / (alpha^2 + tan^2), in which GGX's distribution of normals is uniform (the other
    // distributions nearly so), from theta = 0 to the horizon.
    std::vector<double> ringEdges(double alpha) const {
        constexpr int kW = 2048, kPhi = 64;
        std::vector<double> cumulative(kW + 1, 0.0);
        for (int i = 0; i < kW; ++i) {
            const double w = (i + 0.5) / kW, a2 = alpha * alpha;
            const double theta = std::atan2(alpha * std::sqrt(w), std::sqrt(1.0 - w));
            const double dThetaDw = alpha / (2.0 * std::sqrt(w * (1.0 - w)) * (1.0 - w + a2 * w));
            double sum = 0.0;
            for (int j = 0; j < kPhi; ++j) {
                const double phi = 2.0 * kPi * (j + 0.5) / kPhi;
                sum += density(theta, std::cos(phi), std::sin(phi));
            }
            cumulative[i + 1] = cumulative[i] + sum * (2.0 * kPi / kPhi) * dThetaDw / kW;
        }
        std::vector<double> edges = {0.0};
        for (int k = 1, i = 0; k < kRings; ++k) {
            const double target = cumulative[kW] * k / kRings;
            while (cumulative[i + 1] < target)
                ++i;
            const double step = cumulative[i + 1] - cumulative[i];
            const double w = (i + (step > 0.0 ? (target - cumulative[i]) / step : 0.5)) / kW;
            edges.push_back(std::atan2(alpha * std::sqrt(w), std::sqrt(1.0 - w)));
        }
        edges.push_back(0.5 * kPi);
        return edges;
    }
};

struct Tally {
    std::vector<double> observed = std::vector<double>(kRings * kSectors, 0.0);
    size_t above = 0, nonFinite = 0, badPdfAbove = 0, pdfBelow = 0;
};

// Bins one case's samples by their half vector; samples below the surface (pdf 0 by definition)
// are left out, and counted with the faults the test asserts against. v and l are made unit
// length in double first: at 89.9 degrees v + l is a vector as short as 2 V.H ~ 0.002 from two
// of length 1, and the float v, 2.7e-8 short of unit length, or a float l a rounding off it,
// would move its direction by up to 1% of V.H, a sizeable part of a cell near the lobe's centre.
Tally binSamples(const vec4* samples, dvec3 v, const std::vector<double>& edges) {
    std::vector<double> edgeTan2; // the inner ring edges as tan^2 theta, which h need not be unit for
    for (int k = 1; k < kRings; ++k)
        edgeTan2.push_back(std::tan(edges[k]) * std::tan(edges[k]));
    Tally t;
    for (uint32_t i = 0; i < gpu::kBrdfLobeSamplesPerCase; ++i) {
        const vec4 s = samples[i];
        if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.z) || !std::isfinite(s.w)) {
            ++t.nonFinite;
            continue;
        }
        if (s.z <= 0.0f) {
            t.pdfBelow += s.w != 0.0f;
            continue;
        }
        t.badPdfAbove += !(s.w > 0.0f);
        ++t.above;
        const dvec3 h = v + glm::normalize(dvec3(s.x, s.y, s.z));
        const double tan2 = (h.x * h.x + h.y * h.y) / (h.z * h.z);
        double phi = std::atan2(h.y, h.x);
        phi = phi < 0.0 ? phi + 2.0 * kPi : phi;
        const int ring = int(std::upper_bound(edgeTan2.begin(), edgeTan2.end(), tan2) - edgeTan2.begin());
        const int sector = std::min(int(phi / (2.0 * kPi) * kSectors), kSectors - 1);
        t.observed[ring * kSectors + sector] += 1.0;
    }
    return t;
}

} // namespace

TEST(BrdfChiSquare, EveryLobeFollowsItsPdf) {
    // Cells: kRings x kSectors in the half vector (HalfVectorLobe), covering every direction above
    // the surface. Expected counts: each cell's probability by adaptive quadrature of materialPdf,
    // scaled to the samples above the surface (the distribution given that l lands above it; the
    // share that falls below is the pdf-integral test's, and is printed beside the quadrature's).
    // Samples where the pdf is 0 count against the case: in the pooled cell of those that expect
    // under 5, or as an infinite statistic when that expects nothing.
    auto d = test::ComputeDevice::create();
    ASSERT_TRUE(d);
    const size_t before = d->ctx->validationLog().count();
    const std::vector<LobeCase> cases = allCases();
    const double threshold = 1.0 - std::pow(1.0 - kSignificance, 1.0 / double(cases.size()));
    const LobeCase* lowest = nullptr;
    double lowestP = 2.0;
    std::vector<vec4> samples;
    for (size_t first = 0; first < cases.size(); first += kCasesPerDispatch) {
        const size_t count = std::min(kCasesPerDispatch, cases.size() - first);
        std::vector<gpu::BrdfLobeSamplesCase> table;
        for (size_t k = first; k < first + count; ++k)
            table.push_back(cases[k].gpu);
        samples.assign(count * gpu::kBrdfLobeSamplesPerCase, vec4(0.0f));
        auto ran = d->runInPlace(PENUMBRA_SPIRV(kSpirv_brdf_lobe_samples_comp), samples, &table);
        ASSERT_TRUE(ran) << ran.error().message;
        for (size_t k = 0; k < count; ++k) {
            const LobeCase& c = cases[first + k];
            const HalfVectorLobe lobe{c.gpu.surface, c.gpu.v, glm::normalize(dvec3(c.gpu.v))};
            const std::vector<double> edges = lobe.ringEdges(c.alpha);
            const Tally t = binSamples(samples.data() + k * gpu::kBrdfLobeSamplesPerCase, lobe.vd, edges);
            std::vector<double> expected(kRings * kSectors);
            double aboveProbability = 0.0;
            for (int ring = 0; ring < kRings; ++ring)
                for (int sector = 0; sector < kSectors; ++sector) {
                    const double phi0 = 2.0 * kPi * sector / kSectors, phi1 = 2.0 * kPi * (sector + 1) / kSectors;
                    const double p = lobe.cellProbability(edges[ring], edges[ring + 1], phi0, phi1);
                    expected[ring * kSectors + sector] = p;
                    aboveProbability += p;
                }
            for (double& e : expected)
                e *= double(t.above) / aboveProbability;
            const test::ChiSquareResult r = test::chiSquare(t.observed, expected);
            std::printf("%-14s alpha %.2f incidence %4.1f: chi-square %7.1f, %4d dof, p %.4f (above the surface: "
                        "%.4f sampled, %.4f by quadrature)\n",
                        modelName(c.model), c.alpha, c.incidence, r.statistic, r.degreesOfFreedom, r.pValue,
                        double(t.above) / gpu::kBrdfLobeSamplesPerCase, aboveProbability);
            if (r.pValue < lowestP) {
                lowestP = r.pValue;
                lowest = &c;
            }
            char where[64];
            std::snprintf(where, sizeof where, "%s alpha %.2f incidence %.1f", modelName(c.model), c.alpha,
                          c.incidence);
            EXPECT_GT(r.pValue, threshold)
                << where << ": chi-square " << r.statistic << " with " << r.degreesOfFreedom << " dof";
            EXPECT_GE(r.degreesOfFreedom, 100) << where << ": too few cells expect 5 samples or more";
            EXPECT_EQ(t.nonFinite, 0u) << where << ": non-finite samples";
            EXPECT_EQ(t.badPdfAbove, 0u) << where << ": samples above the surface without a positive pdf";
            EXPECT_EQ(t.pdfBelow, 0u) << where << ": samples below the surface with a pdf";
        }
    }
    std::printf("lowest p-value over %zu cases: %.4g (%s alpha %.2f incidence %.1f); Sidak threshold %.3g\n",
                cases.size(), lowestP, modelName(lowest->model), lowest->alpha, lowest->incidence, threshold);
    EXPECT_TRUE(test::noValidationMessagesSince(d->ctx->validationLog(), before));
}
