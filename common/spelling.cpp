#include "common/spelling.h"

#include <algorithm>
#include <cctype>

namespace vkh {

namespace {

// Optimal string alignment distance, ignoring case.
size_t editDistance(const std::string& a, const std::string& b) {
    auto lower = [](char c) { return char(std::tolower(static_cast<unsigned char>(c))); };
    const size_t n = a.size(), m = b.size();
    std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1, 0));
    for (size_t i = 0; i <= n; ++i)
        d[i][0] = i;
    for (size_t j = 0; j <= m; ++j)
        d[0][j] = j;
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            const size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

} // namespace

std::string nearestName(const std::string& typed, const std::vector<std::string>& names) {
    // Names are short; a typed name far longer than any is no typo of one.
    if (typed.empty() || typed.size() > 64)
        return {};
    const size_t allowed = std::max<size_t>(1, typed.size() / 3);
    std::string best;
    size_t bestDistance = allowed + 1;
    for (const std::string& name : names) {
        if (name.size() > typed.size() + allowed || name.size() + allowed < typed.size())
            continue;
        const size_t dist = editDistance(typed, name);
        if (dist < bestDistance)
            best = name, bestDistance = dist;
    }
    return best;
}

} // namespace vkh
