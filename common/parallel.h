#pragma once
// Runs the same worker on several threads (the caller's among them) and waits
// for all. Workers share their work through an atomic counter of their own,
// so results do not depend on the thread count when each item is written to
// its own place.
//
//   std::atomic<size_t> next{0};
//   runOnThreads(threads, [&] { for (size_t i; (i = next++) < n;) work(i); });
#include <thread>
#include <vector>

namespace vkh {

template <class F> void runOnThreads(int threads, F&& worker) {
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i)
        pool.emplace_back(worker);
    worker();
    for (auto& t : pool)
        t.join();
}

} // namespace vkh
