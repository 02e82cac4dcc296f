#pragma once
// What every pass of a frame reads or writes, in two parts:
//   FrameTargets  the size-dependent images and buffers (made per frame size;
//                 the renderer keeps the previous size's too, for the viewer,
//                 which alternates between a moving and a still size);
//   FrameInputs   handles to everything the passes bind, filled by the
//                 renderer and given to each pass's writeDescriptors().
//
//   FrameTargets t = FrameTargets::create(device, 512, 512);
#include "engine/vk/device.h"
#include "engine/vk/gpu_resources.h"

#include <cstdint>

namespace vkh {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkFormat kOutputFormat = VK_FORMAT_R32G32B32A32_SFLOAT; // premultiplied linear
constexpr VkFormat kUnderFormat = VK_FORMAT_R16G16B16A16_SFLOAT;  // meshes over the background

struct FrameTargets {
    uint32_t width = 0, height = 0;
    Buffer heads;      // uint64 per pixel: list head
    Buffer unsorted;   // uint per pixel: its list arrived out of order
    Buffer sortList;   // pixels queued for the sorting resolve
    Buffer tileCounts; // nodes per counting tile (host-visible: buckets are planned on the CPU)
    Buffer readback;   // the output image, for the host
    Image depth;       // the mesh pass's depth, tested by the append pass
    Image under;       // meshes over the background
    Image output;      // the frame (layout GENERAL between frames)
    uint32_t tilesX = 0, tilesY = 0;
    // Nodes the last frame at this size needed, if any (decides whether the
    // counting pre-pass runs).
    uint64_t lastNodes = UINT64_MAX;

    // Made and with output in GENERAL, depth in DEPTH_ATTACHMENT_OPTIMAL.
    static FrameTargets create(Device& dev, uint32_t width, uint32_t height);
};

struct FrameInputs {
    VkBuffer frameUniforms, nodes, counters;
    const FrameTargets* targets;
    VkImageView volume;      // fuzzy-texture atlas (hair_renderer.h, setVolumes)
    VkSampler volumeSampler; // linear, transparent border
    VkImageView shadow;      // light through hair, a white voxel when none
    VkSampler shadowSampler; // linear, white border
};

} // namespace vkh
