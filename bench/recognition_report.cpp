#include "bench/recognition_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "bench/common/markdown_table.h"
#include "core/common/statistics.h"
#include "core/viz/picture.h"

namespace restock {
namespace {

// What the tables count over one method's trials.
struct Tally {
  std::map<std::string, std::map<std::string, int>> counts;      // chosen above delta_fit, or UR
  std::map<std::string, std::map<std::string, int>> counts_any;  // chosen regardless of fitness
  std::map<std::string, std::map<std::string, std::vector<double>>> fit;
  std::map<std::string, int> per_target;
  int correct = 0, fp = 0, ur = 0, graspable = 0, localized = 0, absent = 0, absent_found = 0;
  int chosen_right = 0;  // Table 2's aggregate: the target's own cluster chosen, whatever its fitness
  std::map<std::string, int> absent_found_on;  // the true label of the cluster an absent target was found on
  std::vector<double> ts, to, ti, trans, rot;
  size_t present = 0;
};

Tally Count(const std::vector<RecognitionTrial>& trials) {
  Tally c;
  for (const auto& t : trials) {
    if (t.absent) {
      ++c.absent;
      c.absent_found += t.recognized;
      if (t.recognized) ++c.absent_found_on[t.chosen];
      continue;
    }
    ++c.present;
    c.per_target[t.target]++;
    c.counts[t.target][t.recognized ? t.chosen : kUnrecognized]++;
    c.counts_any[t.target][t.chosen == kUnrecognized ? kNoProduct : t.chosen]++;
    for (const auto& kv : t.fitness_by_label) c.fit[t.target][kv.first].push_back(kv.second);
    c.correct += t.correct;
    c.chosen_right += t.chosen == t.target;
    c.fp += t.recognized && !t.correct;
    c.ur += !t.recognized;
    c.graspable += t.graspable;
    c.localized += t.localized;
    c.ts.push_back(t.t_scene);
    c.to.push_back(t.t_opransac);
    c.ti.push_back(t.t_icp);
    if (t.correct && t.error) {
      c.trans.push_back(t.error->trans_m * 1000);
      c.rot.push_back(t.error->rot_deg);
    }
  }
  return c;
}

// m[row][col], 0 where nothing was counted.
int CountOf(const std::map<std::string, std::map<std::string, int>>& m, const std::string& row, const std::string& col) {
  const auto r = m.find(row);
  if (r == m.end()) return 0;
  const auto v = r->second.find(col);
  return v == r->second.end() ? 0 : v->second;
}

// The mean fitness of `row`'s model on clusters of `col`, if it ever met one.
std::optional<double> MeanFitness(const Tally& c, const std::string& row, const std::string& col) {
  const auto r = c.fit.find(row);
  if (r == c.fit.end()) return std::nullopt;
  const auto v = r->second.find(col);
  if (v == r->second.end() || v->second.empty()) return std::nullopt;
  double s = 0;
  for (double x : v->second) s += x;
  return s / v->second.size();
}

double Present(const Tally& c) { return static_cast<double>(std::max<size_t>(1, c.present)); }
double LocalizedRate(const Tally& c) { return c.graspable ? double(c.localized) / c.graspable : 0.0; }
double AbsentFoundRate(const Tally& c) { return c.absent ? double(c.absent_found) / c.absent : 0.0; }

void PrintRates(const RecognitionReportInput& in, const Tally& c) {
  const double n = Present(c);
  std::cout << "\n## method `" << in.method << "`, set " << in.set << ", " << in.scenes << " scenes, " << c.present
            << " recognitions of targets on the tray, " << c.absent << " of targets not on it\n\n";
  std::cout << "success " << Percent(c.correct / n) << ", false positives " << Percent(c.fp / n) << ", unrecognized "
            << Percent(c.ur / n) << ", localized " << Percent(LocalizedRate(c)) << " of " << c.graspable
            << " graspable-target recognitions\n";
  std::cout << "chosen cluster right regardless of fitness (Table 2's aggregate, the paper's 87.71% on set 1): "
            << Percent(c.chosen_right / n) << "\n";
  std::cout << "absent targets: " << c.absent_found << " of " << c.absent << " \"found\" (absent_false_positive_rate "
            << Percent(AbsentFoundRate(c)) << ")";
  for (const auto& [label, count] : c.absent_found_on)
    std::cout << (label == c.absent_found_on.begin()->first ? "; on " : ", ") << label << " " << count;
  std::cout << "\n\n";
}

// Table 1 (and Tables 4-6 for the robustness scenes): "none" holds clusters of no set product,
// such as a distractor.
void PrintFitnessTable(const std::vector<std::string>& labels, const Tally& c) {
  MarkdownTable table{{"model"}, {}};
  table.columns.insert(table.columns.end(), labels.begin(), labels.end());
  table.columns.push_back(kNoProduct);
  for (const auto& row : labels) {
    if (!c.per_target.count(row)) continue;
    std::vector<std::string> cells = {row};
    for (size_t k = 1; k < table.columns.size(); ++k) {
      const std::optional<double> mean = MeanFitness(c, row, table.columns[k]);
      cells.push_back(mean ? Fixed(*mean, 3) : "-");
    }
    table.rows.push_back(cells);
  }
  std::cout << "Mean OPRANSAC fitness (Tables 1, 4-6): PC-model (row) on clusters of each product (column)\n\n";
  PrintTable(std::cout, table);
}

// Tables 2, 3 and 9: counts (or rates) of the chosen cluster per target.
void PrintMatrix(const std::string& title, const std::vector<std::string>& labels, const std::vector<std::string>& columns,
                 const std::map<std::string, std::map<std::string, int>>& m, const Tally& c, bool rates) {
  MarkdownTable table{{"target"}, {}};
  table.columns.insert(table.columns.end(), columns.begin(), columns.end());
  for (const auto& row : labels) {
    if (!c.per_target.count(row)) continue;
    std::vector<std::string> cells = {row};
    for (const auto& col : columns) {
      const int v = CountOf(m, row, col);
      cells.push_back(rates ? Fixed(double(v) / c.per_target.at(row), 2) : std::to_string(v));
    }
    table.rows.push_back(cells);
  }
  std::cout << "\n" << title << "\n\n";
  PrintTable(std::cout, table);
}

// Table 8 and the pose error of correct recognitions.
void PrintTimes(const Tally& c) {
  std::cout << "\nExecution times per recognition [s] (Table 8)\n\n";
  MarkdownTable table{{"step", "min", "median", "mean", "max"}, {}};
  for (auto [name, st] : {std::pair<const char*, Summary>{"whole scene", Summarize(c.ts)}, {"OPRANSAC", Summarize(c.to)},
                          {"ICP", Summarize(c.ti)}})
    table.rows.push_back({name, Fixed(st.min, 3), Fixed(st.median, 3), Fixed(st.mean, 3), Fixed(st.max, 3)});
  PrintTable(std::cout, table);
  std::cout << "\nPose error of correct recognitions: median " << Fixed(Summarize(c.trans).median, 2) << " mm, "
            << Fixed(Summarize(c.rot).median, 2) << " deg (symmetry-aware)\n";
}

// One cell of the heatmap: its colour by rate, the rate written in it.
void DrawHeatCell(Image& img, int x0, int y0, int cell, double v) {
  const Rgb colour = v <= 0 ? Rgb{250, 250, 250} : Turbo(0.25 + 0.75 * v);  // empty cells white
  for (int y = 0; y < cell - 2; ++y)
    for (int x = 0; x < cell - 2; ++x) img.Set(x0 + x, y0 + y, colour);
  char txt[16];
  std::snprintf(txt, sizeof(txt), "%.2f", v);
  DrawText(img, x0 + 6, y0 + cell / 2 - 4, txt, v > 0.6 ? Rgb{255, 255, 255} : Rgb{0, 0, 0}, 1);
}

// The confusion matrix (Tables 3 and 9) as a heatmap.
void WriteHeatmap(const RecognitionReportInput& in, const std::vector<std::string>& columns, const Tally& c,
                  const std::string& out_dir) {
  const int cell = 44, left = 110, top = 40;
  std::vector<std::string> rows;
  for (const auto& l : in.labels)
    if (c.per_target.count(l)) rows.push_back(l);
  Image img(left + cell * static_cast<int>(columns.size()) + 10, top + cell * static_cast<int>(rows.size()) + 10,
            {255, 255, 255});
  for (size_t k = 0; k < columns.size(); ++k)
    DrawText(img, left + static_cast<int>(k) * cell + 4, 14, columns[k].substr(0, 6), {0, 0, 0}, 1);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int y0 = top + static_cast<int>(r) * cell;
    DrawText(img, 6, y0 + cell / 2 - 4, rows[r], {0, 0, 0}, 1);
    for (size_t k = 0; k < columns.size(); ++k) {
      const int v = CountOf(c.counts, rows[r], columns[k]);
      DrawHeatCell(img, left + static_cast<int>(k) * cell, y0, cell, double(v) / c.per_target.at(rows[r]));
    }
  }
  std::filesystem::create_directories(out_dir);
  ThrowIfError(WritePng(img, out_dir + "/confusion_set" + std::to_string(in.set) + "_" + in.method + ".png"));
}

nlohmann::json ToJson(const Summary& s) {
  return {{"min", s.min}, {"median", s.median}, {"mean", s.mean}, {"max", s.max}};
}

nlohmann::json RecordJson(const RecognitionReportInput& in, const std::vector<std::string>& columns, const Tally& c) {
  const double n = Present(c);
  nlohmann::json j;
  j["method"] = in.method;
  j["set"] = in.set;
  j["scenes"] = in.scenes;
  j["recognitions"] = c.present;
  j["absent_recognitions"] = c.absent;
  j["absent_false_positive_rate"] = AbsentFoundRate(c);
  j["success_rate"] = c.correct / n;
  j["chosen_right_rate"] = c.chosen_right / n;
  j["false_positive_rate"] = c.fp / n;
  j["unrecognized_rate"] = c.ur / n;
  j["localized_rate"] = LocalizedRate(c);
  j["localized_over"] = "recognitions of targets narrower than the 55 mm gripper";
  nlohmann::json confusion;
  for (const auto& row : in.labels) {
    if (!c.per_target.count(row)) continue;
    for (const auto& col : columns) confusion[row][col] = double(CountOf(c.counts, row, col)) / c.per_target.at(row);
  }
  j["confusion"] = confusion;
  j["time_s"] = {{"scene", ToJson(Summarize(c.ts))}, {"opransac", ToJson(Summarize(c.to))}, {"icp", ToJson(Summarize(c.ti))}};
  j["pose_error"] = {{"trans_mm_median", Summarize(c.trans).median}, {"rot_deg_median", Summarize(c.rot).median}};
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : in.trials) trials.push_back(TrialJson(t));
  j["trials"] = trials;
  return j;
}

}  // namespace

