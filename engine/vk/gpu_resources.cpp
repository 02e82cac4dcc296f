#include "engine/vk/gpu_resources.h"

#include "engine/vk/vk_check.h"

#include <cstring>

namespace vkh {

Buffer Buffer::create(const Device& dev, VkDeviceSize size, VkBufferUsageFlags usage,
                      VkMemoryPropertyFlags memory) {
    Buffer b;
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = size;
    ci.usage = usage;
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer raw = VK_NULL_HANDLE;
    VK_CHECK(vkCreateBuffer(dev.device(), &ci, nullptr, &raw));
    b.m_buffer = UniqueBuffer(dev.device(), raw);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(dev.device(), raw, &req);
    b.m_memory = dev.allocate(req, memory);
    VK_CHECK(vkBindBufferMemory(dev.device(), raw, b.m_memory.get(), 0));
    b.m_size = size;
    if (memory & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
        VK_CHECK(vkMapMemory(dev.device(), b.m_memory.get(), 0, VK_WHOLE_SIZE, 0, &b.m_mapped));
    return b;
}

Image Image::make(const Device& dev, VkImageType type, VkExtent3D extent, VkFormat format,
                  VkImageUsageFlags usage, VkImageAspectFlags aspect, bool linear) {
    Image im;
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.imageType = type;
    ci.format = format;
    ci.extent = extent;
    ci.mipLevels = 1;
    ci.arrayLayers = 1;
    ci.samples = VK_SAMPLE_COUNT_1_BIT;
    ci.tiling = linear ? VK_IMAGE_TILING_LINEAR : VK_IMAGE_TILING_OPTIMAL;
    ci.usage = usage;
    ci.initialLayout = linear ? VK_IMAGE_LAYOUT_PREINITIALIZED : VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage raw = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImage(dev.device(), &ci, nullptr, &raw));
    im.m_image = UniqueImage(dev.device(), raw);
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(dev.device(), raw, &req);
    im.m_memory = dev.allocate(req, linear ? kHostVisible : kDeviceLocal);
    VK_CHECK(vkBindImageMemory(dev.device(), raw, im.m_memory.get(), 0));
    if (linear) {
        VkImageSubresource sub{aspect, 0, 0};
        VkSubresourceLayout layout;
        vkGetImageSubresourceLayout(dev.device(), raw, &sub, &layout);
        void* base = nullptr;
        VK_CHECK(vkMapMemory(dev.device(), im.m_memory.get(), 0, VK_WHOLE_SIZE, 0, &base));
        im.m_mapped = static_cast<uint8_t*>(base) + layout.offset;
        im.m_pitch = {size_t(layout.rowPitch), size_t(layout.depthPitch)};
    }
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = raw;
    vi.viewType = type == VK_IMAGE_TYPE_3D ? VK_IMAGE_VIEW_TYPE_3D : VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {aspect, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImageView(dev.device(), &vi, nullptr, &view));
    im.m_view = UniqueImageView(dev.device(), view);
    im.m_extent = extent;
    im.m_format = format;
    return im;
}

Image Image::create(const Device& dev, VkImageType type, VkExtent3D extent, VkFormat format,
                    VkImageUsageFlags usage, VkImageAspectFlags aspect) {
    return make(dev, type, extent, format, usage, aspect, false);
}

Image Image::createLinear(const Device& dev, VkImageType type, VkExtent3D extent, VkFormat format,
                          VkImageUsageFlags usage) {
    return make(dev, type, extent, format, usage, VK_IMAGE_ASPECT_COLOR_BIT, true);
}

void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                     VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
                     VkImageAspectFlags aspect) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, 1, 0, 1};
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.imageMemoryBarrierCount = 1;
    di.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &di);
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
    VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.memoryBarrierCount = 1;
    di.pMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &di);
}

void uploadImage(Device& dev, const Image& image, const void* data, size_t bytes) {
    uploadImage(dev, image, bytes, [&](void* texels) { std::memcpy(texels, data, bytes); });
}

void uploadImage(Device& dev, const Image& image, size_t bytes,
                 const std::function<void(void* texels)>& fill) {
    Buffer staging = Buffer::create(dev, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, kHostVisible);
    fill(staging.mapped());
    VkCommandBuffer cmd = dev.beginCommands();
    transitionImage(cmd, image.get(), VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = image.extent();
    vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &region);
    transitionImage(cmd, image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    dev.submitAndWait(cmd);
}

Image createFilledImage(Device& dev, VkImageType type, VkExtent3D extent, VkFormat format,
                        size_t texelBytes,
                        const std::function<void(void* texels, TexelPitch pitch)>& fill,
                        VkImageUsageFlags extraUsage, FillPath path) {
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT | extraUsage;
    VkImageFormatProperties fp{};
    const bool linear =
        path == FillPath::kAuto && dev.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU &&
        vkGetPhysicalDeviceImageFormatProperties(
            dev.physical(), format, type, VK_IMAGE_TILING_LINEAR, usage, 0, &fp) == VK_SUCCESS &&
        extent.width <= fp.maxExtent.width && extent.height <= fp.maxExtent.height &&
        extent.depth <= fp.maxExtent.depth;
    if (!linear) {
        const TexelPitch tight{extent.width * texelBytes,
                               size_t(extent.width) * extent.height * texelBytes};
        Image im =
            Image::create(dev, type, extent, format, usage | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        uploadImage(dev, im, tight.slice * extent.depth,
                    [&](void* texels) { fill(texels, tight); });
        return im;
    }
    Image im = Image::createLinear(dev, type, extent, format, usage);
    fill(im.mapped(), im.pitch());
    VkCommandBuffer cmd = dev.beginCommands();
    transitionImage(
        cmd, im.get(), VK_IMAGE_LAYOUT_PREINITIALIZED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_WRITE_BIT,
        VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    dev.submitAndWait(cmd);
    return im;
}

std::vector<uint8_t> downloadImage(Device& dev, const Image& image, size_t texelBytes) {
    const VkExtent3D e = image.extent();
    const size_t bytes = size_t(e.width) * e.height * e.depth * texelBytes;
    Buffer readback = Buffer::create(dev, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, kHostVisible);
    VkCommandBuffer cmd = dev.beginCommands();
    transitionImage(cmd, image.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = e;
    vkCmdCopyImageToBuffer(cmd, image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.get(),
                           1, &region);
    transitionImage(cmd, image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    dev.submitAndWait(cmd);
    const auto* p = static_cast<const uint8_t*>(readback.mapped());
    return std::vector<uint8_t>(p, p + bytes);
}

} // namespace vkh
