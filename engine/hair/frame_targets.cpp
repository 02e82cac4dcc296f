#include "engine/hair/frame_targets.h"

#include "shared/shared_types.h"

namespace vkh {

FrameTargets FrameTargets::create(Device& dev, uint32_t width, uint32_t height) {
    FrameTargets t;
    t.width = width, t.height = height;
    const VkDeviceSize pixels = VkDeviceSize(width) * height;
    const VkExtent3D ext{width, height, 1};
    t.unsorted = Buffer::create(
        dev, pixels * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
        kDeviceLocal);
    t.sortList = Buffer::create(dev, pixels * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, kDeviceLocal);
    t.heads = Buffer::create(dev, pixels * 8,
                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             kDeviceLocal);
    t.depth = Image::create(dev, VK_IMAGE_TYPE_2D, ext, kDepthFormat,
                            VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
    t.output = Image::create(dev, VK_IMAGE_TYPE_2D, ext, kOutputFormat,
                             VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    t.under = Image::create(dev, VK_IMAGE_TYPE_2D, ext, kUnderFormat,
                            VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
    t.readback = Buffer::create(dev, pixels * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT, kHostVisible);
    t.tilesX = (width + VKH_COUNT_TILE - 1) / VKH_COUNT_TILE;
    t.tilesY = (height + VKH_COUNT_TILE - 1) / VKH_COUNT_TILE;
    t.tileCounts = Buffer::create(
        dev, VkDeviceSize(t.tilesX) * t.tilesY * 4,
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, kHostVisible);
    VkCommandBuffer cmd = dev.beginCommands();
    transitionImage(cmd, t.output.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
    transitionImage(cmd, t.depth.get(), VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT,
                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
    dev.submitAndWait(cmd);
    return t;
}

} // namespace vkh
