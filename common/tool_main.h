#pragma once
// A tool's last line of defence: what its work throws is reported on stderr
// and becomes exit 1, never an abort. Host memory running out (std::bad_alloc,
// or std::length_error for a size no container can hold) is named as such,
// with the tool's own advice on asking for less; any other std::exception
// is reported with its text. Outputs are written atomically at the end
// (common/atomic_file.h), so nothing partial is left. `failed` is the exit
// status for such a failure (1, unless the tool gives 1 another meaning).
//
//   return runTool("vkhair render", "lower --size or --antialias",
//                  [&] { return runRender(flags); });
#include <functional>

namespace vkh {

int runTool(const char* tool, const char* lessMemory, const std::function<int()>& work,
            int failed = 1);

} // namespace vkh
