#pragma once
// Work and memory one input asks for, checked before the work is done: a
// count from a file or flag multiplies into steps or bytes, and a product
// that passes a stated limit (or 64 bits) is an Error that names the input,
// the amount asked, the limit and how to stay under it.
//
//   VKH_TRY(checkBudget(where, "the drape", {nx, nz, steps, iterations}, kDrapeWork,
//                       "constraint projections", "lower 'steps' or 'grid'"));
//   int rings = clampedTo<int>(std::ceil(length / radius), 8, 512); // any double
#include "common/result.h"

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

namespace vkh {

// The product of the factors; nullopt where it passes 2^64 - 1.
std::optional<uint64_t> productOf(std::initializer_list<uint64_t> factors);

// An Error "WHERE: WHAT asks for A × B × … = N UNIT, over the limit of
// LIMIT; HOW" where the product passes `limit` (or 64 bits); else success.
Status checkBudget(const std::string& where, const std::string& what,
                   std::initializer_list<uint64_t> factors, uint64_t limit, const std::string& unit,
                   const std::string& how);

// x clamped to [lo, hi] before it becomes an integer, NaN giving lo: a
// plain cast of a value past the type's range (a length over a radius of
// 1e-300) is undefined behaviour, and clamping after it is too late.
template <class I> I clampedTo(double x, I lo, I hi) {
    if (!(x > double(lo)))
        return lo;
    if (!(x < double(hi)))
        return hi;
    return I(x);
}

} // namespace vkh
