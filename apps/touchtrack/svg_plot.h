// Line plots as SVG files, for the evaluation's figures (error against distance and
// against angular speed). Visualisation lives in the app, not in the algorithm modules.
#pragma once

#include <string>
#include <vector>

namespace touchtrack::app {

struct PlotSeries {
  std::string label;
  std::string color;    // any SVG colour, e.g. "#d62728"
  std::vector<double> x;
  std::vector<double> y;
  bool dots = false;    // points only (a scatter), else a line through them with markers
};

// A standalone SVG document: axes with ticks, the series, a legend. Non-finite points are skipped.
[[nodiscard]] std::string LinePlotSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                                      const std::vector<PlotSeries>& series);

}  // namespace touchtrack::app
