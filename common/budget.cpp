#include "common/budget.h"

#include <sstream>

namespace vkh {

std::optional<uint64_t> productOf(std::initializer_list<uint64_t> factors) {
    for (uint64_t f : factors)
        if (f == 0)
            return 0; // whatever the others: no work
    uint64_t p = 1;
    for (uint64_t f : factors)
        if (__builtin_mul_overflow(p, f, &p))
            return std::nullopt;
    return p;
}

Status checkBudget(const std::string& where, const std::string& what,
                   std::initializer_list<uint64_t> factors, uint64_t limit, const std::string& unit,
                   const std::string& how) {
    const std::optional<uint64_t> p = productOf(factors);
    if (p && *p <= limit)
        return {};
    std::ostringstream asked;
    const char* sep = "";
    for (uint64_t f : factors)
        asked << sep << f, sep = " × ";
    asked << " = ";
    if (p)
        asked << *p;
    else
        asked << "more than 2^64";
    return makeError(where, ": ", what, " asks for ", asked.str(), " ", unit,
                     ", over the limit of ", limit, "; ", how);
}

} // namespace vkh
