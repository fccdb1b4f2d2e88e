// penumbra-integration: a host application that owns its Vulkan instance and device, lends
// them to Penumbra and has the demo scene rendered into its own image, ordered by its own
// timeline semaphore; it reads the image back itself and writes a PNG. With --check it also
// renders the frame on a Penumbra-owned device and requires the same bits.
// Every failure is one line on stderr: "penumbra-integration: <what>: <problem>".
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <string_view>

#include "host_vulkan.h"
#include "penumbra/image_io.h"
#include "penumbra/renderer.h"
#include "penumbra/version.h"
#include "penumbra/vulkan_host.h"

namespace {

using penumbra::Error;
using penumbra::Image8;
using penumbra::Result;

constexpr const char* kUsage = "usage: penumbra-integration [--out FILE.png] [--width W] [--height H] [--check]\n"
                               "  --out FILE    the PNG the host's image is written to (default integration.png)\n"
                               "  --width W, --height H  image size (default 128x128)\n"
                               "  --check       also render on a Penumbra-owned device: the images must be identical\n"
                               "  --help        this text; --version: Penumbra's version, the device and driver\n"
                               "environment: PENUMBRA_VALIDATION=1 (validation layer, any message fails),\n"
                               "             PENUMBRA_DEVICE=INDEX|NAME (the device)\n";

struct Options {
    std::string out = "integration.png";
    uint32_t width = 128, height = 128;
    bool check = false;
    bool help = false;
    bool version = false;
};

// An error with the step it happened in: "<what>: <problem>".
Error during(const char* what, const Error& e) {
    return {e.kind, std::string(what) + ": " + e.message};
}

int fail(const Error& e) {
    std::fprintf(stderr, "penumbra-integration: %s\n", e.message.c_str());
    return e.kind == penumbra::ErrorKind::BadInput ? 2 : 1;
}

Result<uint32_t> parseSize(std::string_view option, std::string_view v) {
    uint32_t x = 0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (v.empty() || ec != std::errc() || end != v.data() + v.size() || x < 1 ||
        x > penumbra::RenderSettings::kMaxDimension)
        return penumbra::badInput(std::string(option) + ": expected an integer in 1..16384, got '" + std::string(v) +
                                  "'");
    return x;
}

Result<Options> parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "--check" || a == "--help" || a == "-h" || a == "--version") {
            (a == "--check" ? o.check : a == "--version" ? o.version : o.help) = true;
            continue;
        }
        if (a != "--out" && a != "--width" && a != "--height")
            return penumbra::badInput(std::string(a) + ": unknown option (--help lists them)");
        if (i + 1 == argc) return penumbra::badInput(std::string(a) + ": expects a value");
        const std::string_view v = argv[++i];
        if (a == "--out") {
            o.out = std::string(v);
            continue;
        }
        auto size = parseSize(a, v);
        PENUMBRA_TRY(size);
        (a == "--width" ? o.width : o.height) = *size;
    }
    return o;
}

// penumbra-render's defaults at the sample's size, with a few samples of antialiasing.
penumbra::RenderSettings frameSettings(const Options& o) {
    penumbra::RenderSettings s;
    s.width = o.width, s.height = o.height;
    s.spp = 4;
    s.quality = penumbra::Quality::Raster;
    s.encoding = penumbra::OutputEncoding::SrgbFramebuffer; // the _SRGB target's encoding
    s.readBackRadiance = false;                             // the host's image is the result
    return s;
}

// The lent-device half: Penumbra on the host's device, into the host's image. The
// PreparedScene, then the Renderer, go before the function returns: before the host's objects.
Result<Image8> renderOnHostDevice(integration::HostVulkan& host, const penumbra::RenderSettings& s) {
    auto renderer = penumbra::Renderer::createOnHostDevice(host.lent());
    if (!renderer) return during("Renderer::create (host device)", renderer.error());
    auto prepared = renderer->prepare(penumbra::makeDemoScene());
    if (!prepared) return during("Renderer::prepare", prepared.error());
    // Returns once the GPU work is done: the semaphore is signalled, the image in newLayout.
    auto out = renderer->render(*prepared, s, host.renderTarget());
    if (!out) return during("Renderer::render (host image)", out.error());
    auto image = host.readBack();
    if (!image) return during("readback", image.error());
    return image;
}

