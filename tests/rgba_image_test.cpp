// RGBA images (engine/frame/rgba_image.h): the antialiasing box filter, and
// PNG and EXR files out and back in (common/png_file.h for the PNG bytes).
#include "common/png_file.h"
#include "engine/frame/rgba_image.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

using namespace vkh;

TEST(BoxDownsample, AveragesEachBlock) {
    RgbaImage img(4, 2);
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x)
            img.at(x, y) = glm::vec4(float(x + 4 * y), 1.0f, 0.0f, x < 2 ? 1.0f : 0.0f);
    RgbaImage half = boxDownsample(img, 2);
    ASSERT_EQ(half.width, 2u);
    ASSERT_EQ(half.height, 1u);
    EXPECT_FLOAT_EQ(half.at(0, 0).r, (0 + 1 + 4 + 5) / 4.0f);
    EXPECT_FLOAT_EQ(half.at(1, 0).r, (2 + 3 + 6 + 7) / 4.0f);
    EXPECT_FLOAT_EQ(half.at(0, 0).a, 1.0f);
    EXPECT_FLOAT_EQ(half.at(1, 0).a, 0.0f);
}

namespace {

std::string tempPath(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / "vkhair_rgba_image_test";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

// A premultiplied gradient with every alpha from 0 to 1.
RgbaImage gradient(uint32_t w, uint32_t h) {
    RgbaImage img(w, h);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const float a = float(y) / float(h - 1);
            img.at(x, y) =
                glm::vec4(float(x) / float(w - 1), 0.5f, 1.0f - float(x) / float(w), 1.0f) * a;
        }
    return img;
}

} // namespace

TEST(ImageFiles, ExrRoundTripsLinearPremultipliedAtHalfPrecision) {
    const RgbaImage img = gradient(37, 11); // odd sizes: rows are not padded
    const std::string path = tempPath("gradient.exr");
    ASSERT_TRUE(writeImage(path, img));
    auto back = readImage(path);
    ASSERT_TRUE(back) << back.error().message;
    ASSERT_EQ(back->width, 37u);
    ASSERT_EQ(back->height, 11u);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 4; ++c) // half: 11 significant bits
            ASSERT_NEAR(back->pixels[i][c], img.pixels[i][c], 1e-3f * img.pixels[i][c] + 1e-7f)
                << "pixel " << i << " channel " << c;
}

TEST(ImageFiles, PngAndExrOfOneImageReadBackAlike) {
    // The same render written both ways must read back as the same linear
    // premultiplied colour: likeness measures take either (an EXR read as if
    // it were sRGB came out 0.16 RMS from its own PNG).
    const RgbaImage img = gradient(64, 64);
    const std::string png = tempPath("same.png"), exr = tempPath("same.exr");
    ASSERT_TRUE(writeImage(png, img));
    ASSERT_TRUE(writeImage(exr, img));
    auto a = readImage(png), b = readImage(exr);
    ASSERT_TRUE(a && b);
    double worst = 0.0;
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 4; ++c)
            worst = std::max(worst, double(std::abs(a->pixels[i][c] - b->pixels[i][c])));
    EXPECT_LT(worst, 0.01); // 8-bit sRGB: at most half a step, 1/255 at the top end
    EXPECT_GT(worst, 0.0);  // (the PNG is quantized: the two paths really differ)
}

TEST(ImageFiles, PngKeepsEightBitSrgbStraightAlpha) {
    RgbaImage img(2, 1);
    img.at(0, 0) = glm::vec4(0.2159f, 0.0f, 1.0f, 1.0f); // sRGB 128, 0, 255
    img.at(1, 0) = glm::vec4(0.25f, 0.25f, 0.25f, 0.5f); // straight 0.5: sRGB 188
    const std::string path = tempPath("two.png");
    ASSERT_TRUE(writeImage(path, img));
    auto png = readPng(path);
    ASSERT_TRUE(png) << png.error().message;
    const std::vector<uint8_t> expect = {128, 0, 255, 255, 188, 188, 188, 128};
    EXPECT_EQ(png->rgba, expect);
}

TEST(ImageFiles, BadFilesAreRefusedWithTheirName) {
    const std::string notPng = tempPath("text.png");
    writeBytes(notPng, "hello, not an image");
    auto a = readImage(notPng);
    ASSERT_FALSE(a);
    EXPECT_NE(a.error().message.find("text.png: not a PNG"), std::string::npos)
        << a.error().message;

    // A PNG signature and an IHDR that claims 100000 x 100000: refused from the
    // header, before anything is allocated.
    std::string huge("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\x06\0\0\0"
                     "\0\0\0\0",
                     33);
    const std::string hugePath = tempPath("huge.png");
    writeBytes(hugePath, huge);
    auto b = readImage(hugePath);
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().message.find("larger than vkhair reads"), std::string::npos)
        << b.error().message;

    // A PNG with bytes changed inside its data (tests/data/png_without_reason.png,
    // from a mutation run), which stb refuses without a reason: a message
    // naming the file, not a crash (the null reason once segfaulted). Before any other
    // decode fails: stb keeps the last reason for the process.
    auto f = readImage(std::string(VKHAIR_SOURCE_DIR) + "/tests/data/png_without_reason.png");
    ASSERT_FALSE(f);
    EXPECT_NE(f.error().message.find("png_without_reason.png: cannot decode the PNG"),
              std::string::npos)
        << f.error().message;

    // A good PNG cut short: an error, not a crash.
    const std::string good = tempPath("good.png"), cut = tempPath("cut.png");
    ASSERT_TRUE(writeImage(good, gradient(32, 32)));
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    writeBytes(cut, bytes.substr(0, bytes.size() / 2));
    auto c = readImage(cut);
    EXPECT_FALSE(c);

    const std::string badExr = tempPath("bad.exr");
    writeBytes(badExr, "v/1\x01 not really an EXR");
    auto d = readImage(badExr);
    ASSERT_FALSE(d);
    EXPECT_NE(d.error().message.find("bad.exr"), std::string::npos) << d.error().message;

    auto e = readImage(tempPath("missing.png"));
    ASSERT_FALSE(e);
    EXPECT_NE(e.error().message.find("missing.png"), std::string::npos);

    EXPECT_FALSE(writeImage(tempPath("x.tif"), gradient(4, 4)));
}
