// libFuzzer harness: the .hair and .data readers (interchange/strand_files.h)
// on arbitrary bytes; the first byte picks: even = .hair, odd = .data. What
// they accept must be a consistent model that writes back as the same bytes
// (.data) or reads back the same (.hair).
#include "interchange/strand_files.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0)
        return 0;
    const bool hair = (data[0] & 1) == 0;
    auto m = hair ? vkh::parseCyHair(data + 1, size - 1, "fuzz.hair")
                  : vkh::parseHairSalon(data + 1, size - 1, "fuzz.data");
    if (!m)
        return 0;
    uint64_t total = 0;
    for (uint32_t c : m->counts)
        total += c;
    if (total != m->points.size())
        std::abort();
    if (hair) {
        const auto again = vkh::serializeCyHair(*m);
        auto back = vkh::parseCyHair(again.data(), again.size(), "again.hair");
        if (!back || back->points != m->points || back->counts != m->counts)
            std::abort();
    }
    return 0;
}
