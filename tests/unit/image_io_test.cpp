// PNG and EXR round trips, atomic writes, and clean errors for missing and damaged files.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "penumbra/image_io.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
    fs::path d = fs::path(PENUMBRA_TEST_OUTPUT_DIR) / "image_io";
    fs::create_directories(d);
    return d / name;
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
    Image8 bad;
    const auto path = scratch("never.png");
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

// Files from OpenEXR's fuzzing corpus: each must give an error naming the file, no crash.
TEST(ImageIo, DamagedExrFilesAreCleanErrors) {
    size_t count = 0;
    for (const auto& e : fs::directory_iterator(PENUMBRA_TEST_DATA_DIR "/damaged-exr")) {
        if (e.path().filename() == "LICENSE") continue;
        ++count;
        auto r = readExr(e.path());
        EXPECT_FALSE(r) << e.path() << " was accepted";
        if (!r) {
            EXPECT_NE(r.error().message.find(e.path().string()), std::string::npos) << r.error().message;
            EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << "one line: " << r.error().message;
            std::printf("%s\n", r.error().message.c_str());
        }
    }
    EXPECT_GE(count, 10u);
}
