#pragma once
// Checks of a flag's number that say what was wrong in words: CLI11's own
// PositiveNumber and NonNegativeNumber print their range as a 300-digit
// number ("not in range 0.000000 to 1797693…"). Header-only, for the tools'
// mains (CLI11 is header-only too).
//
//   app.add_option("--width", w, "…")->check(vkh::moreThanZero());
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace vkh {

namespace detail {
inline CLI::Validator numberAtLeast(bool strictly, const char* words) {
    return CLI::Validator(
        [strictly, words](std::string& text) -> std::string {
            double x = 0.0;
            size_t used = 0;
            try {
                x = std::stod(text, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != text.size() || !std::isfinite(x))
                return "expected a number, got '" + text + "'";
            if (strictly ? !(x > 0.0) : !(x >= 0.0))
                return std::string("must be ") + words + ", got " + text;
            return {};
        },
        strictly ? "> 0" : ">= 0");
}
} // namespace detail

inline CLI::Validator moreThanZero() {
    return detail::numberAtLeast(true, "more than 0");
}
inline CLI::Validator zeroOrMore() {
    return detail::numberAtLeast(false, "0 or more");
}

} // namespace vkh
