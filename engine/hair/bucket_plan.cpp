#include "engine/hair/bucket_plan.h"

#include "shared/shared_types.h"

#include <algorithm>
#include <cmath>

namespace vkh {

std::vector<PixelRect> planBuckets(const uint32_t* tiles, uint32_t tx, uint32_t ty, uint32_t width,
                                   uint32_t height, uint64_t budget) {
    constexpr uint32_t T = VKH_COUNT_TILE;
    std::vector<PixelRect> out;
    uint64_t total = 0;
    for (uint32_t i = 0; i < tx * ty; ++i)
        total += tiles[i];
    if (total <= budget)
        return {{0, 0, width, height}};
    auto rowSum = [&](uint32_t y) {
        uint64_t sum = 0;
        for (uint32_t x = 0; x < tx; ++x)
            sum += tiles[y * tx + x];
        return sum;
    };
    uint32_t y = 0;
    while (y < ty) {
        uint64_t sum = rowSum(y);
        if (sum > budget) { // this row alone is too much: runs of tiles
            uint32_t x = 0;
            while (x < tx) {
                uint32_t x1 = x;
                uint64_t run = 0;
                while (x1 < tx && (x1 == x || run + tiles[y * tx + x1] <= budget))
                    run += tiles[y * tx + x1++];
                out.push_back(
                    {x * T, y * T, std::min(width, x1 * T), std::min(height, (y + 1) * T)});
                x = x1;
            }
            ++y;
            continue;
        }
        uint32_t y1 = y + 1;
        while (y1 < ty && sum + rowSum(y1) <= budget)
            sum += rowSum(y1++);
        out.push_back({0, y * T, width, std::min(height, y1 * T)});
        y = y1;
    }
    return out;
}

std::vector<PixelRect> splitOverflow(const PixelRect& r, uint64_t needed, uint64_t capacity) {
    const uint64_t parts = std::max<uint64_t>(2, (needed * 5 / 4 + capacity - 1) / capacity);
    const uint32_t w = r.x1 - r.x0, h = r.y1 - r.y0;
    uint32_t gx = std::max(1u, uint32_t(std::lround(std::sqrt(double(parts) * w / h))));
    gx = std::min(gx, w);
    uint32_t gy = std::min(h, uint32_t((parts + gx - 1) / gx));
    if (gx * gy < 2)
        gx = std::min(w, 2u), gy = gx >= 2 ? 1 : std::min(h, 2u);
    std::vector<PixelRect> out;
    for (uint32_t j = 0; j < gy; ++j)
        for (uint32_t i = 0; i < gx; ++i)
            out.push_back({r.x0 + w * i / gx, r.y0 + h * j / gy, r.x0 + w * (i + 1) / gx,
                           r.y0 + h * (j + 1) / gy});
    return out;
}

} // namespace vkh
