#include "engine/frame/rgba_image.h"

#include "common/atomic_file.h"
#include "common/check.h"

#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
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

Status writeImage(const std::string& path, const RgbaImage& img) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext != ".png" && ext != ".exr")
        return makeError(path, ": unsupported image type '", ext, "' (use .png or .exr)");
    AtomicOutput out(path);
    auto file = OIIO::ImageOutput::create(path);
    if (!file)
        return makeError(path, ": cannot write: ", OIIO::geterror());
    bool ok;
    if (ext == ".png") {
        OIIO::ImageSpec spec(int(img.width), int(img.height), 4, OIIO::TypeDesc::UINT8);
        std::vector<uint8_t> px = toSrgb8(img);
        ok = file->open(out.tempPath(), spec) &&
             file->write_image(OIIO::TypeDesc::UINT8, px.data()) && file->close();
    } else {
        OIIO::ImageSpec spec(int(img.width), int(img.height), 4, OIIO::TypeDesc::HALF);
        spec.attribute("oiio:ColorSpace", "Linear");
        ok = file->open(out.tempPath(), spec) &&
             file->write_image(OIIO::TypeDesc::FLOAT, img.pixels.data()) && file->close();
    }
    if (!ok) // (the library names the temporary file: withoutTemporaryNames, where printed)
        return makeError(path, ": writing failed: ", file->geterror());
    return out.commit();
}

Result<RgbaImage> readImage(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        return makeError(path, ": cannot read image: ", OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels != 4)
        return makeError(path, ": expected 4 channels, found ", spec.nchannels);
    RgbaImage img(uint32_t(spec.width), uint32_t(spec.height));
    std::vector<uint8_t> px(size_t(spec.width) * size_t(spec.height) * 4);
    if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data()))
        return makeError(path, ": read failed: ", in->geterror());
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        float a = px[i * 4 + 3] / 255.0f;
        for (int c = 0; c < 3; ++c)
            img.pixels[i][c] = srgbToLinear(px[i * 4 + size_t(c)] / 255.0f) * a;
        img.pixels[i].a = a;
    }
    return img;
}

} // namespace vkh
