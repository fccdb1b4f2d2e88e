// PNG and EXR round trips, atomic writes, EXR layouts written by OpenEXR (scanline, tiled,
// mip-mapped, half, float, Y, RGB, RGBA), and clean, fast errors for missing and damaged files.
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfTiledOutputFile.h>
#include <ImfTiledRgbaFile.h>
#include <gtest/gtest.h>
#include <half.h>

#include "penumbra/image_io.h"
#include "test_util.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
    return penumbra::test::scratchPath("image_io", name);
}
} // namespace

TEST(ImageIo, PngRoundTripIsExact) {
    Image8 img(7, 5);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = uint8_t(i * 37 + 11);
    const auto path = scratch("roundtrip.png");
    ASSERT_TRUE(writePng(path, img));
    auto back = readPng(path);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->width, 7u);
    EXPECT_EQ(back->height, 5u);
    EXPECT_EQ(back->pixels, img.pixels);
}

TEST(ImageIo, ExrRoundTripFloatExactHalfWithinPrecision) {
    ImageF img(9, 4);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = 0.001f * float(i * i) + 1e-4f;
    const auto f32 = scratch("roundtrip32.exr"), f16 = scratch("roundtrip16.exr");
    ASSERT_TRUE(writeExr(f32, img, ExrPixelType::Float));
    ASSERT_TRUE(writeExr(f16, img, ExrPixelType::Half));
    auto a = readExr(f32);
    auto b = readExr(f16);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->pixels, img.pixels);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        EXPECT_NEAR(b->pixels[i], img.pixels[i], img.pixels[i] * 1e-3f) << "half has 11 significant bits";
}

TEST(ImageIo, FailedWriteLeavesNoFile) {
    Image8 img(2, 2);
    auto r = writePng("/nonexistent-folder/x.png", img);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("/nonexistent-folder/x.png"), std::string::npos) << r.error().message;
    EXPECT_FALSE(fs::exists("/nonexistent-folder/x.png"));
    // A malformed image is refused before anything is written, and leaves no temporary file.
    // A folder of its own: other tests (separate processes under ctest -j) write atomically,
    // through temporary files, into the shared scratch folder at the same time.
    Image8 bad;
    const auto path = penumbra::test::scratchPath("image_io_no_file", "never.png");
    fs::remove(path);
    EXPECT_FALSE(writePng(path, bad));
    EXPECT_FALSE(fs::exists(path));
    for (const auto& e : fs::directory_iterator(path.parent_path()))
        EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(ImageIo, CheckOutputPath) {
    static const char* const kExt[] = {".png", ".exr", nullptr};
    EXPECT_TRUE(checkOutputPath(scratch("ok.png"), kExt));
    EXPECT_TRUE(checkOutputPath("relative.EXR", kExt));
    EXPECT_FALSE(checkOutputPath("/nonexistent/dir/x.png", kExt));
    EXPECT_FALSE(checkOutputPath(scratch("x.jpg"), kExt));
    EXPECT_FALSE(checkOutputPath(scratch(""), kExt));
}

TEST(ImageIo, MissingAndNonImageFilesAreCleanErrors) {
    auto missing = readExr("/nonexistent/env.exr");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().kind, ErrorKind::BadInput);
    const auto text = scratch("not-an-image.exr");
    std::ofstream(text) << "hello";
    auto notExr = readExr(text);
    ASSERT_FALSE(notExr);
    EXPECT_NE(notExr.error().message.find(text.string()), std::string::npos);
    auto notPng = readPng(text);
    ASSERT_FALSE(notPng);
    EXPECT_NE(notPng.error().message.find("not a readable PNG"), std::string::npos) << notPng.error().message;
}

// Files from OpenEXR's fuzzing corpus: each must give one error line naming the file, no
// crash, in under a second. The repository holds the small ones; the shared assets (where
// present) add a 1.7 MB one.
TEST(ImageIo, DamagedExrFilesAreQuickCleanErrors) {
    size_t count = 0;
    double slowest = 0;
    auto check = [&](const fs::path& dir) {
        for (const auto& e : fs::directory_iterator(dir)) {
            if (e.path().filename() == "LICENSE") continue;
            ++count;
            const auto t0 = std::chrono::steady_clock::now();
            auto r = readExr(e.path());
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            slowest = std::max(slowest, s);
            EXPECT_LT(s, 1.0) << e.path();
            EXPECT_FALSE(r) << e.path() << " was accepted";
            if (!r) {
                EXPECT_NE(r.error().message.find(e.path().string()), std::string::npos) << r.error().message;
                EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << "one line: " << r.error().message;
                std::printf("%.4f s  %s\n", s, r.error().message.c_str());
            }
        }
    };
    check(PENUMBRA_TEST_DATA_DIR "/damaged-exr");
    EXPECT_GE(count, 10u);
    const fs::path shared = "/work/shared/assets/damaged-exr";
    if (fs::is_directory(shared))
        check(shared);
    else
        std::printf("%s not present: checked the repository's %zu files only\n", shared.c_str(), count);
    std::printf("%zu damaged files, slowest %.4f s\n", count, slowest);
}

