#pragma once
// Screen buckets (thesis §7.4): a frame whose per-pixel lists need more nodes
// than the pool holds is drawn as rectangles that each fit.
//
//   // tiles: nodes each VKH_COUNT_TILE² tile will get (the counting pre-pass)
//   std::vector<PixelRect> buckets = planBuckets(tiles, tx, ty, w, h, capacity * 9 / 10);
//   // a bucket that still overflowed (the counter says `needed`):
//   for (PixelRect part : splitOverflow(bucket, needed, capacity)) redo(part);
#include <cstdint>
#include <vector>

namespace vkh {

// [x0, x1) × [y0, y1) in pixels.
struct PixelRect {
    uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    uint64_t area() const { return uint64_t(x1 - x0) * (y1 - y0); }
    bool operator==(const PixelRect&) const = default;
};

// Strips of whole tile rows whose counts add up to at most `budget`; a row
// over budget on its own is cut into runs of tiles; a single tile over budget
// is its own bucket. The rectangles tile the frame exactly, in row order.
std::vector<PixelRect> planBuckets(const uint32_t* tiles, uint32_t tilesX, uint32_t tilesY,
                                   uint32_t width, uint32_t height, uint64_t budget);

// A bucket that needed `needed` nodes of a pool of `capacity` cut into a grid
// of parts, about square in pixels, each expected to fit with a quarter's
// headroom: at least 2 parts (unless the rectangle is one pixel), tiling it exactly.
std::vector<PixelRect> splitOverflow(const PixelRect& r, uint64_t needed, uint64_t capacity);

} // namespace vkh
