#include "rtlplan/plot/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "rtlplan/core/file.h"

namespace rtlplan::plot {

// --- What a panel holds --------------------------------------------------------------

struct Axes::Item {
  enum class Kind : std::uint8_t { kLine, kRect, kVLine, kHLine, kText, kKey } kind;
  std::vector<double> x, y;  // kLine; kRect: {x0, x1}, {y0, y1}; kVLine: {x}; kHLine: {y}
  LineStyle line;
  FillStyle fill;
  bool ellipse = false;
  bool key_filled = false;
  std::string label;  // legend (or the VLine's / Text's own text)
  int row = 0;
};

Axes::Axes() = default;
Axes::~Axes() = default;
Axes::Axes(Axes&&) noexcept = default;
Axes& Axes::operator=(Axes&&) noexcept = default;

void Axes::SetLabels(std::string x, std::string y) {
  x_label_ = std::move(x);
  y_label_ = std::move(y);
}
void Axes::SetTitle(std::string title) { title_ = std::move(title); }
void Axes::SetXRange(double lo, double hi) {
  x_lo_ = lo;
  x_hi_ = hi;
}
void Axes::SetYRange(double lo, double hi) {
  y_lo_ = lo;
  y_hi_ = hi;
}
void Axes::SetEqualAspect(bool equal) { equal_ = equal; }
void Axes::SetYCategories(std::vector<std::string> names) { categories_ = std::move(names); }
void Axes::SetLegend(std::string where) { legend_ = std::move(where); }

void Axes::Line(const std::vector<double>& x, const std::vector<double>& y, LineStyle style,
                std::string label) {
  Item it{Item::Kind::kLine, x, y, std::move(style), {}, false, false, std::move(label), 0};
  it.y.resize(it.x.size(), std::numeric_limits<double>::quiet_NaN());
  items_.push_back(std::move(it));
}
void Axes::Rect(double x0, double y0, double x1, double y1, FillStyle style, std::string label,
                bool ellipse) {
  items_.push_back({Item::Kind::kRect,
                    {std::min(x0, x1), std::max(x0, x1)},
                    {std::min(y0, y1), std::max(y0, y1)},
                    {},
                    std::move(style),
                    ellipse,
                    false,
                    std::move(label),
                    0});
}
void Axes::VLine(double x, LineStyle style, std::string label, int label_row) {
  items_.push_back({Item::Kind::kVLine,
                    {x},
                    {},
                    std::move(style),
                    {},
                    false,
                    false,
                    std::move(label),
                    label_row});
}
void Axes::HLine(double y, LineStyle style, std::string label) {
  items_.push_back(
      {Item::Kind::kHLine, {}, {y}, std::move(style), {}, false, false, std::move(label), 0});
}
void Axes::Text(double x, double y, std::string text, std::string colour) {
  LineStyle s;
  s.colour = std::move(colour);
  items_.push_back(
      {Item::Kind::kText, {x}, {y}, std::move(s), {}, false, false, std::move(text), 0});
}
void Axes::LegendEntry(std::string label, LineStyle style, bool filled) {
  items_.push_back(
      {Item::Kind::kKey, {}, {}, std::move(style), {}, false, filled, std::move(label), 0});
}

// --- Ticks ---------------------------------------------------------------------------

namespace {

double NiceStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  const double nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  return nice * power;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(std::isfinite(lo) && std::isfinite(hi)) || !(hi > lo)) return out;
  const double step = NiceStep(hi - lo, target);
  // step = m·10^e (m of 1, 2, 5, 10): ticks as k·m·10^e, divided rather than multiplied by
  // a power of ten below 1, so that 3 steps of 0.01 are 0.03, not 0.030000000000000002.
  const int e = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const double m = std::round(step / std::pow(10.0, e));
  const double scale = std::pow(10.0, std::abs(e));
  auto at = [&](double k) { return e >= 0 ? k * m * scale : k * m / scale; };
  const double first = std::ceil(lo / step - 1e-9);
  for (int i = 0; i < 1000; ++i) {
    const double v = at(first + i);
    if (v > hi + 1e-9 * step) break;
    out.push_back(v == 0 ? 0.0 : v);
  }
  return out;
}

std::string TickLabel(double value, double step) {
  char buf[32];
  const double a = std::max(std::abs(value), std::abs(step));
  if (a >= 1e5 || (a < 1e-3 && value != 0)) {
    std::snprintf(buf, sizeof buf, "%.2g", value);
    return buf;
  }
  int digits = 0;
  if (step > 0) digits = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  std::string s = buf;
  if (s == "-0" || (s.starts_with("-0.") && s.find_first_not_of("-0.") == std::string::npos))
    s = s.substr(1);
  return s;
}

