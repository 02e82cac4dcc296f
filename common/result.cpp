#include "common/result.h"

#include <cmath>
#include <cstdio>

namespace vkh {

std::string formatNumber(double v) {
    if (std::isnan(v))
        return "NaN";
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

void appendPiece(std::string& out, const std::string& s) {
    out += s;
}
void appendPiece(std::string& out, const char* s) {
    out += s;
}
void appendPiece(std::string& out, char c) {
    out += c;
}
void appendPiece(std::string& out, double v) {
    out += formatNumber(v);
}
void appendPiece(std::string& out, float v) {
    out += formatNumber(v);
}

} // namespace vkh
