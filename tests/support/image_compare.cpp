// Golden and statistical image comparison (see image_compare.h).
#include "image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "penumbra/image_io.h"

namespace penumbra::test {

namespace fs = std::filesystem;

namespace {

std::string g_driver = "unknown";

fs::path goldenDir() {
    return PENUMBRA_GOLDEN_DIR;
}
fs::path outputDir(const std::string& name) {
    fs::path d = fs::path(PENUMBRA_TEST_OUTPUT_DIR) / name;
    fs::create_directories(d);
    return d;
}

// <name>.txt: "key: value" lines (driver, spp, size).
std::map<std::string, std::string> readManifest(const std::string& name) {
    std::map<std::string, std::string> m;
    std::ifstream in(goldenDir() / (name + ".txt"));
    std::string line;
    while (std::getline(in, line))
        if (auto colon = line.find(": "); colon != std::string::npos) m[line.substr(0, colon)] = line.substr(colon + 2);
    return m;
}

void writeManifest(const std::string& name, const std::map<std::string, std::string>& m) {
    std::ofstream out(goldenDir() / (name + ".txt"));
    for (const auto& [k, v] : m)
        out << k << ": " << v << "\n";
}

Image8 amplifiedDiff(const Image8& a, const Image8& b, int gain) {
    Image8 d(a.width, a.height);
    for (size_t i = 0; i < a.pixels.size(); ++i)
        d.pixels[i] = (i % 4 == 3) ? 255 : uint8_t(std::min(255, gain * std::abs(int(a.pixels[i]) - int(b.pixels[i]))));
    return d;
}

} // namespace

bool updatingGoldens() {
    const char* v = std::getenv("PENUMBRA_UPDATE_GOLDENS");
    return v && *v && std::string(v) != "0";
}
std::string currentDriver() {
    return g_driver;
}
void setCurrentDriver(std::string driver) {
    g_driver = std::move(driver);
}

::testing::AssertionResult matchesGolden(const std::string& name, const Image8& actual, const GoldenOptions& options) {
    const fs::path path = goldenDir() / (name + ".png");
    if (updatingGoldens()) {
        if (auto w = writePng(path, actual); !w) return ::testing::AssertionFailure() << w.error().message;
        writeManifest(
            name, {{"driver", g_driver}, {"size", std::to_string(actual.width) + "x" + std::to_string(actual.height)}});
        std::printf("updated golden %s\n", path.c_str());
        return ::testing::AssertionSuccess();
    }
    auto expected = readPng(path);
    if (!expected)
        return ::testing::AssertionFailure()
               << expected.error().message << " (create it with PENUMBRA_UPDATE_GOLDENS=1 make test)";
    const std::string goldenDriver = readManifest(name)["driver"];
    const bool sameDriver = goldenDriver == g_driver;
    const GoldenTolerance tol = sameDriver ? options.sameDriver : options.otherDriver;
    if (!sameDriver)
        std::printf("golden %s was made on '%s'; this is '%s': comparing with the looser tolerance %d/255, %.3f%% "
                    "of pixels\n",
                    name.c_str(), goldenDriver.c_str(), g_driver.c_str(), tol.maxAbs, 100.0 * tol.maxFractionOver);
    if (!expected->sameSize(actual))
        return ::testing::AssertionFailure()
               << name << ": size " << actual.width << "x" << actual.height << " differs from the golden's "
               << expected->width << "x" << expected->height;
    size_t over = 0;
    int worst = 0;
    for (size_t p = 0; p < actual.pixelCount(); ++p) {
        int pixelWorst = 0;
        for (size_t c = 0; c < 4; ++c)
            pixelWorst =
                std::max(pixelWorst, std::abs(int(actual.pixels[p * 4 + c]) - int(expected->pixels[p * 4 + c])));
        worst = std::max(worst, pixelWorst);
        over += pixelWorst > tol.maxAbs;
    }
    const double fraction = double(over) / double(actual.pixelCount());
    std::ostringstream summary;
    summary << name << ": max abs difference " << worst << "/255, " << over << " pixels (" << 100.0 * fraction
            << "%) over " << tol.maxAbs << "/255; allowed " << 100.0 * tol.maxFractionOver << "%";
    if (fraction <= tol.maxFractionOver) {
        std::printf("%s\n", summary.str().c_str());
        return ::testing::AssertionSuccess();
    }
    const fs::path dir = outputDir(name);
    (void)writePng(dir / "actual.png", actual);
    (void)writePng(dir / "expected.png", *expected);
    (void)writePng(dir / "diff.png", amplifiedDiff(actual, *expected, 16));
    return ::testing::AssertionFailure() << summary.str() << "; images in " << dir.string()
                                         << " (actual.png, expected.png, diff.png = 16 x |actual - expected|)";
}

ZTestResult zTest(const ImageF& mean, uint32_t spp, const ImageF& refMean, const ImageF& refVariance, uint32_t refSpp,
                  double alpha) {
    ZTestResult r;
    const double tests = double(mean.pixelCount()) * 3.0;
    r.perTestAlpha = 1.0 - std::pow(1.0 - alpha, 1.0 / tests); // Sidak
    size_t passed = 0;
    for (size_t p = 0; p < mean.pixelCount(); ++p) {
        bool ok = true;
        for (size_t c = 0; c < 3; ++c) {
            const size_t i = p * 4 + c;
            const double diff = double(mean.pixels[i]) - double(refMean.pixels[i]);
            // Variance of the difference of two independent means, both from the reference's
            // (far better estimated) per-sample variance.
            const double var = double(refVariance.pixels[i]) * (1.0 / spp + 1.0 / refSpp);
            if (!std::isfinite(diff)) {
                ok = false;
                continue;
            }
            if (var < 1e-14) { // deterministic pixel: both must agree to float precision
                ok = ok && std::fabs(diff) <= 1e-5 * std::max(1.0, std::fabs(double(refMean.pixels[i])));
                continue;
            }
            const double z = std::fabs(diff) / std::sqrt(var);
            r.worstZ = std::max(r.worstZ, z);
            ok = ok && std::erfc(z / std::sqrt(2.0)) >= r.perTestAlpha;
        }
        passed += ok;
    }
    r.failedPixels = mean.pixelCount() - passed;
    r.passFraction = double(passed) / double(mean.pixelCount());
    return r;
}

void writeReference(const std::string& name, const ImageF& mean, const ImageF& variance, uint32_t spp) {
    (void)writeExr(goldenDir() / (name + ".mean.exr"), mean);
    (void)writeExr(goldenDir() / (name + ".variance.exr"), variance);
    writeManifest(name, {{"driver", g_driver},
                         {"spp", std::to_string(spp)},
                         {"size", std::to_string(mean.width) + "x" + std::to_string(mean.height)}});
    std::printf("updated reference %s (%u spp)\n", name.c_str(), spp);
}

::testing::AssertionResult matchesReference(const std::string& name, const ImageF& mean, uint32_t spp,
                                            const ZTestOptions& options) {
    auto refMean = readExr(goldenDir() / (name + ".mean.exr"));
    auto refVar = readExr(goldenDir() / (name + ".variance.exr"));
    auto manifest = readManifest(name);
    if (!refMean || !refVar || manifest["spp"].empty())
        return ::testing::AssertionFailure() << "reference " << name << " is missing or unreadable"
                                             << " (create it with PENUMBRA_UPDATE_GOLDENS=1 make test)";
    if (!refMean->sameSize(mean) || !refVar->sameSize(mean))
        return ::testing::AssertionFailure() << name << ": size differs from the reference";
    if (manifest["driver"] != g_driver)
        std::printf("reference %s was made on '%s'; this is '%s'. %s\n", name.c_str(), manifest["driver"].c_str(),
                    g_driver.c_str(), options.otherDriverNote.c_str());
    const uint32_t refSpp = uint32_t(std::stoul(manifest["spp"]));
    const ZTestResult r = zTest(mean, spp, *refMean, *refVar, refSpp, options.alpha);
    std::ostringstream summary;
    summary << name << ": " << 100.0 * r.passFraction << "% of pixels pass the Z-test (" << r.failedPixels
            << " fail; per-test alpha " << r.perTestAlpha << " from alpha " << options.alpha
            << " Sidak-corrected; worst |z| " << r.worstZ << "); required " << 100.0 * options.minPassFraction << "%; "
            << spp << " spp against " << refSpp << " spp";
    if (r.passFraction >= options.minPassFraction) {
        std::printf("%s\n", summary.str().c_str());
        return ::testing::AssertionSuccess();
    }
    const fs::path dir = outputDir(name);
    (void)writeExr(dir / "actual.mean.exr", mean);
    (void)writeExr(dir / "expected.mean.exr", *refMean);
    // |mean - reference| / sigma per pixel (worst channel), z = 8 or more at full white.
    Image8 zmap(mean.width, mean.height);
    for (size_t p = 0; p < mean.pixelCount(); ++p) {
        double z = 0;
        for (size_t c = 0; c < 3; ++c) {
            const size_t i = p * 4 + c;
            const double d = std::fabs(double(mean.pixels[i]) - double(refMean->pixels[i]));
            const double sd = std::sqrt(double(refVar->pixels[i]) * (1.0 / spp + 1.0 / refSpp));
            z = std::max(z, sd > 1e-7 ? d / sd : (d > 1e-5 ? 8.0 : 0.0));
        }
        const uint8_t v = uint8_t(std::min(255.0, 32.0 * z));
        zmap.pixels[p * 4 + 0] = zmap.pixels[p * 4 + 1] = zmap.pixels[p * 4 + 2] = v;
        zmap.pixels[p * 4 + 3] = 255;
    }
    (void)writePng(dir / "diff.png", zmap);
    return ::testing::AssertionFailure() << summary.str() << "; images in " << dir.string()
                                         << " (actual/expected .mean.exr, diff.png = 32 x |z| per pixel)";
}

} // namespace penumbra::test
