#include "texelgen/preview.h"

#include "common/png_file.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vkh::texelgen {

Status writePreview(const std::string& path, const FuzzyTexture& t, int axis) {
    if (lowerExtension(path) != ".png")
        return makeError(path, ": a preview is a PNG image: name it .png");
    // Panel axes: the two remaining cube axes, the vertical one drawn upwards.
    int u = axis == 0 ? 1 : 0;
    int v = axis == 2 ? 1 : 2;
    const uint32_t dims[3] = {t.nx, t.ny, t.nz};
    const uint32_t w = dims[u], h = dims[v], depth = dims[axis];
    std::vector<double> proj(size_t(w) * h, 0.0);
    auto cellIndex = [&](uint32_t a, uint32_t b, uint32_t c) {
        uint32_t p[3];
        p[u] = a, p[v] = b, p[axis] = c;
        return t.index(p[0], p[1], p[2]);
    };
    // Opacity scale: the average covered column gets an optical depth of 1.5.
    double columnSum = 0.0;
    size_t columns = 0;
    for (uint32_t b = 0; b < h; ++b)
        for (uint32_t a = 0; a < w; ++a) {
            double sum = 0.0;
            for (uint32_t c = 0; c < depth; ++c)
                sum += halfToFloat(t.density[cellIndex(a, b, c)]);
            if (sum > 0.0)
                columnSum += sum, ++columns;
        }
    const double kappa = columns ? 1.5 * double(columns) / columnSum : 1.0;
    double maxSlice = 0.0;
    for (uint32_t b = 0; b < h; ++b)
        for (uint32_t a = 0; a < w; ++a) {
            // Front-to-back alpha compositing along the axis (what a viewer
            // would see through the volume), nearer hair drawn brighter: a plain
            // sum of hundreds of overlapping strands washes out to grey.
            double sum = 0.0, transmit = 1.0;
            for (uint32_t c = 0; c < depth && transmit > 1e-3; ++c) {
                double rho = halfToFloat(t.density[cellIndex(a, b, c)]);
                double alpha = 1.0 - std::exp(-kappa * rho);
                sum += transmit * alpha * (1.0 - 0.9 * double(c) / double(depth));
                transmit *= 1.0 - alpha;
            }
            proj[size_t(b) * w + a] = sum;
            maxSlice =
                std::max(maxSlice, double(halfToFloat(t.density[cellIndex(a, b, depth / 2)])));
        }
    const uint32_t scale = std::max(1u, (256 + std::max(w, h) - 1) / std::max(w, h));
    const uint32_t gap = 4;
    const uint32_t W = 2 * w * scale + gap, H = h * scale;
    std::vector<uint8_t> img(size_t(W) * H * 3, 40);
    auto put = [&](uint32_t x, uint32_t y, double r, double g, double b) {
        uint8_t* p = &img[(size_t(y) * W + x) * 3];
        p[0] = uint8_t(std::lround(std::clamp(r, 0.0, 1.0) * 255.0));
        p[1] = uint8_t(std::lround(std::clamp(g, 0.0, 1.0) * 255.0));
        p[2] = uint8_t(std::lround(std::clamp(b, 0.0, 1.0) * 255.0));
    };
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < w * scale; ++x) {
            uint32_t a = x / scale, b = h - 1 - y / scale;
            double p = proj[size_t(b) * w + a];
            double val = std::sqrt(p);
            put(x, y, val, val, val);
            size_t ci = cellIndex(a, b, depth / 2);
            double d = maxSlice > 0.0 ? halfToFloat(t.density[ci]) / maxSlice : 0.0;
            double bright = std::sqrt(d);
            const auto& tg = t.tangent[ci];
            put(x + w * scale + gap, y, bright * (0.25 + 0.75 * std::abs(tg[0]) / 127.0),
                bright * (0.25 + 0.75 * std::abs(tg[1]) / 127.0),
                bright * (0.25 + 0.75 * std::abs(tg[2]) / 127.0));
        }
    return writePng(path, W, H, 3, img);
}

} // namespace vkh::texelgen
