#include "rtlplan/runtime/report.h"

#include "rtlplan/core/file.h"

#include <cstdio>
#include <optional>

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

// A small SVG line plot over time.
struct Series {
  std::string label, colour;
  std::function<double(const LogRecord&)> value;
};

std::string TimePlot(const RunResult& r, const std::string& title, const std::string& unit,
                     const std::vector<Series>& series, bool symmetric_zero = false) {
  const double w = 760, h = 220, left = 60, right = 10, top = 24, bottom = 30;
  double lo = 1e300, hi = -1e300;
  for (const auto& s : series) {
    for (const LogRecord& rec : r.log) {
      const double v = s.value(rec);
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(hi > lo)) {
    lo = std::isfinite(lo) && lo < 1e299 ? lo - 1 : 0;
    hi = lo + 2;
  }
  if (symmetric_zero) lo = std::min(lo, 0.0);
  const double span = hi - lo;
  lo -= 0.05 * span;
  hi += 0.05 * span;
  const double t1 = std::max(1e-9, r.duration);
  auto px = [&](double t) { return left + (w - left - right) * t / t1; };
  auto py = [&](double v) { return top + (h - top - bottom) * (1 - (v - lo) / (hi - lo)); };
  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << left << "\" y=\"16\" font-family=\"sans-serif\" font-size=\"13\">" << title
      << " (" << unit << ")</text>\n";
  // Axes, zero line, ticks.
  svg << "<line x1=\"" << left << "\" y1=\"" << h - bottom << "\" x2=\"" << w - right << "\" y2=\""
      << h - bottom << "\" stroke=\"#666\"/>\n";
  if (lo < 0 && hi > 0)
    svg << "<line x1=\"" << left << "\" y1=\"" << py(0) << "\" x2=\"" << w - right << "\" y2=\""
        << py(0) << "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n";
  for (int i = 0; i <= 6; ++i) {
    const double t = t1 * i / 6;
    svg << "<text x=\"" << px(t) << "\" y=\"" << h - 12
        << "\" font-family=\"sans-serif\" font-size=\"10\" "
        << "text-anchor=\"middle\">" << std::setprecision(0) << t << " s</text>\n"
        << std::setprecision(1);
  }
  svg << std::setprecision(3);
  svg << "<text x=\"4\" y=\"" << py(hi) + 10 << "\" font-family=\"sans-serif\" font-size=\"10\">"
      << hi << "</text>\n";
  svg << "<text x=\"4\" y=\"" << py(lo) << "\" font-family=\"sans-serif\" font-size=\"10\">" << lo
      << "</text>\n";
  svg << std::setprecision(1);
  // Events as faint vertical lines.
  for (const auto& e : r.events)
    svg << "<line x1=\"" << px(e.t) << "\" y1=\"" << top << "\" x2=\"" << px(e.t) << "\" y2=\""
        << h - bottom << "\" stroke=\"#ddd\"/>\n";
  int legend = 0;
  for (const auto& s : series) {
    svg << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.2\" points=\"";
    for (const LogRecord& rec : r.log) {
      const double v = s.value(rec);
      if (std::isfinite(v)) svg << px(rec.t) << "," << py(std::clamp(v, lo, hi)) << " ";
    }
    svg << "\"/>\n";
    svg << "<text x=\"" << w - right - 150 << "\" y=\"" << top + 12 + 13 * legend++ << "\" fill=\""
        << s.colour << "\" font-family=\"sans-serif\" font-size=\"11\">" << s.label << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string TimelinePlot(const RunResult& r) {
  const double w = 760, left = 90, right = 10, row = 16, top = 10;
  const double h = top + row * (r.behaviours.size() + 1) + 60;
  const double t1 = std::max(1e-9, r.duration);
  auto px = [&](double t) { return left + (w - left - right) * t / t1; };
  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const std::size_t rows = r.behaviours.size() + 1;  // + hold
  for (std::size_t b = 0; b < rows; ++b) {
    const int beh = b < r.behaviours.size() ? static_cast<int>(b) : -1;
    svg << "<text x=\"4\" y=\"" << top + row * b + 12
        << "\" font-family=\"sans-serif\" font-size=\"11\">" << BehaviourName(r, beh)
        << "</text>\n";
  }
  for (std::size_t i = 0; i < r.switches.size(); ++i) {
    const double t0 = r.switches[i].first;
    const double tend = i + 1 < r.switches.size() ? r.switches[i + 1].first : r.duration;
    const int beh = r.switches[i].second;
    const std::size_t rowi = beh < 0 ? r.behaviours.size() : static_cast<std::size_t>(beh);
    svg << "<rect x=\"" << px(t0) << "\" y=\"" << top + row * rowi + 2 << "\" width=\""
        << std::max(0.5, px(tend) - px(t0)) << "\" height=\"" << row - 4 << "\" fill=\""
        << Colour(beh) << "\"/>\n";
  }
  const double ey = top + row * rows + 6;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const auto& e = r.events[i];
    svg << "<line x1=\"" << px(e.t) << "\" y1=\"" << top << "\" x2=\"" << px(e.t) << "\" y2=\""
        << ey << "\" stroke=\"#444\" stroke-dasharray=\"2 2\"/>\n"
        << "<text x=\"" << px(e.t) + 2 << "\" y=\"" << ey + 10 + 11 * (i % 4)
        << "\" font-family=\"sans-serif\" "
        << "font-size=\"9\">" << EventText(e) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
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

std::string PathPlot(const RunResult& r) {
  // Top view (x, y): the scene's bodies, the stains, and the tool path coloured by
  // behaviour, thicker in contact.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const LogRecord& rec : r.log) {
    xmin = std::min(xmin, rec.x.x());
    xmax = std::max(xmax, rec.x.x());
    ymin = std::min(ymin, rec.x.y());
    ymax = std::max(ymax, rec.x.y());
  }
  std::vector<std::pair<const sim::Body*, Footprint>> bodies;
  for (const sim::Body& b : r.scene.bodies) {
    if (const auto f = FootprintOf(b.shape)) {
      bodies.emplace_back(&b, *f);
      xmin = std::min(xmin, f->x0);
      xmax = std::max(xmax, f->x1);
      ymin = std::min(ymin, f->y0);
      ymax = std::max(ymax, f->y1);
    }
  }
  if (!(xmax > xmin) || !(ymax > ymin)) {
    xmin = 0, xmax = 1, ymin = -0.5, ymax = 0.5;
  }
  const double m = 0.03;
  xmin -= m;
  xmax += m;
  ymin -= m;
  ymax += m;
  const double w = 700, h = std::clamp(700 * (xmax - xmin) / (ymax - ymin), 200.0, 700.0);
  // y runs left-right in the picture, x upwards (the robot at the bottom).
  auto px = [&](double x, double y) {
    return std::pair<double, double>{(y - ymin) / (ymax - ymin) * w,
                                     h - (x - xmin) / (xmax - xmin) * h};
  };
  auto colour = [](const std::array<float, 4>& c) {
    char b[32];
    std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(c[0] * 255),
                  static_cast<int>(c[1] * 255), static_cast<int>(c[2] * 255));
    return std::string(b);
  };
  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h + 20
      << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const auto& [body, f] : bodies) {
    const auto [x0, y0] = px(f.x1, f.y0);
    const auto [x1, y1] = px(f.x0, f.y1);
    if (f.disc) {
      svg << "<ellipse cx=\"" << (x0 + x1) / 2 << "\" cy=\"" << (y0 + y1) / 2 << "\" rx=\""
          << (x1 - x0) / 2 << "\" ry=\"" << (y1 - y0) / 2 << "\" fill=\"" << colour(body->rgba)
          << "\" fill-opacity=\"0.5\" stroke=\"#999\"/>\n";
    } else {
      svg << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << x1 - x0 << "\" height=\""
          << y1 - y0 << "\" fill=\"" << colour(body->rgba)
          << "\" fill-opacity=\"0.5\" stroke=\"#999\"/>\n";
    }
  }
  for (const auto& e : r.events) {
    if (e.kind != sim::WorldEvent::Kind::kStain) continue;
    const auto [cx, cy] = px(e.position.x(), e.position.y());
    svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << e.radius / (ymax - ymin) * w
        << "\" fill=\"#c9a06b\" fill-opacity=\"0.5\"/>\n";
  }
  for (std::size_t i = 1; i < r.log.size(); ++i) {
    const LogRecord& a = r.log[i - 1];
    const LogRecord& b = r.log[i];
    const auto [x0, y0] = px(a.x.x(), a.x.y());
    const auto [x1, y1] = px(b.x.x(), b.x.y());
    svg << "<line x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x1 << "\" y2=\"" << y1
        << "\" stroke=\"" << Colour(b.behaviour) << "\" stroke-width=\""
        << (b.contact_force > 1.0 ? 2.2 : 0.7) << "\"/>\n";
  }
  svg << "<text x=\"6\" y=\"" << h + 14
      << "\" font-family=\"sans-serif\" font-size=\"11\">top view: y to the "
      << "right, x up (robot below); the scene's bodies; thick = in contact; colours as in the "
         "timeline</text>\n</svg>\n";
  return svg.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::string error;
  if (!WriteFileChecked(path.string(), text, error)) throw std::runtime_error(error);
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
          << BehaviourName(r, rec.behaviour) << "," << rec.state << "," << rec.state_set << ","
          << rec.sigma_u << "," << (std::isfinite(rec.barrier) ? rec.barrier : 1e9) << ","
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

std::string WriteReport(const RunResult& r, const std::string& dir) {
  MakeOutputFolder(dir);
  const fs::path d(dir);
  WriteFile(d / "path.svg", PathPlot(r));
  WriteFile(d / "timeline.svg", TimelinePlot(r));
  WriteFile(
      d / "barriers.svg",
      TimePlot(
          r, "safety barrier B (smallest), STL barrier B(x,t)", "m, m²",
          {{"safety B", "#2ca02c", [](const LogRecord& x) { return std::min(x.barrier, 1.0); }},
           {"STL B(x,t)", "#d62728",
            [](const LogRecord& x) { return x.stl_barrier != 0 ? x.stl_barrier : NAN; }}},
          true));
  WriteFile(
      d / "lyapunov.svg",
      TimePlot(r, "tracking: |e| = sqrt(V) and the relaxation eta", "m",
               {{"sqrt(V)", "#1f77b4", [](const LogRecord& x) { return std::sqrt(x.lyapunov); }},
                {"eta", "#ff7f0e", [](const LogRecord& x) { return x.eta; }}}));
  WriteFile(d / "force.svg",
            TimePlot(r, "contact force", "N",
                     {{"|F|", "#8c564b", [](const LogRecord& x) { return x.contact_force; }}}));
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
