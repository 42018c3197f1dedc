// Figures: round ticks, labels with units, legends, gaps where the data has none, true
// scale, and the same drawing as SVG and as a PDF whose cross-reference table is right.
#include "rtlplan/plot/figure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

namespace rtlplan::plot {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Plot, TicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(NiceTicks(0, 60, 6), (std::vector<double>{0, 10, 20, 30, 40, 50, 60}));
  EXPECT_EQ(NiceTicks(-0.013, 0.041, 5), (std::vector<double>{-0.01, 0, 0.01, 0.02, 0.03, 0.04}));
  EXPECT_EQ(NiceTicks(3, 3, 5), std::vector<double>{});
  EXPECT_EQ(NiceTicks(0, NAN, 5), std::vector<double>{});
  EXPECT_EQ(TickLabel(0.05, 0.01), "0.05");
  EXPECT_EQ(TickLabel(-2, 1), "-2");
  EXPECT_EQ(TickLabel(20, 10), "20");
  EXPECT_EQ(TickLabel(-1e-17, 0.01), "0.00");
}

TEST(Plot, AFigureHasItsAxesLabelsTicksAndLegend) {
  Figure fig(Size{252, 160, 8});
  fig.SetTitle("tracking");
  Axes& a = fig.AddAxes();
  a.SetLabels("time (s)", "|e| (m)");
  a.SetXRange(0, 60);
  a.Line({0, 30, 60}, {0, 0.02, 0.01}, {"#1f77b4", 1.0}, "sqrt(V)");
  a.VLine(25, {"#999999", 0.5, true}, "stain");
  const std::string svg = fig.Svg();
  EXPECT_NE(svg.find(">time (s)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">|e| (m)</text>"), std::string::npos);
  EXPECT_NE(svg.find("rotate(-90"), std::string::npos);       // the y label stands up
  EXPECT_NE(svg.find(">sqrt(V)</text>"), std::string::npos);  // the legend
  EXPECT_NE(svg.find(">stain</text>"), std::string::npos);
  for (const char* tick : {">0</text>", ">20</text>", ">40</text>", ">60</text>"})
    EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  EXPECT_NE(svg.find("width=\"252pt\" height=\"160pt\""), std::string::npos);
  EXPECT_NE(svg.find("font-size=\"8\""), std::string::npos);
}

TEST(Plot, ANanInALineLeavesAGap) {
  Figure fig;
  Axes& a = fig.AddAxes();
  a.Line({0, 1, 2, 3, 4}, {1, 2, NAN, 2, 1}, {});
  const std::string svg = fig.Svg();
  // Two data polylines (besides the frame and the ticks, which are drawn as polylines too).
  const std::regex data("<polyline fill=\"none\" stroke=\"#1f77b4\"");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(svg.begin(), svg.end(), data), std::sregex_iterator()), 2);
}

TEST(Plot, EqualAspectDrawsAMetreAsLongOnBothAxes) {
  Figure fig(Size{400, 200, 9});
  Axes& a = fig.AddAxes();
  a.SetEqualAspect();
  a.SetLabels("x (m)", "y (m)");
  a.Rect(0, 0, 1, 1, {"#cccccc", 1.0, "#000000"}, "a 1 m square");
  const std::string svg = fig.Svg();
  const std::regex rect(
      R"re(<rect x="[0-9.]+" y="[0-9.]+" width="([0-9.]+)" height="([0-9.]+)" fill="#cccccc")re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, rect)) << svg;
  EXPECT_NEAR(std::stod(m[1]), std::stod(m[2]), 0.02);
}

TEST(Plot, ThePdfIsTheSameDrawingWithACorrectCrossReference) {
  Figure fig(Size{252, 160, 8});
  Axes& a = fig.AddAxes();
  a.SetLabels("time (s)", "η (m²/s)");
  a.Line({0, 1}, {0, 1}, {"#ff7f0e", 1.0, false, 0.5}, "relaxation (a)");
  a.Rect(0.2, 0.2, 0.4, 0.4, {"#2ca02c", 0.3}, "", true);
  const std::string pdf = fig.Pdf();
  ASSERT_EQ(pdf.rfind("%PDF-1.4\n", 0), 0u);
  EXPECT_NE(pdf.find("/BaseFont /Helvetica"), std::string::npos);
  EXPECT_NE(pdf.find("(time \\(s\\)) Tj"), std::string::npos);        // parentheses escaped
  EXPECT_NE(pdf.find("(eta \\(m\\262/s\\)) Tj"), std::string::npos);  // η spelt, ² in WinAnsi
  EXPECT_NE(pdf.find("/CA 0.5"), std::string::npos);                  // the line's opacity
  EXPECT_NE(pdf.find("/MediaBox [0 0 252 160]"), std::string::npos);
  // Every object is where the table says.
  const std::size_t startxref = pdf.rfind("startxref\n");
  ASSERT_NE(startxref, std::string::npos);
  const std::size_t xref = std::stoul(pdf.substr(startxref + 10));
  ASSERT_EQ(pdf.compare(xref, 5, "xref\n"), 0);
  const std::regex entry("([0-9]{10}) 00000 n ");
  int objects = 0;
  for (auto it = std::sregex_iterator(pdf.begin() + static_cast<long>(xref), pdf.end(), entry);
       it != std::sregex_iterator(); ++it) {
    ++objects;
    const std::size_t at = std::stoul((*it)[1]);
    EXPECT_EQ(
        pdf.compare(at, std::to_string(objects).size() + 6, std::to_string(objects) + " 0 obj"), 0)
        << "object " << objects;
  }
  EXPECT_EQ(objects, 6);
  // The content stream's length is its length.
  const std::regex length(R"(/Length ([0-9]+) >>\nstream\n)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(pdf, m, length));
  const std::size_t begin = static_cast<std::size_t>(m.position(0) + m.length(0));
  EXPECT_EQ(pdf.compare(begin + std::stoul(m[1]), 9, "endstream"), 0);
  EXPECT_EQ(Count(pdf, " Tj"), Count(fig.Svg(), "</text>"));  // the same texts
}

TEST(Plot, CategoriesPutTheFirstRowOnTop) {
  Figure fig;
  Axes& a = fig.AddAxes();
  a.SetYCategories({"wleft", "wright", "hold"});
  a.SetLabels("time (s)", "");
  a.Rect(0, -0.4, 10, 0.4, {"#1f77b4"});
  a.Rect(10, 1.6, 20, 2.4, {"#bbbbbb"});
  const std::string svg = fig.Svg();
  const std::size_t wleft = svg.find(">wleft</text>"), hold = svg.find(">hold</text>");
  ASSERT_NE(wleft, std::string::npos);
  ASSERT_NE(hold, std::string::npos);
  auto y_of = [&](std::size_t at) {
    const std::size_t open = svg.rfind("<text", at);
    const std::size_t y = svg.find(" y=\"", open) + 4;
    return std::stod(svg.substr(y));
  };
  EXPECT_LT(y_of(wleft), y_of(hold));
}

}  // namespace
}  // namespace rtlplan::plot
