#include "bench/common/markdown_table.h"

#include "core/common/expected.h"

namespace restock {

void PrintTable(std::ostream& out, const MarkdownTable& table) {
  if (table.columns.empty()) ThrowInvalid("a benchmark table needs at least one column");
  for (const auto& row : table.rows)
    if (row.size() != table.columns.size())
      ThrowInvalid("a benchmark table row has " + std::to_string(row.size()) + " cells for " +
                   std::to_string(table.columns.size()) + " columns (first cell '" + (row.empty() ? "" : row[0]) + "')");
  auto line = [&out](const std::vector<std::string>& cells) {
    out << "|";
    for (const auto& c : cells) out << " " << c << " |";
    out << "\n";
  };
  line(table.columns);
  out << "|";
  for (size_t i = 0; i < table.columns.size(); ++i) out << "---|";
  out << "\n";
  for (const auto& row : table.rows) line(row);
}

}  // namespace restock