std::string XmlEscape(std::string_view text) {
  std::string out;
  for (const char c : text) {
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

// --- The drawing: primitives in points, y down -----------------------------------------

namespace {

struct Op {
  enum class Kind : std::uint8_t { kPath, kRect, kEllipse, kText, kClip, kUnclip };
  Kind kind = Kind::kPath;
  std::vector<std::pair<double, double>> points;  // kPath
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;          // kRect, kEllipse, kClip; kText: x0, y0
  std::string stroke, fill;                       // "" for none
  double width = 0.5, stroke_opacity = 1, fill_opacity = 1;
  bool dashed = false;
  std::string text;
  double size = 9;
  int anchor = 0;  // 0 start, 1 middle, 2 end
  bool vertical = false;
};

Op MakeOp(Op::Kind kind) {
  Op op;
  op.kind = kind;
  return op;
}

// An estimate of Helvetica's advance widths (in em) for laying text out: exact enough to
// centre a label and size a legend.
double TextWidth(std::string_view text, double size) {
  double em = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c & 0xC0) == 0x80) continue;  // a UTF-8 continuation byte
    if (c >= 0x80) {
      em += 0.6;
    } else if (std::string_view("il.,:;'|!I ").find(static_cast<char>(c)) !=
               std::string_view::npos) {
      em += 0.28;
    } else if (std::string_view("mwMW").find(static_cast<char>(c)) != std::string_view::npos) {
      em += 0.83;
    } else if (std::string_view("ftrj()[]-").find(static_cast<char>(c)) != std::string_view::npos) {
      em += 0.33;
    } else if (c >= 'A' && c <= 'Z') {
      em += 0.67;
    } else {
      em += 0.55;
    }
  }
  return em * size * 1.08;  // a little over Helvetica: the fonts that stand in are wider
}

struct Frame {
  double x0, y0, x1, y1;      // the panel's plot area, pt
  double xlo, xhi, ylo, yhi;  // its data ranges
  bool inverted = false;      // categories: row 0 at the top
  double px(double x) const { return x0 + (x - xlo) / (xhi - xlo) * (x1 - x0); }
  double py(double y) const {
    const double f = (y - ylo) / (yhi - ylo);
    return inverted ? y0 + f * (y1 - y0) : y1 - f * (y1 - y0);
  }
};

void Extend(double& lo, double& hi, double v) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

// The data ranges of a panel: given, or the data's with a margin, rounded out to ticks.
void Ranges(const Axes& a, const std::vector<Axes::Item>& items,
            const std::vector<std::string>& categories, std::optional<double> x_lo,
            std::optional<double> x_hi, std::optional<double> y_lo, std::optional<double> y_hi,
            double& xlo, double& xhi, double& ylo, double& yhi) {
  (void)a;
  xlo = ylo = std::numeric_limits<double>::infinity();
  xhi = yhi = -std::numeric_limits<double>::infinity();
  for (const Axes::Item& it : items) {
    switch (it.kind) {
      case Axes::Item::Kind::kLine:
        for (std::size_t i = 0; i < it.x.size(); ++i) {
          if (!std::isfinite(it.x[i]) || !std::isfinite(it.y[i])) continue;
          Extend(xlo, xhi, it.x[i]);
          Extend(ylo, yhi, it.y[i]);
        }
        break;
      case Axes::Item::Kind::kRect:
      case Axes::Item::Kind::kText:
        for (const double v : it.x) Extend(xlo, xhi, v);
        for (const double v : it.y) Extend(ylo, yhi, v);
        break;
      case Axes::Item::Kind::kVLine:
        Extend(xlo, xhi, it.x[0]);
        break;
      case Axes::Item::Kind::kHLine:
        Extend(ylo, yhi, it.y[0]);
        break;
      case Axes::Item::Kind::kKey:
        break;
    }
  }
  auto settle = [](double& lo, double& hi, std::optional<double> flo, std::optional<double> fhi) {
    if (flo && fhi && *fhi > *flo) {
      lo = *flo;
      hi = *fhi;
      return;
    }
    if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
    if (!(hi > lo)) {
      const double d = std::max(1e-9, std::abs(lo) * 0.1 + (lo == 0 ? 1 : 0));
      lo -= d;
      hi += d;
    }
    const double margin = 0.04 * (hi - lo);
    lo -= margin;
    hi += margin;
    const double step = NiceStep(hi - lo, 5);
    lo = std::floor(lo / step + 1e-9) * step;
    hi = std::ceil(hi / step - 1e-9) * step;
  };
  settle(xlo, xhi, x_lo, x_hi);
  if (!categories.empty()) {
    ylo = -0.5;
    yhi = static_cast<double>(categories.size()) - 0.5;
  } else {
    settle(ylo, yhi, y_lo, y_hi);
  }
}

}  // namespace

