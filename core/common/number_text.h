// Numbers as tables and reports print them.
#pragma once

#include <string>

namespace restock {

/// `value` with `digits` decimals ("12.35").
std::string Fixed(double value, int digits);

/// A rate in [0, 1] as a percentage with `digits` decimals and its sign ("12.5%").
std::string Percent(double rate, int digits = 1);

}  // namespace restock
