#include "engine/vk/gpu_timer.h"

#include "common/check.h"
#include "engine/vk/gpu_resources.h"
#include "engine/vk/vk_check.h"

namespace vkh {

GpuTimer::GpuTimer(const Device& device)
    : m_dev(device.device()), m_msPerTick(device.timestampPeriodNs() * 1e-6) {
    VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    ci.queryCount = kMaxStamps;
    VkQueryPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateQueryPool(m_dev, &ci, nullptr, &pool));
    m_pool = UniqueQueryPool(m_dev, pool);
}

void GpuTimer::write(VkCommandBuffer cmd) {
    VKH_ASSERT_LT(m_scopes.size(), size_t(kMaxStamps));
    // A barrier first: lavapipe may otherwise land the stamp after the next dispatch.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                  VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, m_pool.get(),
                         uint32_t(m_scopes.size()));
}

void GpuTimer::begin(VkCommandBuffer cmd) {
    m_scopes.clear();
    vkCmdResetQueryPool(cmd, m_pool.get(), 0, kMaxStamps);
    write(cmd);
    m_scopes.emplace_back(); // stamp 0 closes nothing
}

void GpuTimer::stamp(VkCommandBuffer cmd, const char* scope) {
    VKH_ASSERT(!m_scopes.empty()); // begin() first
    write(cmd);
    m_scopes.emplace_back(scope);
}

void GpuTimer::collect() {
    if (m_scopes.size() < 2)
        return;
    std::vector<uint64_t> t(m_scopes.size());
    VK_CHECK(vkGetQueryPoolResults(m_dev, m_pool.get(), 0, uint32_t(t.size()),
                                   t.size() * sizeof(uint64_t), t.data(), sizeof(uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (size_t i = 1; i < t.size(); ++i)
        m_ms[m_scopes[i]] += double(t[i] - t[i - 1]) * m_msPerTick;
    m_scopes.clear();
}

double GpuTimer::ms(const std::string& scope) const {
    auto it = m_ms.find(scope);
    return it == m_ms.end() ? 0.0 : it->second;
}

} // namespace vkh
