#pragma once
// 8-bit PNG files in and out, through libstb (stb_image, stb_image_write).
// Writes are atomic (the file appears whole or not at all); reads refuse
// anything that is not a PNG, or larger than kMaxImagePixels, before decoding.
//
//   VKH_TRY(writePng("out.png", w, h, 4, rgba));      // rows top first
//   auto png = readPng("golden.png");                 // always 4 channels
//   if (!png) return png.error();
#include "common/result.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vkh {

// 16384² (the largest image vkhair renders): what a read of a PNG or an EXR
// may allocate.
inline constexpr uint64_t kMaxImagePixels = uint64_t(16384) * 16384;

// A path's extension in lower case, with its dot (".png"; "" for none):
// images are told apart by it.
std::string lowerExtension(const std::string& path);

// `pixels` holds width × height × channels bytes (channels 1..4: grey, grey
// and alpha, RGB, RGBA).
Status writePng(const std::string& path, uint32_t width, uint32_t height, int channels,
                std::span<const uint8_t> pixels);

struct Png8 {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba; // 4 bytes a pixel, straight alpha, rows top first
};
// Any PNG (grey, RGB, palette, with or without alpha, 8 or 16 bits), as RGBA8.
Result<Png8> readPng(const std::string& path);

} // namespace vkh
