// Numbers and lists as tables, reports and command lines print them.
#pragma once

#include <string>
#include <vector>

namespace restock {

/// `value` with `digits` decimals ("12.35").
std::string Fixed(double value, int digits);

/// A rate in [0, 1] as a percentage with `digits` decimals and its sign ("12.5%").
std::string Percent(double rate, int digits = 1);

/// "a,b,c": a list option's values as typed.
template <typename T>
std::string CommaList(const std::vector<T>& values);

/// The items of "a,b,,c" that are not empty, in order ({"a", "b", "c"}).
std::vector<std::string> SplitCommaList(const std::string& comma_separated);

}  // namespace restock
