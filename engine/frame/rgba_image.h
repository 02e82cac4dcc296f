#pragma once
// A CPU image of premultiplied linear RGBA floats, and its output to PNG
// (straight alpha, sRGB, 8 bits) or EXR (linear, premultiplied, half), chosen
// by extension, written atomically.
//
//   RgbaImage img(256, 256);
//   img.at(x, y) = {r, g, b, a};
//   VKH_TRY(writeImage("out.png", img));
#include "common/result.h"

#include <cstdint>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

namespace vkh {

struct RgbaImage {
    uint32_t width = 0, height = 0;
    std::vector<glm::vec4> pixels; // row-major, top row first
    RgbaImage() = default;
    RgbaImage(uint32_t w, uint32_t h) : width(w), height(h), pixels(size_t(w) * h, glm::vec4(0)) {}
    glm::vec4& at(uint32_t x, uint32_t y) { return pixels[size_t(y) * width + x]; }
    const glm::vec4& at(uint32_t x, uint32_t y) const { return pixels[size_t(y) * width + x]; }
};

// The mean of each n×n block (premultiplied, so a box filter is exact for
// coverage): a supersampled frame down to its output size. n divides both sides.
RgbaImage boxDownsample(const RgbaImage& img, uint32_t n);

float linearToSrgb(float v);
float srgbToLinear(float v);
// 8-bit straight-alpha sRGB RGBA, as written to PNG.
std::vector<uint8_t> toSrgb8(const RgbaImage& img);

Status writeImage(const std::string& path, const RgbaImage& img);
// Reads an image back to premultiplied linear floats: a PNG as writeImage
// writes it (sRGB, straight alpha, any channel count) or an EXR (linear,
// premultiplied; its RGB and, if it has one, A), by extension.
Result<RgbaImage> readImage(const std::string& path);

} // namespace vkh
