// `restock report`: one self-contained HTML page for a batch (styles, charts and thumbnails all
// inlined; the only links are to the jobs' own pictures beside it). Charts are inline SVG.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "batch/regression.h"
#include "batch/result_store.h"

namespace restock {

/// What the page shows and where it came from.
struct ReportInput {
  std::string batch_dir;              // thumbnails are read from here; links are relative to it
  std::string command, generated_by;  // the batch's command; "restock VERSION on HOST"
  size_t jobs_in_batch = 0;           // the batch's whole job list (finished or not)
  std::vector<JobRow> jobs;           // the finished ones
  std::optional<RegressionReport> regression;
  std::string baseline_file;
  size_t max_thumbnails = 200;        // failed jobs beyond this are listed without a picture
};

/// The page's HTML.
std::string HtmlReport(const ReportInput& in);

/// Text safe inside HTML elements and attribute values.
std::string EscapeHtml(const std::string& s);

/// RFC 4648 base64 (for data: URIs).
std::string Base64(const std::string& bytes);

}  // namespace restock
