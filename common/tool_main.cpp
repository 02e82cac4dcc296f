#include "common/tool_main.h"

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>

namespace vkh {

int runTool(const char* tool, const char* lessMemory, const std::function<int()>& work,
            int failed) {
    try {
        return work();
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr,
                     "%s: out of host memory: the input asks for more than this machine "
                     "can allocate; %s\n",
                     tool, lessMemory);
    } catch (const std::length_error& e) {
        std::fprintf(stderr,
                     "%s: out of host memory: the input asks for a size no buffer can "
                     "hold (%s); %s\n",
                     tool, e.what(), lessMemory);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: failed: %s\n", tool, e.what());
    }
    return failed;
}

} // namespace vkh
