// The benchmarks' tables: markdown, as docs/benchmarks.md quotes them.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/common/number_text.h"  // Fixed and Percent, for the cells

namespace restock {

/// A markdown table: the column headers and rows of cells already formatted (Fixed, Percent).
struct MarkdownTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

/// Prints "| a | b |", "|---|---|" and one line per row. A row whose cell count differs from the
/// columns' is a benchmark's bug: refused with both counts named.
void PrintTable(std::ostream& out, const MarkdownTable& table);

}  // namespace restock
