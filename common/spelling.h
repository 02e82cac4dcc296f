#pragma once
// "Did you mean": the known name nearest to a mistyped one, for error
// messages about unknown scene fields and command-line flags. Nearest by edit
// distance (insertions, deletions, substitutions, and swaps of two
// neighbouring letters), ignoring case; close enough when at most a third of
// the typed name's letters (at least one) are off. Empty when none is.
//
//   std::string s = nearestName("colour", {"color", "texture"});   // "color"
//   if (!s.empty()) message += " (did you mean '" + s + "'?)";
#include <string>
#include <vector>

namespace vkh {

std::string nearestName(const std::string& typed, const std::vector<std::string>& names);

} // namespace vkh
