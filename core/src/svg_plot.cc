#include "lipcart/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lipcart {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks.
double NiceStep(double range, int target) {
  if (!(range > 0)) return 1;
  const double raw = range / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (raw <= m * p) return m * p;
  }
  return 10 * p;
}

std::string TickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

}  // namespace

std::string RenderLipPlotSvg(const LipPlot& plot) {
  const double w = plot.width, h = plot.height;
  const double left = 72, right = 24, top = 70, bottom = 104;
  const double pw = w - left - right, ph = h - top - bottom;

  double t0 = 0, t1 = 1;
  if (!plot.times.empty()) {
    t0 = plot.times.front();
    t1 = plot.times.back();
  }
  for (const auto& p : plot.phones) {
    t0 = std::min(t0, p.start_s);
    t1 = std::max(t1, p.end_s);
  }
  if (!(t1 > t0)) t1 = t0 + 1;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : plot.series) {
    for (double v : s.values) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1) lo -= 0.5, hi += 0.5;
  const double pad = 0.06 * (hi - lo);
  const double ystep = NiceStep(hi - lo + 2 * pad, 8);
  const double y0 = std::floor((lo - pad) / ystep) * ystep;
  const double y1 = std::ceil((hi + pad) / ystep) * ystep;
  const auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * pw; };
  const auto Y = [&](double v) { return top + (y1 - v) / (y1 - y0) * ph; };

  std::string s;
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(w) + "\" height=\"" + Num(h) +
       "\" viewBox=\"0 0 " + Num(w) + " " + Num(h) +
       "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + Num(w / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" +
       Escape(plot.title) + "</text>\n";

  // Phone strip: alternate shading and two label rows so short phones stay readable.
  const double strip = top + ph + 30;
  for (size_t i = 0; i < plot.phones.size(); ++i) {
    const PlotPhone& p = plot.phones[i];
    const double a = X(p.start_s), b = X(p.end_s);
    s += "<line x1=\"" + Num(a) + "\" y1=\"" + Num(top) + "\" x2=\"" + Num(a) + "\" y2=\"" +
         Num(strip + 36) + "\" stroke=\"#dddddd\" stroke-width=\"1\"/>\n";
    if (i % 2 == 0) {
      s += "<rect x=\"" + Num(a) + "\" y=\"" + Num(strip) + "\" width=\"" + Num(b - a) +
           "\" height=\"36\" fill=\"#f0f0f0\"/>\n";
    }
    s += "<text x=\"" + Num(0.5 * (a + b)) + "\" y=\"" + Num(strip + (i % 2 ? 30 : 14)) +
         "\" text-anchor=\"middle\" font-size=\"11\">" + Escape(p.label) + "</text>\n";
  }
  s += "<text x=\"" + Num(left - 8) + "\" y=\"" + Num(strip + 22) +
       "\" text-anchor=\"end\" font-size=\"11\">phones</text>\n";

  // Axes, grid and ticks.
  s += "<rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" + Num(pw) + "\" height=\"" +
       Num(ph) + "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double v = y0; v <= y1 + 1e-9 * ystep; v += ystep) {
    s += "<line x1=\"" + Num(left) + "\" y1=\"" + Num(Y(v)) + "\" x2=\"" + Num(left + pw) +
         "\" y2=\"" + Num(Y(v)) + "\" stroke=\"#eeeeee\"/>\n";
    s += "<text x=\"" + Num(left - 6) + "\" y=\"" + Num(Y(v) + 4) + "\" text-anchor=\"end\">" +
         TickLabel(v, ystep) + "</text>\n";
  }
  const double xstep = NiceStep(t1 - t0, 10);
  for (double t = std::ceil(t0 / xstep) * xstep; t <= t1 + 1e-9; t += xstep) {
    s += "<line x1=\"" + Num(X(t)) + "\" y1=\"" + Num(top + ph) + "\" x2=\"" + Num(X(t)) +
         "\" y2=\"" + Num(top + ph + 5) + "\" stroke=\"black\"/>\n";
    s += "<text x=\"" + Num(X(t)) + "\" y=\"" + Num(top + ph + 18) + "\" text-anchor=\"middle\">" +
         TickLabel(t, xstep) + "</text>\n";
  }
  s += "<text x=\"" + Num(left + pw / 2) + "\" y=\"" + Num(h - 10) +
       "\" text-anchor=\"middle\">time (s)</text>\n";
  s += "<text transform=\"translate(18 " + Num(top + ph / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + Escape(plot.y_label) + "</text>\n";

  // Series, clipped to the plot area.
  s += "<clipPath id=\"area\"><rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" +
       Num(pw) + "\" height=\"" + Num(ph) + "\"/></clipPath>\n<g clip-path=\"url(#area)\">\n";
  for (const auto& series : plot.series) {
    const std::string style = "fill=\"none\" stroke=\"" + series.colour +
                              "\" stroke-width=\"1.8\"" +
                              (series.dashed ? " stroke-dasharray=\"7 4\"" : "");
    std::string points;
    const size_t n = std::min(series.values.size(), plot.times.size());
    for (size_t i = 0; i <= n; ++i) {
      if (i < n && std::isfinite(series.values[i])) {
        points += Num(X(plot.times[i])) + "," + Num(Y(series.values[i])) + " ";
      } else if (!points.empty()) {
        s += "<polyline " + style + " points=\"" + points + "\"/>\n";
        points.clear();
      }
    }
    for (size_t i = 0; i < std::min(series.dot_times.size(), series.dot_values.size()); ++i) {
      s += "<circle cx=\"" + Num(X(series.dot_times[i])) + "\" cy=\"" +
           Num(Y(series.dot_values[i])) + "\" r=\"3\" fill=\"" + series.colour + "\"/>\n";
    }
  }
  s += "</g>\n";

  // Legend: one row between the title and the plot, so it never hides a track.
  double lx = left;
  for (const auto& series : plot.series) {
    const double y = top - 14;
    s += "<line x1=\"" + Num(lx) + "\" y1=\"" + Num(y - 4) + "\" x2=\"" + Num(lx + 36) +
         "\" y2=\"" + Num(y - 4) + "\" stroke=\"" + series.colour + "\" stroke-width=\"2\"" +
         (series.dashed ? " stroke-dasharray=\"7 4\"" : "") + "/>\n";
    s += "<text x=\"" + Num(lx + 42) + "\" y=\"" + Num(y) + "\">" + Escape(series.label) +
         "</text>\n";
    lx += 60 + 7.0 * static_cast<double>(series.label.size());
  }
  s += "</svg>\n";
  return s;
}

}  // namespace lipcart