struct Figure::Drawing {
  std::vector<Op> ops;
  double width = 0, height = 0;
};

Figure::Figure(Size size) : size_(size) {}

Axes& Figure::AddAxes(double weight) {
  axes_.emplace_back();
  weights_.push_back(std::max(0.05, weight));
  return axes_.back();
}
void Figure::SetTitle(std::string title) { title_ = std::move(title); }
void Figure::SetCaption(std::string caption) { caption_ = std::move(caption); }

Figure::Drawing Figure::Draw() const {
  Drawing d;
  d.width = size_.width;
  d.height = size_.height;
  const double f = size_.font, label_size = f * 1.1, small = f * 0.85;
  auto text = [&](double x, double y, std::string s, double sz, int anchor, bool vertical = false,
                  std::string colour = "#000000") {
    Op op = MakeOp(Op::Kind::kText);
    op.x0 = x;
    op.y0 = y;
    op.text = std::move(s);
    op.size = sz;
    op.anchor = anchor;
    op.vertical = vertical;
    op.fill = std::move(colour);
    d.ops.push_back(std::move(op));
  };
  auto path = [&](std::vector<std::pair<double, double>> pts, const LineStyle& s) {
    Op op = MakeOp(Op::Kind::kPath);
    op.points = std::move(pts);
    op.stroke = s.colour;
    op.width = s.width;
    op.dashed = s.dashed;
    op.stroke_opacity = s.opacity;
    d.ops.push_back(std::move(op));
  };
  // White page.
  {
    Op bg = MakeOp(Op::Kind::kRect);
    bg.x1 = size_.width;
    bg.y1 = size_.height;
    bg.fill = "#ffffff";
    d.ops.push_back(bg);
  }
  double top = 4;
  if (!title_.empty()) {
    text(size_.width / 2, top + label_size * 1.1, title_, label_size * 1.1, 1);
    top += label_size * 1.6;
  }
  // The caption, wrapped to the width.
  std::vector<std::string> caption_lines;
  {
    std::string line, word;
    std::istringstream words(caption_);
    while (words >> word) {
      const std::string next = line.empty() ? word : line + " " + word;
      if (!line.empty() && TextWidth(next, small) > size_.width - 24) {
        caption_lines.push_back(line);
        line = word;
      } else {
        line = next;
      }
    }
    if (!line.empty()) caption_lines.push_back(line);
  }
  const double caption_h = caption_lines.empty() ? 0 : caption_lines.size() * small * 1.3 + 4;
  const double bottom = size_.height - caption_h - 2;
  for (std::size_t i = 0; i < caption_lines.size(); ++i)
    text(6, bottom + 2 + (i + 1) * small * 1.3 - 2, caption_lines[i], small, 0, false, "#333333");
  // Panels, stacked.
  double total = 0;
  for (const double w : weights_) total += w;
  const double available = bottom - top;
  double y = top;
  int clip_id = 0;
  // One left edge for every panel: the widest y tick labels among them.
  double widest_left = 0;
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    const Axes& a = axes_[k];
    const double h = available * weights_[k] / total;
    double xlo, xhi, ylo, yhi;
    Ranges(a, a.items_, a.categories_, a.x_lo_, a.x_hi_, a.y_lo_, a.y_hi_, xlo, xhi, ylo, yhi);
    const std::vector<double> ticks =
        NiceTicks(ylo, yhi, std::clamp(static_cast<int>(h / (f * 2.4)), 4, 8));
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
    double w = 0;
    if (a.categories_.empty()) {
      for (const double t : ticks) w = std::max(w, TextWidth(TickLabel(t, step), f));
    } else {
      for (const std::string& c : a.categories_) w = std::max(w, TextWidth(c, f));
    }
    widest_left = std::max(widest_left, 6 + (a.y_label_.empty() ? 0 : label_size * 1.4) + w + 6);
  }
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    const Axes& a = axes_[k];
    const double h = available * weights_[k] / total;
    Frame fr{};
    Ranges(a, a.items_, a.categories_, a.x_lo_, a.x_hi_, a.y_lo_, a.y_hi_, fr.xlo, fr.xhi, fr.ylo,
           fr.yhi);
    fr.inverted = !a.categories_.empty();
    const std::vector<double> yticks =
        NiceTicks(fr.ylo, fr.yhi, std::clamp(static_cast<int>(h / (f * 2.4)), 4, 8));
    const double ystep = yticks.size() > 1 ? yticks[1] - yticks[0] : 1;
    double ytick_w = 0;
    if (a.categories_.empty()) {
      for (const double t : yticks) ytick_w = std::max(ytick_w, TextWidth(TickLabel(t, ystep), f));
    } else {
      for (const std::string& c : a.categories_) ytick_w = std::max(ytick_w, TextWidth(c, f));
    }
    // Legend entries, and its width when it stands outside.
    std::vector<const Axes::Item*> keys;
    for (const Axes::Item& it : a.items_) {
      if (!it.label.empty() && it.kind != Axes::Item::Kind::kVLine &&
          it.kind != Axes::Item::Kind::kText)
        keys.push_back(&it);
    }
    double legend_w = 0;
    for (const Axes::Item* it : keys) legend_w = std::max(legend_w, TextWidth(it->label, small));
    legend_w += 24;
    const bool outside = a.legend_ == "outside" && !keys.empty();
    const double left =
        std::max(widest_left, 6 + (a.y_label_.empty() ? 0 : label_size * 1.4) + ytick_w + 6);
    const double right = outside ? legend_w + 10 : 8;
    int label_rows = 0;
    for (const Axes::Item& it : a.items_) {
      if (it.kind == Axes::Item::Kind::kVLine && !it.label.empty())
        label_rows = std::max(label_rows, it.row + 1);
    }
    const double strip = label_rows > 0 ? label_rows * small * 1.05 + 3 : 0;
    const double panel_top = y + (a.title_.empty() ? 4 : label_size * 1.6) + strip;
    const double panel_bottom = y + h - f * 1.4 - (a.x_label_.empty() ? 0 : label_size * 1.4) - 4;
    fr.x0 = left;
    fr.x1 = size_.width - right;
    fr.y0 = panel_top;
    fr.y1 = std::max(panel_top + 10, panel_bottom);
    if (a.equal_ && a.categories_.empty()) {
      // Widen the range that is short, so that a metre is as long on both axes.
      const double sx = (fr.xhi - fr.xlo) / (fr.x1 - fr.x0),
                   sy = (fr.yhi - fr.ylo) / (fr.y1 - fr.y0);
      if (sx > sy) {
        const double c = (fr.ylo + fr.yhi) / 2, half = sx * (fr.y1 - fr.y0) / 2;
        fr.ylo = c - half;
        fr.yhi = c + half;
      } else {
        const double c = (fr.xlo + fr.xhi) / 2, half = sy * (fr.x1 - fr.x0) / 2;
        fr.xlo = c - half;
        fr.xhi = c + half;
      }
    }
    if (!a.title_.empty()) text(fr.x0, y + label_size * 1.15, a.title_, label_size, 0);
    const std::vector<double> xticks =
        NiceTicks(fr.xlo, fr.xhi, std::max(2, static_cast<int>((fr.x1 - fr.x0) / (f * 6))));
    const std::vector<double> yt =
        a.categories_.empty()
            ? NiceTicks(fr.ylo, fr.yhi,
                        std::clamp(static_cast<int>((fr.y1 - fr.y0) / (f * 2.4)), 4, 8))
            : std::vector<double>{};
    const double xstep = xticks.size() > 1 ? xticks[1] - xticks[0] : 1;
    const double ystep2 = yt.size() > 1 ? yt[1] - yt[0] : 1;
    // Grid at the ticks.
    const LineStyle grid{"#e4e4e4", 0.4, false, 1.0};
    for (const double t : xticks) path({{fr.px(t), fr.y0}, {fr.px(t), fr.y1}}, grid);
    for (const double t : yt) path({{fr.x0, fr.py(t)}, {fr.x1, fr.py(t)}}, grid);
    // What is drawn, clipped to the panel.
    {
      Op clip = MakeOp(Op::Kind::kClip);
      clip.x0 = fr.x0;
      clip.y0 = fr.y0;
      clip.x1 = fr.x1;
      clip.y1 = fr.y1;
      clip.text = "c" + std::to_string(clip_id++);
      d.ops.push_back(clip);
    }
    for (const Axes::Item& it : a.items_) {
      switch (it.kind) {
        case Axes::Item::Kind::kLine: {
          std::vector<std::pair<double, double>> run;
          for (std::size_t i = 0; i <= it.x.size(); ++i) {
            const bool ok = i < it.x.size() && std::isfinite(it.x[i]) && std::isfinite(it.y[i]);
            if (ok) {
              // Far outside points are pulled in (the clip cuts the rest).
              const double px = std::clamp(fr.px(it.x[i]), -1e4, 1e5);
              const double py = std::clamp(fr.py(it.y[i]), -1e4, 1e5);
              run.emplace_back(px, py);
            } else if (!run.empty()) {
              if (run.size() == 1) run.push_back(run.front());
              path(std::move(run), it.line);
              run.clear();
            }
          }
          break;
        }
        case Axes::Item::Kind::kRect: {
          Op op = MakeOp(it.ellipse ? Op::Kind::kEllipse : Op::Kind::kRect);
          op.x0 = fr.px(it.x[0]);
          op.x1 = fr.px(it.x[1]);
          op.y0 = std::min(fr.py(it.y[0]), fr.py(it.y[1]));
          op.y1 = std::max(fr.py(it.y[0]), fr.py(it.y[1]));
          op.fill = it.fill.colour;
          op.fill_opacity = it.fill.opacity;
          op.stroke = it.fill.stroke;
          op.width = it.fill.stroke_width;
          op.dashed = it.fill.dashed_stroke;
          d.ops.push_back(std::move(op));
          break;
        }
        case Axes::Item::Kind::kVLine:
          path({{fr.px(it.x[0]), fr.y0}, {fr.px(it.x[0]), fr.y1}}, it.line);
          break;
        case Axes::Item::Kind::kHLine:
          path({{fr.x0, fr.py(it.y[0])}, {fr.x1, fr.py(it.y[0])}}, it.line);
          break;
        case Axes::Item::Kind::kText:
          text(fr.px(it.x[0]), fr.py(it.y[0]), it.label, small, 0, false, it.line.colour);
          break;
        case Axes::Item::Kind::kKey:
          break;
      }
    }
    d.ops.push_back(MakeOp(Op::Kind::kUnclip));
    // The vertical lines' labels, in the strip above the panel, with a tick down to it.
    for (const Axes::Item& it : a.items_) {
      if (it.kind != Axes::Item::Kind::kVLine || it.label.empty()) continue;
      const double x = fr.px(it.x[0]);
      if (x < fr.x0 - 0.5 || x > fr.x1 + 0.5) continue;
      const double ty = fr.y0 - strip + small * (0.85 + 1.05 * it.row);
      path({{x, ty + 1}, {x, fr.y0}}, {"#b0b0b0", 0.4, true});
      text(x + 1.5, ty, it.label, small * 0.9, 0, false, "#444444");
    }
    // Frame, ticks, labels.
    const LineStyle frame{"#000000", 0.6, false, 1.0};
    path({{fr.x0, fr.y0}, {fr.x1, fr.y0}, {fr.x1, fr.y1}, {fr.x0, fr.y1}, {fr.x0, fr.y0}}, frame);
    for (const double t : xticks) {
      path({{fr.px(t), fr.y1}, {fr.px(t), fr.y1 + 3}}, frame);
      text(fr.px(t), fr.y1 + 3 + f, TickLabel(t, xstep), f, 1);
    }
    if (a.categories_.empty()) {
      for (const double t : yt) {
        path({{fr.x0 - 3, fr.py(t)}, {fr.x0, fr.py(t)}}, frame);
        text(fr.x0 - 5, fr.py(t) + f * 0.35, TickLabel(t, ystep2), f, 2);
      }
    } else {
      for (std::size_t i = 0; i < a.categories_.size(); ++i) {
        const double yy = fr.py(static_cast<double>(i));
        path({{fr.x0 - 3, yy}, {fr.x0, yy}}, frame);
        text(fr.x0 - 5, yy + f * 0.35, a.categories_[i], f, 2);
      }
    }
    if (!a.x_label_.empty())
      text((fr.x0 + fr.x1) / 2, fr.y1 + 3 + f * 1.2 + label_size * 1.2, a.x_label_, label_size, 1);
    if (!a.y_label_.empty())
      text(6 + label_size, (fr.y0 + fr.y1) / 2, a.y_label_, label_size, 1, true);
    // The legend.
    if (!keys.empty()) {
      const double row = small * 1.35, lh = row * keys.size() + 6;
      double lx = fr.x1 - legend_w - 4, ly = fr.y0 + 4;
      if (outside) {
        lx = fr.x1 + 8;
      } else if (a.legend_ == "upper left") {
        lx = fr.x0 + 4;
      } else if (a.legend_ == "lower right") {
        ly = fr.y1 - lh - 4;
      } else if (a.legend_ == "lower left") {
        lx = fr.x0 + 4;
        ly = fr.y1 - lh - 4;
      }
      Op box = MakeOp(Op::Kind::kRect);
      box.x0 = lx;
      box.y0 = ly;
      box.x1 = lx + legend_w;
      box.y1 = ly + lh;
      box.fill = "#ffffff";
      box.fill_opacity = 0.85;
      box.stroke = "#999999";
      box.width = 0.4;
      d.ops.push_back(box);
      for (std::size_t i = 0; i < keys.size(); ++i) {
        const Axes::Item& it = *keys[i];
        const double cy = ly + 3 + row * (i + 0.5);
        if (it.kind == Axes::Item::Kind::kRect ||
            (it.kind == Axes::Item::Kind::kKey && it.key_filled)) {
          Op sw = MakeOp(Op::Kind::kRect);
          sw.x0 = lx + 4;
          sw.x1 = lx + 16;
          sw.y0 = cy - small * 0.35;
          sw.y1 = cy + small * 0.35;
          sw.fill = it.kind == Axes::Item::Kind::kRect ? it.fill.colour : it.line.colour;
          sw.fill_opacity = it.kind == Axes::Item::Kind::kRect ? it.fill.opacity : it.line.opacity;
          sw.stroke = it.kind == Axes::Item::Kind::kRect ? it.fill.stroke : std::string();
          sw.dashed = it.fill.dashed_stroke;
          sw.width = 0.5;
          d.ops.push_back(sw);
        } else {
          path({{lx + 4, cy}, {lx + 16, cy}}, it.line);
        }
        text(lx + 20, cy + small * 0.35, it.label, small, 0);
      }
    }
    y += h;
  }
  return d;
}

