#include "rtlplan/runtime/report.h"

#include "rtlplan/core/file.h"

#include <cstdio>
#include <optional>

#include "rtlplan/plot/figure.h"
#include "rtlplan/runtime/events.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace rtlplan::runtime {

namespace {

namespace fs = std::filesystem;

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                          "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

std::string Colour(int behaviour) { return behaviour < 0 ? "#bbbbbb" : kPalette[behaviour % 10]; }

std::string BehaviourName(const RunResult& r, int b) {
  return b < 0 ? std::string("hold") : r.behaviours[static_cast<std::size_t>(b)];
}

// --- The report's figures (one plotting path: rtlplan/plot/figure.h) ----------------

// A figure of `panels` stacked panels, `options.width_in` wide.
plot::Figure MakeFigure(const ReportOptions& o, double aspect) {
  plot::Size size;
  size.width = std::clamp(o.width_in, 2.0, 20.0) * 72.0;
  size.height = size.width * aspect;
  size.font = size.width <= 4.5 * 72 ? 7.5 : 9.0;
  return plot::Figure(size);
}

std::vector<double> Times(const RunResult& r) {
  std::vector<double> t;
  t.reserve(r.log.size());
  for (const LogRecord& rec : r.log) t.push_back(rec.t);
  return t;
}

std::vector<double> Column(const RunResult& r, const std::function<double(const LogRecord&)>& f) {
  std::vector<double> v;
  v.reserve(r.log.size());
  for (const LogRecord& rec : r.log) v.push_back(f(rec));
  return v;
}

// The events as light vertical lines (labelled on the timeline only).
void EventLines(plot::Axes& a, const RunResult& r, bool labelled) {
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const sim::WorldEvent& e = r.events[i];
    a.VLine(e.t, {"#b0b0b0", 0.5, true}, labelled ? EventText(e) : std::string(),
            static_cast<int>(i % 4));
  }
}

plot::Axes& TimeAxes(plot::Figure& fig, const RunResult& r, const std::string& y_label,
                     double weight = 1.0) {
  plot::Axes& a = fig.AddAxes(weight);
  a.SetLabels("time (s)", y_label);
  a.SetXRange(0, std::max(1e-3, r.duration));
  EventLines(a, r, false);
  return a;
}

plot::Figure BarriersFigure(const RunResult& r, const ReportOptions& o) {
  plot::Figure fig = MakeFigure(o, 0.55);
  fig.SetTitle("Safety and STL barriers");
  const std::vector<double> t = Times(r);
  plot::Axes& b = TimeAxes(fig, r, "B(x) (m)");
  b.Line(t, Column(r, [](const LogRecord& x) { return std::min(x.barrier, 1.0); }),
         {"#2ca02c", 1.0}, "safety B(x), the smallest (shown up to 1 m)");
  b.HLine(0, {"#d62728", 0.6, true}, "B = 0: the safe set's edge");
  plot::Axes& stl = TimeAxes(fig, r, "B(x, t) (m²)");
  // The STL barrier exists only while a reach runs: 0 in the log elsewhere, drawn as a gap.
  stl.Line(t,
           Column(r, [](const LogRecord& x) { return x.stl_barrier != 0 ? x.stl_barrier : NAN; }),
           {"#d62728", 1.0}, "STL barrier B(x, t) of the running reach");
  stl.HLine(0, {"#777777", 0.6, true});
  fig.SetCaption(
      "Both must stay at or above 0. The STL barrier is drawn only while a reach "
      "behaviour runs; dashed lines mark the world's events.");
  return fig;
}

plot::Figure TrackingFigure(const RunResult& r, const ReportOptions& o) {
  plot::Figure fig = MakeFigure(o, 0.55);
  fig.SetTitle("Tracking the nominal motion");
  const std::vector<double> t = Times(r);
  plot::Axes& e = TimeAxes(fig, r, "|e| = √V (m)");
  e.Line(t, Column(r, [](const LogRecord& x) { return std::sqrt(std::max(0.0, x.lyapunov)); }),
         {"#1f77b4", 1.0}, "tracking error √V");
  plot::Axes& eta = TimeAxes(fig, r, "η (m²/s)");
  eta.Line(t, Column(r, [](const LogRecord& x) { return x.eta; }), {"#ff7f0e", 1.0},
           "CLF relaxation η");
  fig.SetCaption(
      "V is the CLF of the motion planner's QP; η > 0 where a barrier, a pressed "
      "surface or the speed limit kept the tool off its nominal flow.");
  return fig;
}

