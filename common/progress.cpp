#include "common/progress.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace vkh {

Progress::Progress(std::string label, uint64_t total, bool enabled, double quietSeconds)
    : m_label(std::move(label)), m_total(total), m_enabled(enabled),
      m_quiet(std::getenv("VKHAIR_PROGRESS_AFTER") ? std::atof(std::getenv("VKHAIR_PROGRESS_AFTER"))
                                                   : quietSeconds),
      m_tty(isatty(fileno(stderr)) != 0), m_start(std::chrono::steady_clock::now()),
      m_lastPrint(m_start) {
}

Progress::~Progress() {
    finish();
}

void Progress::advance(uint64_t n) {
    uint64_t done = m_done.fetch_add(n) + n;
    if (!m_enabled || !m_tty)
        return;
    auto now = std::chrono::steady_clock::now();
    double since = std::chrono::duration<double>(now - m_start).count();
    if (since < m_quiet)
        return;
    // Redraw in place at most five times a second.
    const double every = 0.2;
    std::unique_lock lock(m_mutex, std::try_to_lock);
    if (!lock.owns_lock())
        return;
    if (std::chrono::duration<double>(now - m_lastPrint).count() < every && m_printed)
        return;
    m_lastPrint = now;
    print(done, false);
}

void Progress::print(uint64_t done, bool final) {
    double pct = m_total ? 100.0 * double(done) / double(m_total) : 100.0;
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    // Time left from the rate so far (work items are alike enough for that).
    char left[48] = "";
    if (!final && done > 0 && done < m_total)
        std::snprintf(left, sizeof left, ", about %.0f s left",
                      secs * double(m_total - done) / double(done) + 0.5);
    std::fprintf(stderr, "\r%s: %5.1f%% (%llu/%llu) %.1f s%s%s", m_label.c_str(), pct,
                 (unsigned long long)done, (unsigned long long)m_total, secs, left,
                 final ? "\n" : "\x1b[K");
    std::fflush(stderr);
    m_printed = true;
}

void Progress::finish() {
    std::lock_guard lock(m_mutex);
    if (m_finished)
        return;
    m_finished = true;
    if (m_enabled && m_printed)
        print(m_done.load(), true);
}

} // namespace vkh