// --- SVG -----------------------------------------------------------------------------

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

}  // namespace

std::string Figure::Svg() const {
  const Drawing d = Draw();
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Num(d.width) << "pt\" height=\""
    << Num(d.height) << "pt\" viewBox=\"0 0 " << Num(d.width) << " " << Num(d.height)
    << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  auto stroke = [&](const Op& op) {
    if (op.stroke.empty()) return std::string(" stroke=\"none\"");
    std::string s = " stroke=\"" + op.stroke + "\" stroke-width=\"" + Num(op.width) + "\"";
    if (op.dashed) s += " stroke-dasharray=\"3 2\"";
    if (op.stroke_opacity < 1) s += " stroke-opacity=\"" + Num(op.stroke_opacity) + "\"";
    return s;
  };
  auto fill = [&](const Op& op) {
    if (op.fill.empty()) return std::string(" fill=\"none\"");
    std::string s = " fill=\"" + op.fill + "\"";
    if (op.fill_opacity < 1) s += " fill-opacity=\"" + Num(op.fill_opacity) + "\"";
    return s;
  };
  for (const Op& op : d.ops) {
    switch (op.kind) {
      case Op::Kind::kPath:
        o << "<polyline fill=\"none\"" << stroke(op) << " stroke-linejoin=\"round\" points=\"";
        for (const auto& [x, y] : op.points) o << Num(x) << "," << Num(y) << " ";
        o << "\"/>\n";
        break;
      case Op::Kind::kRect:
        o << "<rect x=\"" << Num(op.x0) << "\" y=\"" << Num(op.y0) << "\" width=\""
          << Num(op.x1 - op.x0) << "\" height=\"" << Num(op.y1 - op.y0) << "\"" << fill(op)
          << stroke(op) << "/>\n";
        break;
      case Op::Kind::kEllipse:
        o << "<ellipse cx=\"" << Num((op.x0 + op.x1) / 2) << "\" cy=\"" << Num((op.y0 + op.y1) / 2)
          << "\" rx=\"" << Num((op.x1 - op.x0) / 2) << "\" ry=\"" << Num((op.y1 - op.y0) / 2)
          << "\"" << fill(op) << stroke(op) << "/>\n";
        break;
      case Op::Kind::kText:
        o << "<text x=\"" << Num(op.x0) << "\" y=\"" << Num(op.y0) << "\" font-size=\""
          << Num(op.size) << "\"" << (op.fill.empty() ? "" : " fill=\"" + op.fill + "\"")
          << (op.anchor == 1   ? " text-anchor=\"middle\""
              : op.anchor == 2 ? " text-anchor=\"end\""
                               : "");
        if (op.vertical)
          o << " transform=\"rotate(-90 " << Num(op.x0) << " " << Num(op.y0) << ")\"";
        o << ">" << XmlEscape(op.text) << "</text>\n";
        break;
      case Op::Kind::kClip:
        o << "<clipPath id=\"" << op.text << "\"><rect x=\"" << Num(op.x0) << "\" y=\""
          << Num(op.y0) << "\" width=\"" << Num(op.x1 - op.x0) << "\" height=\""
          << Num(op.y1 - op.y0) << "\"/></clipPath>\n<g clip-path=\"url(#" << op.text << ")\">\n";
        break;
      case Op::Kind::kUnclip:
        o << "</g>\n";
        break;
    }
  }
  o << "</svg>\n";
  return o.str();
}

