// The benchmarks' tables: markdown, as docs/benchmarks.md quotes them.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace restock {

/// A markdown table: the column headers and rows of cells already formatted (Fixed, Percent).
struct MarkdownTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

/// Prints "| a | b |", "|---|---|" and one line per row. A row whose cell count differs from the
/// columns' is a benchmark's bug: refused with both counts named.
void PrintTable(std::ostream& out, const MarkdownTable& table);

/// `value` with `digits` decimals ("12.35"), as every table prints a measured number.
std::string Fixed(double value, int digits);

/// A rate in [0, 1] as a percentage with `digits` decimals and its sign ("12.5%").
std::string Percent(double rate, int digits = 1);

}  // namespace restock