plot::Figure ForceFigure(const RunResult& r, const ReportOptions& o) {
  plot::Figure fig = MakeFigure(o, 0.36);
  fig.SetTitle("Contact force");
  plot::Axes& f = TimeAxes(fig, r, "|F| (N)");
  f.Line(Times(r), Column(r, [](const LogRecord& x) { return x.contact_force; }), {"#8c564b", 1.0},
         "force the pad presses with");
  return fig;
}

plot::Figure TimelineFigure(const RunResult& r, const ReportOptions& o) {
  std::vector<std::string> rows = r.behaviours;
  rows.push_back("hold");
  plot::Figure fig = MakeFigure(o, std::clamp(0.2 + 0.05 * rows.size(), 0.35, 1.3));
  fig.SetTitle("Behaviours and events");
  plot::Axes& a = fig.AddAxes();
  a.SetLabels("time (s)", "");
  a.SetXRange(0, std::max(1e-3, r.duration));
  a.SetYCategories(rows);
  for (std::size_t i = 0; i < r.switches.size(); ++i) {
    const double t0 = r.switches[i].first;
    const double t1 = i + 1 < r.switches.size() ? r.switches[i + 1].first : r.duration;
    const int b = r.switches[i].second;
    const double row = b < 0 ? static_cast<double>(r.behaviours.size()) : b;
    a.Rect(t0, row - 0.38, t1, row + 0.38, {Colour(b)});
  }
  EventLines(a, r, true);
  fig.SetCaption(
      "Each row a behaviour of the spec (hold: the planner's fallback); the bars "
      "when it ran; dashed lines the world's events, as applied.");
  return fig;
}

// A body's footprint seen from above: a box or patch as its rectangle, a cylinder or
// capsule as the rectangle of its projection, a sphere as its disc; planes are left out.
struct Footprint {
  bool disc = false;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // rectangle, or the disc's bounding box
};
std::optional<Footprint> FootprintOf(const sim::Shape& s) {
  Footprint f;
  switch (s.kind) {
    case sim::Shape::Kind::kBox:
    case sim::Shape::Kind::kPatch:
      f.x0 = s.center.x() - s.half.x();
      f.x1 = s.center.x() + s.half.x();
      f.y0 = s.center.y() - s.half.y();
      f.y1 = s.center.y() + s.half.y();
      return f;
    case sim::Shape::Kind::kSphere:
      f.disc = true;
      f.x0 = s.center.x() - s.radius;
      f.x1 = s.center.x() + s.radius;
      f.y0 = s.center.y() - s.radius;
      f.y1 = s.center.y() + s.radius;
      return f;
    case sim::Shape::Kind::kCylinder:
    case sim::Shape::Kind::kCapsule: {
      const Vec3 a = s.center - s.half_length * s.axis, b = s.center + s.half_length * s.axis;
      f.x0 = std::min(a.x(), b.x()) - s.radius;
      f.x1 = std::max(a.x(), b.x()) + s.radius;
      f.y0 = std::min(a.y(), b.y()) - s.radius;
      f.y1 = std::max(a.y(), b.y()) + s.radius;
      return f;
    }
    case sim::Shape::Kind::kPlane:
      return std::nullopt;
  }
  return std::nullopt;
}

std::string Hex(const std::array<float, 4>& c) {
  char b[32];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(c[0] * 255),
                static_cast<int>(c[1] * 255), static_cast<int>(c[2] * 255));
  return b;
}

void Footprints(plot::Axes& a, const std::vector<sim::Body>& bodies, const std::string& colour,
                double opacity, const std::string& label, bool& labelled) {
  for (const sim::Body& b : bodies) {
    const auto f = FootprintOf(b.shape);
    if (!f) continue;
    a.Rect(f->x0, f->y0, f->x1, f->y1,
           {colour.empty() ? Hex(b.rgba) : colour, opacity, "#777777", 0.4},
           labelled ? std::string() : label, f->disc);
    labelled = true;
    if (b.obstacle && *b.obstacle > 0) {
      const double m = *b.obstacle;
      a.Rect(f->x0 - m, f->y0 - m, f->x1 + m, f->y1 + m, {"#ffffff", 0.0, "#d62728", 0.5, true}, {},
             f->disc);
    }
  }
}

