// The lip-track SVG has what figure 2 needs: axes in seconds and mm, phones, a legend.
#include "lipcart/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lipcart {
namespace {

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

LipPlot TwoSecondPlot() {
  LipPlot plot;
  plot.title = "UL & LL <test>";
  for (int f = 0; f < 120; ++f) plot.times.push_back(f / 60.0);
  PlotSeries ul{"UL recorded", "#1f5fbf", false, {}, {}, {}};
  PlotSeries ll{"LL synthesized", "#c0392b", true, {}, {0.5}, {-20}};
  for (double t : plot.times) {
    ul.values.push_back(5 + std::sin(6 * t));
    ll.values.push_back(-20 - 4 * std::sin(6 * t));
  }
  ll.values[60] = NAN;  // breaks the line in two
  plot.series = {ul, ll};
  plot.phones = {{"sil", 0, 0.4}, {"b", 0.4, 0.55}, {"aa", 0.55, 1.2}, {"sil", 1.2, 2.0}};
  return plot;
}

TEST(LipPlotSvg, HasTimeAndMmAxesPhoneLabelsAndALegend) {
  const std::string svg = RenderLipPlotSvg(TwoSecondPlot());
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find(">time (s)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">vertical position (mm)</text>"), std::string::npos);
  for (const char* label : {">sil<", ">b<", ">aa<", ">UL recorded<", ">LL synthesized<"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  EXPECT_NE(svg.find("UL &amp; LL &lt;test&gt;"), std::string::npos);  // escaped title
  EXPECT_NE(svg.find(">1.0</text>"), std::string::npos);               // a seconds tick
  EXPECT_NE(svg.find(">-20</text>"), std::string::npos);               // an mm tick
  EXPECT_EQ(Count(svg, "<polyline"), 3u);  // UL whole, LL broken at the NaN
  EXPECT_EQ(Count(svg, "<circle"), 1u);
  EXPECT_GE(Count(svg, "stroke-dasharray"), 2u);  // the dashed series and its legend entry
}

}  // namespace
}  // namespace lipcart
