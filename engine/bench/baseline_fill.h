#pragma once
// The fill-rate baseline of `vkhair bench`: full-screen textured, alpha-
// blended triangles sampling a 3D density texture, the plainest fragments
// the hardware can make — what a hair frame's fragment rate is compared with.
// Benchmark code, not part of the renderer.
//
//   auto fill = BaselineFill::create(device, texture);   // Result
//   BaselineFill::Measure m = fill->run(512, 512, 3'000'000);
#include "common/result.h"
#include "engine/vk/device.h"
#include "engine/vk/gpu_resources.h"
#include "engine/vk/gpu_timer.h"
#include "engine/vk/pipeline.h"
#include "texelgen/fuzzy_texture.h"

#include <memory>

namespace vkh {

class BaselineFill {
  public:
    static Result<std::unique_ptr<BaselineFill>> create(Device& dev,
                                                        const texelgen::FuzzyTexture& texture);
    struct Measure {
        double ms;          // GPU time
        uint64_t fragments; // filled exactly: whole screens
    };
    // About `fragments` fragments at width×height.
    Measure run(uint32_t width, uint32_t height, uint64_t fragments);

  private:
    explicit BaselineFill(Device& dev) : m_dev(dev), m_timer(dev) {}
    Device& m_dev;
    GpuTimer m_timer;
    UniqueShaderModule m_vs, m_fs;
    DescriptorLayout m_setLayout;
    UniquePipelineLayout m_layout;
    UniquePipeline m_pipe;
    VkDescriptorSet m_set = VK_NULL_HANDLE;
    UniqueSampler m_sampler;
    Image m_density, m_target;
};

} // namespace vkh