plot::Figure PathFigure(const RunResult& r, const ReportOptions& o) {
  plot::Figure fig = MakeFigure(o, 0.75);
  fig.SetTitle("The tool's path, seen from above (true scale)");
  plot::Axes& a = fig.AddAxes();
  a.SetLabels("x (m)", "y (m)");
  a.SetEqualAspect();
  a.SetLegend("outside");
  bool scene_labelled = false, obstacle_key = false;
  std::vector<sim::Body> plain, obstacles;
  for (const sim::Body& b : r.scene.bodies) {
    (b.obstacle && *b.obstacle > 0 ? obstacles : plain).push_back(b);
    obstacle_key = obstacle_key || (b.obstacle && *b.obstacle > 0);
  }
  Footprints(a, plain, "", 0.45, "the scene's bodies", scene_labelled);
  bool obstacle_labelled = false;
  Footprints(a, obstacles, "", 0.45, "obstacles (dashed: their margin)", obstacle_labelled);
  for (const sim::Person& p : r.scene.people) {
    bool labelled = false;
    Footprints(a, p.bodies, "#e377c2", 0.35, "person '" + p.name + "'", labelled);
  }
  bool stain_labelled = false;
  for (const sim::WorldEvent& e : r.events) {
    if (e.kind != sim::WorldEvent::Kind::kStain) continue;
    a.Rect(e.position.x() - e.radius, e.position.y() - e.radius, e.position.x() + e.radius,
           e.position.y() + e.radius, {"#c9a06b", 0.6}, stain_labelled ? "" : "stains", true);
    stain_labelled = true;
  }
  // The path, one line per stretch of one behaviour; thick while in contact.
  std::vector<bool> seen(r.behaviours.size() + 1, false);
  std::size_t i = 0;
  while (i < r.log.size()) {
    const int b = r.log[i].behaviour;
    const bool contact = r.log[i].contact_force > 1.0;
    std::vector<double> xs, ys;
    std::size_t j = i;
    for (; j < r.log.size() && r.log[j].behaviour == b && (r.log[j].contact_force > 1.0) == contact;
         ++j) {
      xs.push_back(r.log[j].x.x());
      ys.push_back(r.log[j].x.y());
    }
    if (j < r.log.size()) {  // join to the next stretch
      xs.push_back(r.log[j].x.x());
      ys.push_back(r.log[j].x.y());
    }
    const std::size_t row = b < 0 ? r.behaviours.size() : static_cast<std::size_t>(b);
    const bool first = row < seen.size() && !seen[row];
    if (row < seen.size()) seen[row] = true;
    a.Line(xs, ys, {Colour(b), contact ? 1.8 : 0.7}, first ? BehaviourName(r, b) : std::string());
    i = j;
  }
  a.LegendEntry("thick: the pad in contact", {"#555555", 1.8});
  a.LegendEntry("dashed: an obstacle's margin", {"#d62728", 0.5, true});
  if (!r.log.empty()) {
    a.Text(r.log.front().x.x(), r.log.front().x.y(), "start");
    a.Text(r.log.back().x.x(), r.log.back().x.y(), "end");
  }
  fig.SetCaption(
      "x forward from the robot's base, y to its left (z up, out of the page); "
      "colours as in the timeline.");
  return fig;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::string error;
  if (!WriteFileChecked(path.string(), text, error)) throw std::runtime_error(error);
}

// A CSV field (RFC 4180): quoted, with its quotes doubled, when it holds a comma, a quote
// or a line break (a behaviour's name may).
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