// --- PDF -----------------------------------------------------------------------------

namespace {

// UTF-8 text in the standard Helvetica's WinAnsi encoding; what it lacks is spelt out.
std::string WinAnsi(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::uint32_t cp = c;
    std::size_t n = 1;
    if (c >= 0xF0 && i + 3 < text.size() + 1) {
      cp = ((c & 0x07u) << 18) | ((text[i + 1] & 0x3Fu) << 12) | ((text[i + 2] & 0x3Fu) << 6) |
           (text[i + 3] & 0x3Fu);
      n = 4;
    } else if (c >= 0xE0) {
      cp = ((c & 0x0Fu) << 12) | ((text[i + 1] & 0x3Fu) << 6) | (text[i + 2] & 0x3Fu);
      n = 3;
    } else if (c >= 0xC0) {
      cp = ((c & 0x1Fu) << 6) | (text[i + 1] & 0x3Fu);
      n = 2;
    }
    i += std::min(n, text.size() - i);
    if (cp < 0x80 || (cp >= 0xA0 && cp <= 0xFF)) {
      out += static_cast<char>(cp);
      continue;
    }
    static const std::map<std::uint32_t, std::string> kSpelt = {
        {0x2013, "\x96"},   {0x2014, "\x97"},  {0x2018, "\x91"}, {0x2019, "\x92"},
        {0x201C, "\x93"},   {0x201D, "\x94"},  {0x2022, "\x95"}, {0x2026, "\x85"},
        {0x2212, "-"},      {0x03B7, "eta"},   {0x03B5, "eps"},  {0x03C3, "sigma"},
        {0x03C4, "tau"},    {0x03B1, "alpha"}, {0x03B2, "beta"}, {0x03B3, "gamma"},
        {0x03BB, "lambda"}, {0x03C9, "omega"}, {0x03C6, "phi"},  {0x03C8, "psi"},
        {0x0394, "Delta"},  {0x221A, "sqrt"},  {0x2264, "<="},   {0x2265, ">="},
        {0x2016, "||"},     {0x2192, "->"},    {0x2248, "~"},    {0x2217, "*"},
    };
    const auto it = kSpelt.find(cp);
    out += it == kSpelt.end() ? "?" : it->second;
  }
  return out;
}