// The same frame on a device Penumbra creates and owns (the same physical device, by name).
Result<Image8> renderOnOwnDevice(const std::string& deviceName, bool validation, const penumbra::RenderSettings& s) {
    auto renderer = penumbra::Renderer::create(penumbra::RendererCreateInfo{validation, deviceName});
    if (!renderer) return during("Renderer::create (own device)", renderer.error());
    auto out = renderer->render(penumbra::makeDemoScene(), s);
    if (!out) return during("Renderer::render (own device)", out.error());
    if (renderer->validationMessageCount() > 0)
        return penumbra::renderFailure("validation: " + std::to_string(renderer->validationMessageCount()) +
                                       " message(s) on Penumbra's own device (printed above)");
    return std::move(out->display);
}

// A test that passes on a black or flat image proves nothing: the demo scene has a sky, a
// tiled ground and ten spheres, so it has both brightness and many colours.
Result<void> checkNonTrivial(const Image8& img) {
    double sum = 0;
    std::set<uint32_t> colours;
    for (size_t i = 0; i < img.pixelCount(); ++i) {
        const uint8_t* p = &img.pixels[i * 4];
        sum += p[0] + p[1] + p[2];
        colours.insert(uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]);
    }
    const double mean = sum / (3.0 * double(img.pixelCount()));
    std::printf("host image: mean %.1f/255, %zu distinct colours\n", mean, colours.size());
    if (mean < 16.0 || colours.size() < 256)
        return penumbra::renderFailure("the image is essentially black or uniform (mean " + std::to_string(mean) +
                                       "/255, " + std::to_string(colours.size()) +
                                       " colours; expected a mean of at least 16 and 256 colours)");
    return {};
}

// Both images are 8-bit RGBA from the same driver and code: every channel must match.
Result<void> compare(const Image8& host, const Image8& own) {
    if (!host.sameSize(own)) return penumbra::renderFailure("the images differ in size");
    size_t differing = 0;
    int maxDiff = 0;
    for (size_t i = 0; i < host.pixelCount(); ++i) {
        int d = 0;
        for (size_t c = 0; c < 4; ++c)
            d = std::max(d, std::abs(int(host.pixels[i * 4 + c]) - int(own.pixels[i * 4 + c])));
        differing += d > 0;
        maxDiff = std::max(maxDiff, d);
    }
    std::printf("host device vs Penumbra's own device: %zu of %zu pixels differ, max difference %d/255\n", differing,
                host.pixelCount(), maxDiff);
    if (differing > 0)
        return penumbra::renderFailure(std::to_string(differing) + " pixels differ (max difference " +
                                       std::to_string(maxDiff) + "/255); expected identical images");
    return {};
}

bool envFlag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

// Everything that needs the host's Vulkan objects; they are destroyed when it returns.
int run(const Options& o, bool validation) {
    const char* device = std::getenv("PENUMBRA_DEVICE");
    auto host = integration::HostVulkan::create(validation, device ? device : "");
    if (!host) return fail(during("host device", host.error()));
    if (auto t = (*host)->createTarget(o.width, o.height); !t) return fail(during("host image", t.error()));

    const penumbra::RenderSettings settings = frameSettings(o);
    auto image = renderOnHostDevice(**host, settings);
    if (!image) return fail(image.error());
    if (auto w = penumbra::writePng(o.out, *image); !w) return fail(during("--out", w.error()));
    std::printf("wrote %s (%ux%u, rendered on %s)\n", o.out.c_str(), o.width, o.height, (*host)->deviceName().c_str());
    if (!o.check) return 0;

    if (auto t = checkNonTrivial(*image); !t) return fail(during("--check", t.error()));
    auto own = renderOnOwnDevice((*host)->deviceName(), validation, settings);
    if (!own) return fail(own.error());
    if (auto c = compare(*image, *own); !c) {
        const std::string ownPath = o.out + ".own.png"; // beside the host's image, to look at
        if (penumbra::writePng(ownPath, *own)) std::printf("wrote %s (Penumbra's own device)\n", ownPath.c_str());
        return fail(during("--check", c.error()));
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    auto options = parse(argc, argv);
    if (!options) return fail(options.error());
    if (options->help) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    if (options->version) { // the device Penumbra would pick; the host's is chosen the same way
        std::fputs(penumbra::versionReport("penumbra-integration").c_str(), stdout);
        return 0;
    }
    static const char* const kPng[] = {".png", nullptr};
    if (auto ok = penumbra::checkOutputPath(options->out, kPng); !ok) return fail(during("--out", ok.error()));

    const bool validation = envFlag("PENUMBRA_VALIDATION");
    const int rc = run(*options, validation);
    // Counted last: messages during the host's own vkDestroyDevice and vkDestroyInstance too.
    if (validation && integration::hostValidationMessages() > 0) {
        std::fprintf(stderr, "penumbra-integration: validation: %zu message(s) on the host's device (printed above)\n",
                     integration::hostValidationMessages());
        return rc ? rc : 1;
    }
    return rc;
}