void WriteLog(const RunResult& r, const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  std::ofstream out(path, std::ios::trunc);
  out.precision(6);
  {
    out << "t,q1,q2,q3,q4,q5,q6,q7,x,y,z,xd_ref,yd_ref,zd_ref,behaviour,state,state_set,sigma_u,"
           "barrier,"
           "stl_barrier,lyapunov,eta,contact_force,plan_status,qp_status,blending,x_star,y_star,"
           "z_star,orientation_error\n";
    for (const LogRecord& rec : r.log) {
      out << rec.t;
      for (int i = 0; i < 7; ++i) out << "," << rec.q[i];
      out << "," << rec.x.x() << "," << rec.x.y() << "," << rec.x.z() << "," << rec.x_ref_dot.x()
          << "," << rec.x_ref_dot.y() << "," << rec.x_ref_dot.z() << ","
          << CsvField(BehaviourName(r, rec.behaviour)) << "," << rec.state << "," << rec.state_set
          << "," << rec.sigma_u << "," << (std::isfinite(rec.barrier) ? rec.barrier : 1e9) << ","
          << rec.stl_barrier << "," << rec.lyapunov << "," << rec.eta << "," << rec.contact_force
          << "," << int{rec.plan_status} << "," << int{rec.qp_status} << "," << int{rec.blending}
          << "," << rec.target.x() << "," << rec.target.y() << "," << rec.target.z() << ","
          << rec.orientation_error << "\n";
    }
  }
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

// The controller's time per tick in one line: the distribution, the longest tick and
// why, the first tick, the ticks over the period.
std::string TimingLine(const LoopTiming& t) {
  std::string s = Fixed(t.p50_us, 2) + " µs median, " + Fixed(t.p99_us, 2) + " µs p99, " +
                  t.Explain() + "; first tick " + Fixed(t.first_us, 1) + " µs; " +
                  std::to_string(t.over_period) + " over the 1 ms period";
  if (t.over_period > 0) {
    s += " (a real-time loop would have missed " + std::to_string(t.over_period) +
         (t.over_period == 1 ? " deadline" : " deadlines") + ")";
  }
  return s;
}

// What the reader must know before the verdicts: a run cut short, events that changed
// nothing (two-space indented lines; empty when neither).
std::string RunNotes(const RunResult& r) {
  std::string s;
  if (r.scheduled_duration > r.duration + 1e-9) {
    s += "  cut short: " + Fixed(r.duration, 1) + " s of the scenario's " +
         Fixed(r.scheduled_duration, 1) + " s";
    if (r.events_not_reached > 0)
      s += "; its " + std::to_string(r.events_not_reached) +
           (r.events_not_reached == 1 ? " event" : " events") +
           " after that did not happen and are not judged";
    s += "\n";
  }
  for (std::size_t i = 0; i < r.events.size() && i < r.event_effect.size(); ++i) {
    if (r.event_effect[i] == nullptr) continue;
    s += "  no effect: " + EventText(r.events[i]) + " at t = " + Fixed(r.events[i].t, 2) + " s (" +
         r.event_effect[i] + ")\n";
  }
  return s;
}

std::string Summary(const RunResult& r) {
  std::ostringstream s;
  const double rtf = r.wall_seconds > 0 ? r.duration / r.wall_seconds : 0;
  s << (r.scenario_name.empty() ? r.world_name : r.scenario_name) << ": " << Fixed(r.duration, 1)
    << " s on the " << r.plant << " plant in " << Fixed(r.wall_seconds, 2) << " s ("
    << Fixed(rtf, 0) << "x real time)\n";
  s << RunNotes(r);
  bool all = true;
  for (const Verdict& v : r.Verdicts()) {
    s << "  " << (v.holds ? "ok    " : "FAILS ") << v.name << ": " << v.detail << "\n";
    all = all && v.holds;
  }
  s << "  controller per 1 ms tick: " << TimingLine(r.timing) << "\n";
  s << (all ? "every verdict holds\n" : "some verdicts FAIL\n");
  return s.str();
}

void MakeOutputFolder(const std::string& dir) {
  std::error_code ec;
  if (dir.empty()) throw std::runtime_error("cannot make the folder '': an empty path");
  if (!fs::create_directories(dir, ec) && !fs::is_directory(dir)) {
    throw std::runtime_error("cannot make the folder " + dir + ": " +
                             (ec ? ec.message() : std::string("it is not a folder")));
  }
}

std::string WriteReport(const RunResult& r, const std::string& dir, const ReportOptions& o) {
  MakeOutputFolder(dir);
  const fs::path d(dir);
  plot::WriteFigure(PathFigure(r, o), (d / "path").string(), o.pdf);
  plot::WriteFigure(TimelineFigure(r, o), (d / "timeline").string(), o.pdf);
  plot::WriteFigure(BarriersFigure(r, o), (d / "barriers").string(), o.pdf);
  plot::WriteFigure(TrackingFigure(r, o), (d / "lyapunov").string(), o.pdf);
  plot::WriteFigure(ForceFigure(r, o), (d / "force").string(), o.pdf);
  std::ostringstream md;
  md << "# Run report: " << (r.scenario_name.empty() ? r.world_name : r.scenario_name) << "\n\n";
  md << "Scene `" << r.world_name << "`, plant `" << r.plant << "`, " << Fixed(r.duration, 1)
     << " s simulated in " << Fixed(r.wall_seconds, 2) << " s of wall time ("
     << Fixed(r.wall_seconds > 0 ? r.duration / r.wall_seconds : 0, 0) << "× real time).\n\n";
  md << "## Verdicts\n\n| check | holds | figures |\n|---|---|---|\n";
  for (const Verdict& v : r.Verdicts()) {
    md << "| " << v.name << " | " << (v.holds ? "**yes**" : "**no**") << " | " << v.detail
       << " |\n";
  }
  md << "| controller time per 1 ms tick (planner + motion + output stage) | | "
     << TimingLine(r.timing) << " |\n";
  md << "| time in contact | | " << Fixed(r.world.contact_time, 1) << " s |\n\n";
  md << "## Reach tasks (STL)\n\n| behaviour | target | start (s) | deadline t* (s) | reached at "
        "(s) | margin (s) "
        "| closest (m) |\n|---|---|---|---|---|---|---|\n";
  for (const auto& e : r.reaches) {
    md << "| " << BehaviourName(r, e.behaviour) << " | " << e.target << " | " << Fixed(e.start, 2)
       << " | " << Fixed(e.deadline, 2) << " | "
       << (e.interrupted  ? std::string("ended by a switch (not judged)")
           : e.unfinished ? std::string("unfinished at the end (not judged)")
           : e.met()      ? Fixed(e.reached_at, 2) +
                           (e.repeats > 0
                                ? " (chosen again " + std::to_string(e.repeats) + "x while there)"
                                : std::string())
           : e.reached_at >= 0 ? Fixed(e.reached_at, 2) + " — missed"
                               : std::string("missed"))
       << " | " << (e.reached_at >= 0 ? Fixed(e.start + e.deadline - e.reached_at, 2) : "—")
       << " | " << (e.min_distance < 1e299 ? Fixed(e.min_distance, 3) : "—")
       << (e.angle_tolerance > 0 && e.min_angle < 1e299
               ? ", " + Fixed(e.min_angle, 3) + " rad (θ_ε " + Fixed(e.angle_tolerance, 3) + ")"
               : std::string())
       << " |\n";
  }
  md << "\n## Behaviours over time\n\n![timeline](timeline.svg)\n\n";
  md << "| t (s) | behaviour |\n|---|---|\n";
  for (const auto& [t, b] : r.switches)
    md << "| " << Fixed(t, 3) << " | " << BehaviourName(r, b) << " |\n";
  md << "\n## Events\n\n";
  if (r.scheduled_duration > r.duration + 1e-9 && r.events_not_reached > 0)
    md << "The run was cut short at " << Fixed(r.duration, 1) << " s: the scenario's "
       << r.events_not_reached << " later events did not happen and are not listed.\n\n";
  md << "| t (s) | event | effect |\n|---|---|---|\n";
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const char* why = i < r.event_effect.size() ? r.event_effect[i] : nullptr;
    md << "| " << Fixed(r.events[i].t, 2) << " | " << EventText(r.events[i]) << " | "
       << (why == nullptr ? std::string("applied") : std::string("none: ") + why) << " |\n";
  }
  if (!r.pushes.empty()) {
    md << "\n## Pushes\n\n| start (s) | force (N) | back within 1 cm at (s) |\n|---|---|---|\n";
    for (const auto& p : r.pushes)
      md << "| " << Fixed(p.start, 2) << " | " << Fixed(p.force, 1) << " | "
         << (p.recovered_at >= 0 ? Fixed(p.recovered_at, 2)
             : p.judged          ? std::string("—")
                                 : std::string("not judged (no nominal motion after it)"))
         << " |\n";
  }
  const LoopTiming& lt = r.timing;
  md << "\n## Loop timing\n\nThe controller's time per 1 ms tick (the task planner, the motion "
        "step, the output stage): "
     << TimingLine(lt) << ". Ticks over " << Fixed(kSlowTickUs, 0) << " µs: " << lt.slow << " ("
     << lt.slow_preempted << " preempted by the OS, " << lt.slow_page_faults
     << " with page faults); the loop's thread was switched out " << lt.involuntary_switches
     << " times against its will and took " << lt.page_faults
     << " page faults during the run. A tick the OS preempted measures the machine, not the "
        "controller.\n\n";
  if (!lt.longest.empty()) {
    md << "| t (s) | µs | cause |\n|---|---|---|\n";
    for (const LoopTiming::Tick& k : lt.longest)
      md << "| " << Fixed(k.t, 3) << " | " << Fixed(k.us, 1) << " | " << TickCauseName(k.cause)
         << " |\n";
  }
  md << "\n## Plots\n\n![tool "
        "path](path.svg)\n\n![barriers](barriers.svg)\n\n![tracking](lyapunov.svg)\n\n"
        "![contact force](force.svg)\n";
  WriteFile(d / "report.md", md.str());
  return (d / "report.md").string();
}

}  // namespace rtlplan::runtime
