#pragma once
/// @file
/// Figures for reports and papers: panels of axes with ticks, labels that carry their
/// units, legends and true-scale plots, written as SVG or PDF from one drawing.
///
/// One plotting path for every figure the project writes (the run report, the learned
/// model's plot): a `Figure` holds panels (`Axes`), each with its own x and y axes; what
/// is drawn is recorded once and rendered by either back end. Sizes are in points
/// (1/72 in), so that a figure made 252 pt wide (3.5 in) with 8 pt text is set at its size
/// in a two-column paper. A NaN in a line's points leaves a gap there.
///
/// Allocates: yes.  Throws: only std::bad_alloc.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rtlplan::plot {

/// Where a figure's text and lines are set, in points.
struct Size {
  double width = 504.0;   ///< pt (7 in: a page; 252 pt is one column of two)
  double height = 216.0;  ///< pt
  double font = 9.0;      ///< pt: tick labels; axis labels and titles a little larger
};

/// Round tick positions covering [lo, hi]: steps of 1, 2 or 5 times a power of ten, about
/// `target` of them.
std::vector<double> NiceTicks(double lo, double hi, int target = 5);

/// A tick's label: as few digits as the step needs ("0.05", "-2", "1e+03" for large).
std::string TickLabel(double value, double step);

struct LineStyle {
  std::string colour = "#1f77b4";
  double width = 1.0;  ///< pt
  bool dashed = false;
  double opacity = 1.0;
  LineStyle() = default;
  LineStyle(std::string colour_, double width_ = 1.0, bool dashed_ = false, double opacity_ = 1.0)
      : colour(std::move(colour_)), width(width_), dashed(dashed_), opacity(opacity_) {}
};

struct FillStyle {
  std::string colour = "#cccccc";
  double opacity = 1.0;
  std::string stroke;  ///< "" for none
  double stroke_width = 0.5;
  bool dashed_stroke = false;
  FillStyle() = default;
  FillStyle(std::string colour_, double opacity_ = 1.0, std::string stroke_ = {},
            double stroke_width_ = 0.5, bool dashed_stroke_ = false)
      : colour(std::move(colour_)),
        opacity(opacity_),
        stroke(std::move(stroke_)),
        stroke_width(stroke_width_),
        dashed_stroke(dashed_stroke_) {}
};

/// One panel: its data ranges, labels and what is drawn in it (in data coordinates).
class Axes {
 public:
  /// The axes' labels, each with its unit: "time (s)", "B(x) (m)".
  void SetLabels(std::string x, std::string y);
  void SetTitle(std::string title);
  /// Fixed ranges; without them, the data's range (with a 4 % margin) rounded to ticks.
  void SetXRange(double lo, double hi);
  void SetYRange(double lo, double hi);
  /// One data unit is as long on x as on y (a top view in true scale).
  void SetEqualAspect(bool equal = true);
  /// Named rows instead of numbers on y (row i at y = i, the first at the top).
  void SetYCategories(std::vector<std::string> names);
  /// The legend's corner: "upper right" (default), "upper left", "lower right",
  /// "lower left", or "outside" (to the right of the panel).
  void SetLegend(std::string where);

  /// A polyline; a NaN coordinate breaks it. `label` puts it in the legend.
  void Line(const std::vector<double>& x, const std::vector<double>& y, LineStyle style,
            std::string label = {});
  /// A rectangle [x0, x1] × [y0, y1]; an ellipse inscribed in it with `ellipse`.
  void Rect(double x0, double y0, double x1, double y1, FillStyle style, std::string label = {},
            bool ellipse = false);
  /// A vertical line across the panel at x (an event), with an optional short label at
  /// the top (`label_row` staggers labels that would overlap).
  void VLine(double x, LineStyle style, std::string label = {}, int label_row = 0);
  /// A horizontal line across the panel at y (a zero line, a limit).
  void HLine(double y, LineStyle style, std::string label = {});
  /// Text at a data point.
  void Text(double x, double y, std::string text, std::string colour = "#333333");
  /// A legend entry with nothing drawn (a key for marks drawn elsewhere).
  void LegendEntry(std::string label, LineStyle style, bool filled = false);

  struct Item;  // what is drawn, in order (defined in figure.cc)
  ~Axes();
  Axes();
  Axes(Axes&&) noexcept;
  Axes& operator=(Axes&&) noexcept;

 private:
  friend class Figure;
  std::string x_label_, y_label_, title_, legend_ = "upper right";
  std::optional<double> x_lo_, x_hi_, y_lo_, y_hi_;
  bool equal_ = false;
  std::vector<std::string> categories_;
  std::vector<Item> items_;
};

/// A figure: panels stacked top to bottom (sharing nothing but the width), a title, and
/// a caption under them.
class Figure {
 public:
  explicit Figure(Size size = {});
  /// A new panel below the others; `weight` its share of the height.
  Axes& AddAxes(double weight = 1.0);
  void SetTitle(std::string title);
  void SetCaption(std::string caption);

  std::string Svg() const;
  std::string Pdf() const;
  /// "svg" or "pdf".
  std::string Render(std::string_view format) const;

 private:
  struct Drawing;
  Drawing Draw() const;
  Size size_;
  std::string title_, caption_;
  std::vector<Axes> axes_;
  std::vector<double> weights_;
};

/// Writes `figure` as PATH.svg and, when `pdf`, PATH.pdf (PATH without extension);
/// throws std::runtime_error naming the file that cannot be written.
void WriteFigure(const Figure& figure, const std::string& path_without_extension, bool pdf);

/// "&", "<", ">" and quotes escaped for SVG text.
std::string XmlEscape(std::string_view text);

}  // namespace rtlplan::plot