nlohmann::json TrialJson(const RecognitionTrial& t) {
  nlohmann::json j = {{"scene_seed", t.scene_seed}, {"target", t.target}, {"absent", t.absent}, {"chosen", t.chosen},
                      {"recognized", t.recognized}, {"correct", t.correct}, {"fitness", t.fitness},
                      {"score", t.score}, {"localized", t.localized},
                      {"time_s", {{"scene", t.t_scene}, {"opransac", t.t_opransac}, {"icp", t.t_icp}}}};
  if (t.error) j["pose_error"] = {{"trans_mm", t.error->trans_m * 1000}, {"rot_deg", t.error->rot_deg}};
  j["clusters"] = t.clusters;
  return j;
}

nlohmann::json ReportRecognition(const RecognitionReportInput& in, const std::string& out_dir) {
  const Tally c = Count(in.trials);
  std::vector<std::string> columns = in.labels;
  columns.push_back(kNoProduct);
  columns.push_back(kUnrecognized);
  PrintRates(in, c);
  PrintFitnessTable(in.labels, c);
  PrintMatrix("Chosen cluster, regardless of fitness (Table 2)", in.labels, columns, c.counts_any, c, false);
  PrintMatrix("Confusion matrix with fitness > delta_fit, UR = unrecognized (Tables 3 and 9)", in.labels, columns,
              c.counts, c, true);
  PrintTimes(c);
  if (!out_dir.empty()) WriteHeatmap(in, columns, c, out_dir);
  return RecordJson(in, columns, c);
}

}  // namespace restock
