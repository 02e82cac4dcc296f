#pragma once
// Buffers and images with their memory, move-only. Host-visible buffers stay
// mapped for their lifetime.
//
//   Buffer ubo = Buffer::create(dev, 256, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, kHostVisible);
//   std::memcpy(ubo.mapped(), &u, sizeof u);
//   Image vol = Image::create3D(dev, {64, 64, 64}, VK_FORMAT_R16_SFLOAT, usage);
//   uploadImage(dev, vol, bytes.data(), bytes.size());   // staging copy, waits
#include "engine/vk/device.h"
#include "engine/vk/vk_handles.h"

#include <cstddef>
#include <functional>
#include <vector>
#include <vulkan/vulkan.h>

namespace vkh {

constexpr VkMemoryPropertyFlags kHostVisible =
    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
constexpr VkMemoryPropertyFlags kDeviceLocal = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;

class Buffer {
  public:
    Buffer() = default;
    static Buffer create(const Device& dev, VkDeviceSize size, VkBufferUsageFlags usage,
                         VkMemoryPropertyFlags memory);
    VkBuffer get() const { return m_buffer.get(); }
    VkDeviceSize size() const { return m_size; }
    void* mapped() const { return m_mapped; }

  private:
    UniqueBuffer m_buffer;
    UniqueMemory m_memory;
    VkDeviceSize m_size = 0;
    void* m_mapped = nullptr;
};

// Where an image's texels lie in memory, in bytes from the first.
struct TexelPitch {
    size_t row = 0, slice = 0;
};

class Image {
  public:
    Image() = default;
    static Image create(const Device& dev, VkImageType type, VkExtent3D extent, VkFormat format,
                        VkImageUsageFlags usage,
                        VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT);
    // Linear tiling in host-visible memory, mapped, PREINITIALIZED: for
    // texels written in place (createFilledImage). Check support first.
    static Image createLinear(const Device& dev, VkImageType type, VkExtent3D extent,
                              VkFormat format, VkImageUsageFlags usage);
    void* mapped() const { return m_mapped; } // linear images only
    TexelPitch pitch() const { return m_pitch; }
    VkImage get() const { return m_image.get(); }
    VkImageView view() const { return m_view.get(); }
    VkExtent3D extent() const { return m_extent; }
    VkFormat format() const { return m_format; }

  private:
    static Image make(const Device& dev, VkImageType type, VkExtent3D extent, VkFormat format,
                      VkImageUsageFlags usage, VkImageAspectFlags aspect, bool linear);
    UniqueImage m_image;
    UniqueMemory m_memory;
    UniqueImageView m_view;
    VkExtent3D m_extent{};
    VkFormat m_format = VK_FORMAT_UNDEFINED;
    void* m_mapped = nullptr;
    TexelPitch m_pitch;
};

// Records a layout transition of a whole colour (or depth) image.
void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                     VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
                     VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT);
// A global memory barrier.
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// Copies tightly packed texels into the image through a staging buffer and
// leaves it in SHADER_READ_ONLY_OPTIMAL. Waits for completion.
void uploadImage(Device& dev, const Image& image, const void* data, size_t bytes);
// The same, with `fill` writing the texels straight into the staging memory
// (`bytes` of it, contents undefined before): a large image is then built in
// place rather than built, then copied.
//   uploadImage(dev, atlas, bytes, [&](void* texels) { pack(texels); });
void uploadImage(Device& dev, const Image& image, size_t bytes,
                 const std::function<void(void* texels)>& fill);

// A sampled image whose texels `fill` writes where they lie: on a CPU device
// (lavapipe) with linear tiling straight into the image's own memory, with
// no staging copy (memory there is memory, and a first touch of it is what
// costs); elsewhere, or where linear tiling cannot hold the image, through
// a tightly packed staging buffer. Left in SHADER_READ_ONLY_OPTIMAL.
//   Image vol = createFilledImage(dev, VK_IMAGE_TYPE_3D, ext, format, 8,
//                                 [&](void* texels, TexelPitch p) { pack(texels, p); });
// `extraUsage` adds to SAMPLED; kStaged always stages (tests of that path
// on lavapipe).
enum class FillPath { kAuto, kStaged };
Image createFilledImage(Device& dev, VkImageType type, VkExtent3D extent, VkFormat format,
                        size_t texelBytes,
                        const std::function<void(void* texels, TexelPitch pitch)>& fill,
                        VkImageUsageFlags extraUsage = 0, FillPath path = FillPath::kAuto);

// An image's texels, tightly packed (texelBytes each, x fastest), read back
// through a buffer: for tests. The image must have TRANSFER_SRC usage and be
// in SHADER_READ_ONLY_OPTIMAL, where it is left. Waits for completion.
std::vector<uint8_t> downloadImage(Device& dev, const Image& image, size_t texelBytes);

} // namespace vkh
