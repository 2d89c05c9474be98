// A store's rows as a flat table, one row per trial with its job's columns beside it, for
// pandas (`read_csv`, `read_json(lines=True)`) and spreadsheets.
#pragma once

#include <ostream>
#include <vector>

#include "batch/result_store.h"

namespace restock {

/// CSV (RFC 4180 quoting) with a header; each metric is a column `metric_NAME` (empty where a
/// trial has none).
void ExportCsv(const std::vector<JobRow>& jobs, std::ostream& out);

/// One JSON object per line, metrics as a nested object.
void ExportJsonl(const std::vector<JobRow>& jobs, std::ostream& out);

}  // namespace restock
