// A hand-written SVG line plot of lip tracks against time with the phones along the bottom,
// like the paper's figure 2 (upper and lower lip vertical positions, real and synthesized).
#pragma once

#include <string>
#include <vector>

namespace lipcart {

struct PlotSeries {
  std::string label;
  std::string colour;          // any SVG colour, e.g. "#1f77b4"
  bool dashed = false;         // synthesized tracks are dashed
  std::vector<double> values;  // one per entry of LipPlot::times (mm)
  // Optional dots, e.g. the knots a synthesized track passes through.
  std::vector<double> dot_times, dot_values;
};

struct PlotPhone {
  std::string label;
  double start_s = 0, end_s = 0;
};

struct LipPlot {
  std::string title;
  std::vector<double> times;  // seconds
  std::vector<PlotSeries> series;
  std::vector<PlotPhone> phones;
  std::string y_label = "vertical position (mm)";
  int width = 1100, height = 520;  // pixels
};

// The SVG document. Series shorter than `times` are drawn as far as they go; non-finite
// values break the line.
std::string RenderLipPlotSvg(const LipPlot& plot);

}  // namespace lipcart