std::string PdfString(std::string_view bytes) {
  std::string out = "(";
  char buf[8];
  for (const char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '(' || ch == ')' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c >= 0x80) {
      std::snprintf(buf, sizeof buf, "\\%03o", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + ")";
}

std::string Rgb(const std::string& hex) {
  unsigned r = 0, g = 0, b = 0;
  if (hex.size() == 7 && hex[0] == '#') std::sscanf(hex.c_str() + 1, "%02x%02x%02x", &r, &g, &b);
  return Num(r / 255.0) + " " + Num(g / 255.0) + " " + Num(b / 255.0);
}

}  // namespace

std::string Figure::Pdf() const {
  const Drawing d = Draw();
  const double H = d.height;
  std::ostringstream c;
  std::map<std::string, std::string> states;  // "stroke,fill" opacity -> name
  auto gs = [&](double stroke, double fill) {
    const std::string key = Num(stroke) + " " + Num(fill);
    auto [it, fresh] = states.emplace(key, "G" + std::to_string(states.size()));
    (void)fresh;
    return "/" + it->second + " gs\n";
  };
  auto style = [&](const Op& op) {
    std::string s;
    if (!op.stroke.empty())
      s += Rgb(op.stroke) + " RG " + Num(op.width) + " w " +
           (op.dashed ? "[3 2] 0 d\n" : "[] 0 d\n");
    if (!op.fill.empty()) s += Rgb(op.fill) + " rg\n";
    s += gs(op.stroke_opacity, op.fill_opacity);
    return s;
  };
  auto paint = [](const Op& op) {
    return !op.stroke.empty() && !op.fill.empty() ? "B\n" : !op.fill.empty() ? "f\n" : "S\n";
  };
  c << "1 J 1 j\n";
  for (const Op& op : d.ops) {
    switch (op.kind) {
      case Op::Kind::kPath: {
        if (op.points.empty()) break;
        c << style(op);
        bool first = true;
        for (const auto& [x, y] : op.points) {
          c << Num(x) << " " << Num(H - y) << (first ? " m\n" : " l\n");
          first = false;
        }
        c << "S\n";
        break;
      }
      case Op::Kind::kRect:
        c << style(op) << Num(op.x0) << " " << Num(H - op.y1) << " " << Num(op.x1 - op.x0) << " "
          << Num(op.y1 - op.y0) << " re " << paint(op);
        break;
      case Op::Kind::kEllipse: {
        const double cx = (op.x0 + op.x1) / 2, cy = H - (op.y0 + op.y1) / 2;
        const double rx = (op.x1 - op.x0) / 2, ry = (op.y1 - op.y0) / 2, k = 0.5523;
        c << style(op) << Num(cx + rx) << " " << Num(cy) << " m\n"
          << Num(cx + rx) << " " << Num(cy + k * ry) << " " << Num(cx + k * rx) << " "
          << Num(cy + ry) << " " << Num(cx) << " " << Num(cy + ry) << " c\n"
          << Num(cx - k * rx) << " " << Num(cy + ry) << " " << Num(cx - rx) << " "
          << Num(cy + k * ry) << " " << Num(cx - rx) << " " << Num(cy) << " c\n"
          << Num(cx - rx) << " " << Num(cy - k * ry) << " " << Num(cx - k * rx) << " "
          << Num(cy - ry) << " " << Num(cx) << " " << Num(cy - ry) << " c\n"
          << Num(cx + k * rx) << " " << Num(cy - ry) << " " << Num(cx + rx) << " "
          << Num(cy - k * ry) << " " << Num(cx + rx) << " " << Num(cy) << " c\n"
          << paint(op);
        break;
      }
      case Op::Kind::kText: {
        const std::string bytes = WinAnsi(op.text);
        const double w = TextWidth(op.text, op.size);
        const double shift = op.anchor == 1 ? w / 2 : op.anchor == 2 ? w : 0;
        c << Rgb(op.fill.empty() ? "#000000" : op.fill) << " rg " << gs(1, 1) << "BT /F1 "
          << Num(op.size) << " Tf ";
        if (op.vertical) {
          c << "0 1 -1 0 " << Num(op.x0) << " " << Num(H - op.y0 - shift) << " Tm ";
        } else {
          c << "1 0 0 1 " << Num(op.x0 - shift) << " " << Num(H - op.y0) << " Tm ";
        }
        c << PdfString(bytes) << " Tj ET\n";
        break;
      }
      case Op::Kind::kClip:
        c << "q " << Num(op.x0) << " " << Num(H - op.y1) << " " << Num(op.x1 - op.x0) << " "
          << Num(op.y1 - op.y0) << " re W n\n";
        break;
      case Op::Kind::kUnclip:
        c << "Q\n";
        break;
    }
  }
  const std::string content = c.str();
  std::string states_dict;
  for (const auto& [key, name] : states) {
    const std::size_t space = key.find(' ');
    states_dict += "/" + name + " << /Type /ExtGState /CA " + key.substr(0, space) + " /ca " +
                   key.substr(space + 1) + " >> ";
  }
  std::vector<std::string> objects = {
      "<< /Type /Catalog /Pages 2 0 R >>",
      "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
      "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + Num(d.width) + " " + Num(d.height) +
          "] /Resources << /Font << /F1 5 0 R >> /ExtGState << " + states_dict +
          ">> >> /Contents 4 0 R >>",
      "<< /Length " + std::to_string(content.size()) + " >>\nstream\n" + content + "endstream",
      "<< /Type /Font /Subtype /Type1 /BaseFont /Helvetica /Encoding /WinAnsiEncoding >>",
      "<< /Producer (rtlplan) >>",
  };
  std::string pdf = "%PDF-1.4\n%\xE2\xE3\xCF\xD3\n";
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    offsets.push_back(pdf.size());
    pdf += std::to_string(i + 1) + " 0 obj\n" + objects[i] + "\nendobj\n";
  }
  const std::size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(objects.size() + 1) + "\n0000000000 65535 f \n";
  char buf[32];
  for (const std::size_t off : offsets) {
    std::snprintf(buf, sizeof buf, "%010zu 00000 n \n", off);
    pdf += buf;
  }
  pdf += "trailer\n<< /Size " + std::to_string(objects.size() + 1) +
         " /Root 1 0 R /Info 6 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

std::string Figure::Render(std::string_view format) const {
  return format == "pdf" ? Pdf() : Svg();
}

void WriteFigure(const Figure& figure, const std::string& path, bool pdf) {
  std::string error;
  if (!WriteFileChecked(path + ".svg", figure.Svg(), error)) throw std::runtime_error(error);
  if (pdf && !WriteFileChecked(path + ".pdf", figure.Pdf(), error)) throw std::runtime_error(error);
}

}  // namespace rtlplan::plot
