#pragma once
// Progress lines on stderr for work that may take a while, with the time left
// estimated from the rate so far. Nothing is printed for work that finishes
// within `quietSeconds` (default one second), so quick work stays silent, nor
// when stderr is not a terminal (logs and pipes stay clean); the line is
// redrawn in place. VKHAIR_PROGRESS_AFTER=SECONDS in the environment replaces
// the one second (the tests use 0, so that quick work shows its line).
//
//   Progress p("marching cells", strands.size());
//   for (...) { ...; p.advance(); }   // thread-safe
//   p.finish();
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace vkh {

class Progress {
  public:
    Progress(std::string label, uint64_t total, bool enabled = true, double quietSeconds = 1.0);
    ~Progress();
    void advance(uint64_t n = 1);
    void finish();

  private:
    void print(uint64_t done, bool final);
    std::string m_label;
    uint64_t m_total;
    bool m_enabled;
    double m_quiet;
    bool m_tty;
    std::atomic<uint64_t> m_done{0};
    std::chrono::steady_clock::time_point m_start;
    std::chrono::steady_clock::time_point m_lastPrint;
    std::mutex m_mutex;
    bool m_printed = false;
    bool m_finished = false;
};

} // namespace vkh
