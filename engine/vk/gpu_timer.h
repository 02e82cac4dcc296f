#pragma once
// GPU time by name: stamps recorded in a command buffer, read after it ran.
// Each stamp closes the scope that began at the previous one; repeated names
// add up (one "append" per bucket).
//
//   GpuTimer timer(device);
//   VkCommandBuffer cmd = device.beginCommands();
//   timer.begin(cmd);             // resets, opens the first scope
//   recordMeshes(cmd);
//   timer.stamp(cmd, "mesh");     // closes "mesh"
//   device.submitAndWait(cmd);
//   timer.collect();              // waits for the results, adds them up
//   double ms = timer.ms("mesh");
#include "engine/vk/device.h"

#include <map>
#include <string>
#include <vector>

namespace vkh {

class GpuTimer {
  public:
    static constexpr uint32_t kMaxStamps = 16; // per command buffer
    explicit GpuTimer(const Device& device);
    void begin(VkCommandBuffer cmd);
    void stamp(VkCommandBuffer cmd, const char* scope);
    // Reads the stamps of the last command buffer (it must have completed).
    void collect();
    double ms(const std::string& scope) const;
    void clear() { m_ms.clear(); }

  private:
    void write(VkCommandBuffer cmd);
    VkDevice m_dev;
    double m_msPerTick;
    UniqueQueryPool m_pool;
    std::vector<std::string> m_scopes; // of the command buffer being recorded
    std::map<std::string, double> m_ms;
};

} // namespace vkh
