#include "engine/frame/rgba_image.h"

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/png_file.h"

#include <ImfRgbaFile.h>
#include <algorithm>
#include <cmath>
#include <glm/vec3.hpp>

namespace vkh {

RgbaImage boxDownsample(const RgbaImage& img, uint32_t n) {
    VKH_ASSERT(n >= 1 && img.width % n == 0 && img.height % n == 0);
    if (n == 1)
        return img;
    RgbaImage out(img.width / n, img.height / n);
    const float inv = 1.0f / float(n * n);
    for (uint32_t y = 0; y < out.height; ++y)
        for (uint32_t x = 0; x < out.width; ++x) {
            glm::vec4 sum(0.0f);
            for (uint32_t j = 0; j < n; ++j)
                for (uint32_t i = 0; i < n; ++i)
                    sum += img.at(x * n + i, y * n + j);
            out.at(x, y) = sum * inv;
        }
    return out;
}

float linearToSrgb(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float srgbToLinear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

std::vector<uint8_t> toSrgb8(const RgbaImage& img) {
    std::vector<uint8_t> out(img.pixels.size() * 4);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        glm::vec4 p = img.pixels[i];
        float a = std::clamp(p.a, 0.0f, 1.0f);
        glm::vec3 rgb = a > 0.0f ? glm::vec3(p) / a : glm::vec3(0.0f);
        for (int c = 0; c < 3; ++c)
            out[i * 4 + size_t(c)] = uint8_t(std::lround(linearToSrgb(rgb[c]) * 255.0f));
        out[i * 4 + 3] = uint8_t(std::lround(a * 255.0f));
    }
    return out;
}

namespace {

// EXR holds linear premultiplied colour, as RgbaImage does: half floats,
// ZIP-compressed (OpenEXR's default), written atomically.
Status writeExr(const std::string& path, const RgbaImage& img) {
    std::vector<Imf::Rgba> px(img.pixels.size());
    for (size_t i = 0; i < px.size(); ++i) {
        const glm::vec4& p = img.pixels[i];
        px[i] = Imf::Rgba(half(p.r), half(p.g), half(p.b), half(p.a));
    }
    AtomicOutput out(path);
    try {
        Imf::RgbaOutputFile file(out.tempPath().c_str(), int(img.width), int(img.height),
                                 Imf::WRITE_RGBA);
        file.setFrameBuffer(px.data(), 1, img.width);
        file.writePixels(int(img.height));
    } catch (const std::exception& e) {
        return makeError(path, ": writing failed: ", withoutTemporaryNames(e.what()));
    }
    return out.commit();
}

Result<RgbaImage> readExr(const std::string& path) {
    try {
        Imf::RgbaInputFile file(path.c_str());
        if (!(file.channels() & Imf::WRITE_RGB))
            return makeError(path, ": the EXR has no R, G and B channels (vkhair reads RGB(A) "
                                   "images, not layered or single-channel ones)");
        const Imath::Box2i dw = file.dataWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        // The header first, so a file that claims a huge size allocates nothing.
        if (w <= 0 || h <= 0 || uint64_t(w) * uint64_t(h) > kMaxImagePixels)
            return makeError(path, ": a ", w, "x", h, " EXR is larger than vkhair reads (at most ",
                             kMaxImagePixels, " pixels)");
        std::vector<Imf::Rgba> px(size_t(w) * size_t(h));
        // The frame buffer is addressed by data-window coordinates.
        file.setFrameBuffer(px.data() - int64_t(dw.min.x) - int64_t(dw.min.y) * w, 1, size_t(w));
        file.readPixels(dw.min.y, dw.max.y);
        RgbaImage img{uint32_t(w), uint32_t(h)};
        for (size_t i = 0; i < px.size(); ++i)
            img.pixels[i] = glm::vec4(float(px[i].r), float(px[i].g), float(px[i].b),
                                      float(px[i].a)); // a missing A reads as 1
        return img;
    } catch (const std::exception& e) {
        return makeError(path, ": cannot read image: ", e.what());
    }
}

} // namespace

Status writeImage(const std::string& path, const RgbaImage& img) {
    const std::string ext = lowerExtension(path);
    if (ext == ".png")
        return writePng(path, img.width, img.height, 4, toSrgb8(img));
    if (ext == ".exr")
        return writeExr(path, img);
    return makeError(path, ": unsupported image type '", ext, "' (use .png or .exr)");
}

Result<RgbaImage> readImage(const std::string& path) {
    if (lowerExtension(path) == ".exr")
        return readExr(path);
    auto png = readPng(path);
    if (!png)
        return png.error();
    RgbaImage img(png->width, png->height);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        const uint8_t* p = &png->rgba[i * 4];
        const float a = p[3] / 255.0f;
        for (int c = 0; c < 3; ++c)
            img.pixels[i][c] = srgbToLinear(p[c] / 255.0f) * a;
        img.pixels[i].a = a;
    }
    return img;
}

} // namespace vkh
