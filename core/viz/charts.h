// Plots for reports: line charts of signals over time (joint positions) and bar charts of rates
// (planner success). Plain raster pictures with axes, ticks, a legend and labels.
#pragma once

#include <string>
#include <vector>

#include "core/viz/picture.h"

namespace restock {

/// One curve of a line chart.
struct Series {
  std::string name;
  std::vector<double> x, y;  // same length
  Rgb colour{0, 0, 0};
};

/// A vertical marker with a label (a phase boundary, an event).
struct VerticalMark {
  double x = 0;
  std::string label;
};

/// A line chart of every series on shared axes fitted to the data.
Image LineChart(const std::vector<Series>& series, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<VerticalMark>& marks = {}, int width = 1100,
                int height = 600);

/// A bar chart of values in [0, y_max], one labelled bar each, the value printed on top.
Image BarChart(const std::vector<std::string>& labels, const std::vector<double>& values, const std::string& title,
               const std::string& y_label, double y_max, int width = 1100, int height = 520);

}  // namespace restock
