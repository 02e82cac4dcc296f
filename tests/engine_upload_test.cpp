// Images filled where their texels lie (engine/vk/gpu_resources.h): in place
// with linear tiling on lavapipe, through a staging buffer on other devices
// (forced here with FillPath::kStaged). Both must hold the texels `fill`
// wrote at the pitches it was given.
#include "engine_fixture.h"

#include <cstring>

using namespace vkh;
using namespace vkh::test;

TEST_F(Engine, AnImageFilledInPlaceOrStagedHoldsWhatItsFillWrote) {
    // An odd size: lavapipe pads a linear image's rows (5 texels of 8 bytes
    // to 64), so the in-place path must write at the pitch it is given.
    const VkExtent3D e{5, 3, 4};
    const size_t texelBytes = 8; // RGBA16F
    auto value = [](uint32_t x, uint32_t y, uint32_t z, uint32_t c) {
        return uint16_t(0x3c00 + ((z * 16 + y) * 16 + x) * 4 + c); // finite halves, all unlike
    };
    for (FillPath path : {FillPath::kAuto, FillPath::kStaged}) {
        TexelPitch seen;
        Image im = createFilledImage(
            *gDevice, VK_IMAGE_TYPE_3D, e, VK_FORMAT_R16G16B16A16_SFLOAT, texelBytes,
            [&](void* texels, TexelPitch pitch) {
                seen = pitch;
                for (uint32_t z = 0; z < e.depth; ++z)
                    for (uint32_t y = 0; y < e.height; ++y) {
                        auto* row = reinterpret_cast<uint16_t*>(static_cast<uint8_t*>(texels) +
                                                                z * pitch.slice + y * pitch.row);
                        for (uint32_t x = 0; x < e.width; ++x)
                            for (uint32_t c = 0; c < 4; ++c)
                                row[x * 4 + c] = value(x, y, z, c);
                    }
            },
            VK_IMAGE_USAGE_TRANSFER_SRC_BIT, path);
        ASSERT_GE(seen.row, e.width * texelBytes);
        ASSERT_GE(seen.slice, seen.row * e.height);
        // Each path really taken: lavapipe is a CPU device, so kAuto writes
        // a mapped linear image there.
        const bool cpu = gDevice->properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
        EXPECT_EQ(im.mapped() != nullptr, path == FillPath::kAuto && cpu);
        if (path == FillPath::kStaged) {
            EXPECT_EQ(seen.row, e.width * texelBytes); // tightly packed
        }
        const std::vector<uint8_t> back = downloadImage(*gDevice, im, texelBytes);
        ASSERT_EQ(back.size(), size_t(e.width) * e.height * e.depth * texelBytes);
        for (uint32_t z = 0; z < e.depth; ++z)
            for (uint32_t y = 0; y < e.height; ++y)
                for (uint32_t x = 0; x < e.width; ++x)
                    for (uint32_t c = 0; c < 4; ++c) {
                        uint16_t v;
                        std::memcpy(&v, &back[(((z * e.height + y) * e.width + x) * 4 + c) * 2], 2);
                        ASSERT_EQ(v, value(x, y, z, c))
                            << (path == FillPath::kStaged ? "staged" : "in place") << " texel " << x
                            << "," << y << "," << z << " channel " << c;
                    }
    }
}
