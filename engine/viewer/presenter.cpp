#include "engine/viewer/presenter.h"

#include "engine/vk/gpu_resources.h"
#include "engine/vk/vk_check.h"

namespace vkh {

Presenter::Presenter(Device& dev, const Window& window) : m_dev(dev), m_window(window) {
    UniqueRenderPass pass =
        UiLayer::makeRenderPass(dev, Swapchain::chooseFormat(dev, window.surface()));
    m_swapchain = Swapchain::create(dev, window, pass.get(), nullptr);
    m_ui = std::make_unique<UiLayer>(dev, window, std::move(pass), m_swapchain.imageCount());
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSemaphore(dev.device(), &sci, nullptr, &s));
    m_acquired = UniqueSemaphore(dev.device(), s);
}

Presenter::~Presenter() {
    m_dev.waitIdle();
}

void Presenter::recordBlit(VkCommandBuffer cmd, VkImage src, VkExtent2D size, VkImage dst,
                           bool smooth) const {
    transitionImage(cmd, dst, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_BLIT_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT);
    transitionImage(cmd, src, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    const VkExtent2D ext = m_swapchain.extent();
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(size.width), int32_t(size.height), 1};
    blit.dstOffsets[1] = {int32_t(ext.width), int32_t(ext.height), 1};
    vkCmdBlitImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                   smooth || size.width != ext.width || size.height != ext.height
                       ? VK_FILTER_LINEAR
                       : VK_FILTER_NEAREST);
    transitionImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

bool Presenter::present(VkImage frame, VkExtent2D frameSize, bool smooth) {
    // Remade between frames, never with an image acquired.
    const VkExtent2D fb = m_window.framebufferSize();
    if (fb.width > 0 && fb.height > 0 &&
        (fb.width != m_swapchain.extent().width || fb.height != m_swapchain.extent().height))
        m_recreate = true;
    if (m_recreate) {
        m_recreate = false;
        m_dev.waitIdle();
        m_swapchain = Swapchain::create(m_dev, m_window, m_ui->renderPass(), &m_swapchain);
        m_ui->swapchainRecreated();
        return false;
    }
    VkDevice d = m_dev.device();
    uint32_t index = 0;
    VkResult ar = vkAcquireNextImageKHR(d, m_swapchain.get(), UINT64_MAX, m_acquired.get(),
                                        VK_NULL_HANDLE, &index);
    if (ar == VK_ERROR_OUT_OF_DATE_KHR) {
        // Nothing was acquired and the semaphore is unsignalled: start over.
        m_recreate = true;
        return false;
    }
    if (ar == VK_SUBOPTIMAL_KHR)
        m_recreate = true; // still presentable: finish this frame first
    else
        VK_CHECK(ar);
    VkCommandBuffer cmd = m_dev.beginCommands();
    recordBlit(cmd, frame, frameSize, m_swapchain.image(index), smooth);
    // The panel on top; the pass leaves the image ready to present.
    m_ui->record(cmd, m_swapchain.framebuffer(index), m_swapchain.extent());
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSemaphore acquired = m_acquired.get();
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &acquired;
    si.pWaitDstStageMask = &waitStage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    VK_CHECK(vkQueueSubmit(m_dev.queue(), 1, &si, VK_NULL_HANDLE));
    m_dev.waitIdle(); // one frame in flight
    VkSwapchainKHR sc = m_swapchain.get();
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.swapchainCount = 1;
    pi.pSwapchains = &sc;
    pi.pImageIndices = &index;
    VkResult pr = vkQueuePresentKHR(m_dev.queue(), &pi);
    if (pr == VK_SUBOPTIMAL_KHR || pr == VK_ERROR_OUT_OF_DATE_KHR)
        m_recreate = true;
    else
        VK_CHECK(pr);
    m_dev.freeCommands(cmd);
    return true;
}

} // namespace vkh