namespace {

// An EXR layout the reader must handle, written by OpenEXR itself.
struct ExrLayout {
    const char* name;
    bool tiled;
    Imf::LevelMode levels;
    Imf::PixelType type;
    std::string channels; // "RGBA", "RGB" or "Y"
    Imath::V2i origin;    // data window's top-left corner
};
constexpr int kLayoutW = 37, kLayoutH = 23; // not a multiple of the 16 x 8 tiles

// Channel c of pixel (x, y) (data-window relative) at level (lx, ly): every level differs,
// so reading the wrong level shows.
float layoutValue(int x, int y, int c, int lx, int ly) {
    return 0.25f + float(x) / 64.0f + float(y) / 32.0f + float(c) / 8.0f + 100.0f * float(lx + 2 * ly);
}

// Fills one level into per-channel buffers and inserts them, addressed relative to `dw`.
void fillLevel(Imf::FrameBuffer& fb, std::vector<std::vector<char>>& store, const ExrLayout& L, const Imath::Box2i& dw,
               int lx, int ly) {
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    const size_t bytes = L.type == Imf::HALF ? sizeof(half) : sizeof(float);
    for (size_t c = 0; c < L.channels.size(); ++c) {
        std::vector<char>& buf = store.emplace_back(size_t(w) * size_t(h) * bytes);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float v = layoutValue(x, y, int(c), lx, ly);
                char* p = &buf[(size_t(y) * size_t(w) + size_t(x)) * bytes];
                if (L.type == Imf::HALF) {
                    const half hv(v);
                    std::memcpy(p, &hv, sizeof hv);
                } else {
                    std::memcpy(p, &v, sizeof v);
                }
            }
        const intptr_t base = reinterpret_cast<intptr_t>(buf.data()) - intptr_t(dw.min.x) * intptr_t(bytes) -
                              intptr_t(dw.min.y) * intptr_t(bytes) * w;
        fb.insert(std::string(1, L.channels[c]),
                  Imf::Slice(L.type, reinterpret_cast<char*>(base), bytes, bytes * size_t(w)));
    }
}

void writeLayout(const fs::path& path, const ExrLayout& L) {
    const Imath::Box2i dw(L.origin, L.origin + Imath::V2i(kLayoutW - 1, kLayoutH - 1));
    Imf::Header header(dw, dw);
    for (char c : L.channels)
        header.channels().insert(std::string(1, c), Imf::Channel(L.type));
    if (!L.tiled) {
        Imf::FrameBuffer fb;
        std::vector<std::vector<char>> store;
        fillLevel(fb, store, L, dw, 0, 0);
        Imf::OutputFile out(path.c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(kLayoutH);
        return;
    }
    header.setTileDescription(Imf::TileDescription(16, 8, L.levels));
    Imf::TiledOutputFile out(path.c_str(), header);
    for (int ly = 0; ly < out.numYLevels(); ++ly)
        for (int lx = 0; lx < out.numXLevels(); ++lx) {
            if (L.levels != Imf::RIPMAP_LEVELS && lx != ly) continue;
            Imf::FrameBuffer fb;
            std::vector<std::vector<char>> store;
            fillLevel(fb, store, L, out.dataWindowForLevel(lx, ly), lx, ly);
            out.setFrameBuffer(fb);
            out.writeTiles(0, out.numXTiles(lx) - 1, 0, out.numYTiles(ly) - 1, lx, ly);
        }
}

} // namespace

