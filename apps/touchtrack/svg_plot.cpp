#include "touchtrack/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace touchtrack::app {
namespace {

constexpr double kWidth = 640.0;
constexpr double kHeight = 400.0;
constexpr double kLeft = 70.0;
constexpr double kRight = 150.0;  // room for the legend
constexpr double kTop = 40.0;
constexpr double kBottom = 50.0;

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// A "nice" tick step for a span: 1, 2 or 5 × 10^k, about five ticks.
double TickStep(double span) {
  const double raw = span / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (raw <= factor * magnitude) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

}  // namespace

std::string LinePlotSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                        const std::vector<PlotSeries>& series) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_max = 0.0;
  for (const PlotSeries& s : series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      y_max = std::max(y_max, s.y[i]);
    }
  }
  if (!(x_max >= x_min)) x_min = 0.0, x_max = 1.0;
  if (x_max == x_min) x_max = x_min + 1.0;
  if (y_max <= 0.0) y_max = 1.0;
  const double plot_w = kWidth - kLeft - kRight;
  const double plot_h = kHeight - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + (x - x_min) / (x_max - x_min) * plot_w; };
  const auto py = [&](double y) { return kTop + plot_h - y / y_max * plot_h; };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Number(kWidth) + "\" height=\"" +
                    Number(kHeight) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Number(kWidth / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + Escaped(title) + "</text>\n";
  // Axes and ticks.
  svg += "<path d=\"M" + Number(kLeft) + " " + Number(kTop) + " V" + Number(kTop + plot_h) + " H" + Number(kLeft + plot_w) +
         "\" stroke=\"black\" fill=\"none\"/>\n";
  const double x_step = TickStep(x_max - x_min);
  for (double x = std::ceil(x_min / x_step) * x_step; x <= x_max + 1e-9 * x_step; x += x_step) {
    svg += "<text x=\"" + Number(px(x)) + "\" y=\"" + Number(kTop + plot_h + 18) + "\" text-anchor=\"middle\">" + Number(x) +
           "</text>\n";
  }
  const double y_step = TickStep(y_max);
  for (double y = 0.0; y <= y_max + 1e-9 * y_step; y += y_step) {
    svg += "<line x1=\"" + Number(kLeft) + "\" x2=\"" + Number(kLeft + plot_w) + "\" y1=\"" + Number(py(y)) + "\" y2=\"" +
           Number(py(y)) + "\" stroke=\"#ddd\"/>\n";
    svg += "<text x=\"" + Number(kLeft - 6) + "\" y=\"" + Number(py(y) + 4) + "\" text-anchor=\"end\">" + Number(y) + "</text>\n";
  }
  svg += "<text x=\"" + Number(kLeft + plot_w / 2) + "\" y=\"" + Number(kHeight - 10) + "\" text-anchor=\"middle\">" +
         Escaped(x_label) + "</text>\n";
  svg += "<text transform=\"translate(18 " + Number(kTop + plot_h / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
         Escaped(y_label) + "</text>\n";
  // Series and legend.
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    std::string path;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double cx = px(s.x[i]), cy = py(s.y[i]);
      svg += "<circle cx=\"" + Number(cx) + "\" cy=\"" + Number(cy) + "\" r=\"" + (s.dots ? "1.5" : "3") + "\" fill=\"" +
             s.color + "\"" + (s.dots ? " fill-opacity=\"0.4\"" : "") + "/>\n";
      path += (path.empty() ? "M" : " L") + Number(cx) + " " + Number(cy);
    }
    if (!s.dots && !path.empty()) svg += "<path d=\"" + path + "\" stroke=\"" + s.color + "\" fill=\"none\" stroke-width=\"2\"/>\n";
    const double ly = kTop + 10.0 + 20.0 * static_cast<double>(k);
    svg += "<rect x=\"" + Number(kWidth - kRight + 15) + "\" y=\"" + Number(ly - 8) + "\" width=\"12\" height=\"12\" fill=\"" +
           s.color + "\"/>\n";
    svg += "<text x=\"" + Number(kWidth - kRight + 32) + "\" y=\"" + Number(ly + 2) + "\">" + Escaped(s.label) + "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace touchtrack::app