// Scanline and tiled; one level, mip-mapped and rip-mapped (read at level 0); RGBA, RGB and
// Y; half and float; a data window away from the origin.
TEST(ImageIo, ExrLayoutsReadAtLevelZero) {
    const ExrLayout layouts[] = {
        {"scanline-float-rgba", false, Imf::ONE_LEVEL, Imf::FLOAT, "RGBA", {0, 0}},
        {"scanline-half-rgb", false, Imf::ONE_LEVEL, Imf::HALF, "RGB", {0, 0}},
        {"scanline-float-y", false, Imf::ONE_LEVEL, Imf::FLOAT, "Y", {0, 0}},
        {"scanline-half-rgba-offset", false, Imf::ONE_LEVEL, Imf::HALF, "RGBA", {-3, 5}},
        {"tiled-float-rgb", true, Imf::ONE_LEVEL, Imf::FLOAT, "RGB", {0, 0}},
        {"tiled-half-rgba-mipmap", true, Imf::MIPMAP_LEVELS, Imf::HALF, "RGBA", {0, 0}},
        {"tiled-float-y-mipmap-offset", true, Imf::MIPMAP_LEVELS, Imf::FLOAT, "Y", {7, -2}},
        {"tiled-half-rgb-ripmap", true, Imf::RIPMAP_LEVELS, Imf::HALF, "RGB", {0, 0}},
    };
    for (const ExrLayout& L : layouts) {
        const auto path = scratch(std::string(L.name) + ".exr");
        ASSERT_NO_THROW(writeLayout(path, L)) << L.name;
        auto img = readExr(path);
        ASSERT_TRUE(img) << L.name << ": " << img.error().message;
        ASSERT_EQ(img->width, uint32_t(kLayoutW)) << L.name;
        ASSERT_EQ(img->height, uint32_t(kLayoutH)) << L.name;
        const float tolerance = L.type == Imf::HALF ? 2e-3f : 0.0f; // half: 11 significant bits, values < 4
        size_t wrong = 0;
        for (int y = 0; y < kLayoutH; ++y)
            for (int x = 0; x < kLayoutW; ++x)
                for (int c = 0; c < 4; ++c) {
                    // Y is grey in R, G and B; a missing alpha is 1.
                    const int fileChannel =
                        L.channels == "Y" ? (c < 3 ? 0 : -1) : (c < int(L.channels.size()) ? c : -1);
                    const float want = fileChannel < 0 ? 1.0f : layoutValue(x, y, fileChannel, 0, 0);
                    wrong += std::abs(img->at(uint32_t(x), uint32_t(y))[c] - want) > tolerance * want;
                }
        EXPECT_EQ(wrong, 0u) << L.name << ": values differ from level 0";
        std::printf("%s: %ux%u at level 0, values match\n", L.name, img->width, img->height);
    }
}

// The RGBA convenience writer, as an application would make a mip-mapped environment.
TEST(ImageIo, TiledRgbaMipmapFileReadsLevelZero) {
    const auto path = scratch("tiledrgba-mipmap.exr");
    {
        Imf::TiledRgbaOutputFile out(path.c_str(), 64, 32, 16, 16, Imf::MIPMAP_LEVELS, Imf::ROUND_DOWN);
        for (int level = 0; level < out.numLevels(); ++level) {
            const int w = out.levelWidth(level), h = out.levelHeight(level);
            std::vector<Imf::Rgba> px(size_t(w) * size_t(h), Imf::Rgba(half(float(level) + 0.5f), 0.25f, 0.125f, 1.0f));
            px[0].g = 2.0f; // top-left texel of every level
            out.setFrameBuffer(px.data(), 1, size_t(w));
            out.writeTiles(0, out.numXTiles(level) - 1, 0, out.numYTiles(level) - 1, level);
        }
        ASSERT_EQ(out.numLevels(), 7);
    }
    auto img = readExr(path);
    ASSERT_TRUE(img) << img.error().message;
    EXPECT_EQ(img->width, 64u);
    EXPECT_EQ(img->height, 32u);
    EXPECT_EQ(img->at(5, 7)[0], 0.5f) << "level 0 holds R = 0.5";
    EXPECT_EQ(img->at(0, 0)[1], 2.0f);
    EXPECT_EQ(img->at(63, 31)[2], 0.125f);
}

// OpenEXR's StageEnvLatLong.exr (tiled, mip-mapped, 1000 x 500, 2.4 MB; tests/data/env)
// loads at level 0.
TEST(ImageIo, StageEnvLatLongLoadsAtLevelZero) {
    const fs::path stage = PENUMBRA_TEST_DATA_DIR "/env/StageEnvLatLong.exr";
    const auto t0 = std::chrono::steady_clock::now();
    auto img = readExr(stage);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(img) << img.error().message;
    EXPECT_EQ(img->width, 1000u);
    EXPECT_EQ(img->height, 500u);
    std::printf("%s: %ux%u at level 0 in %.3f s\n", stage.c_str(), img->width, img->height, s);
}
