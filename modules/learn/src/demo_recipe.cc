#include "rtlplan/learn/demo_recipe.h"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <optional>
#include <sstream>
#include <type_traits>

#include "rtlplan/yaml/yaml.h"

namespace rtlplan::learn {
namespace {

constexpr double kCoord = 10.0;       // m
constexpr double kAmplitude = 2.0;    // m
constexpr double kCurvature = 100.0;  // 1/m
constexpr double kRightAngle = 1e-6;  // |cos| of two directions called perpendicular
constexpr std::size_t kMaxName = 64;

bool NameCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

class RecipeLoader {
 public:
  RecipeLoader(std::string_view text, const std::string& path) : y_(text, path) {}

  Result<std::vector<MotionPattern>> Run() {
    const std::optional<YAML::Node> loaded = y_.Load();
    if (!loaded) return Fail();
    const YAML::Node& root = *loaded;
    if (!root.IsMap()) {
      const char* what =
          "a demo recipe file is a mapping: motions: {NAME: {duration, strokes | wrap}}";
      if (root.IsDefined() && !root.IsNull()) {
        y_.Error(root.Mark(), what);
      } else {
        y_.Add(SourceLocation{1, 1}, Severity::kError, what);
      }
      return Fail();
    }
    y_.CheckKeys(root, {"motions"}, "the recipe file");
    const YAML::Node motions = root["motions"];
    if (!motions) {
      y_.Error(root.Mark(), "the recipe file needs 'motions'");
      return Fail();
    }
    if (!motions.IsMap() || motions.size() == 0) {
      y_.Error(motions.Mark(), "'motions' maps each motion's name to {duration, strokes | wrap}");
      return Fail();
    }
    if (motions.size() > kMaxRecipeMotions) {
      y_.Error(motions.Mark(), "more than " + std::to_string(kMaxRecipeMotions) + " motions");
      return Fail();
    }
    // Each motion in the file's order (yaml-cpp has refused a name given twice).
    for (const auto& kv : motions) {
      const std::string name = y_.Key(kv.first);
      if (!ValidName(name)) {
        y_.Error(kv.first.Mark(), "a motion's name has 1 to " + std::to_string(kMaxName) +
                                      " characters, each a letter, a digit, '_' or '-'");
        continue;
      }
      if (name == "all") {
        y_.Error(kv.first.Mark(),
                 "'all' is not a motion's name: it stands for every motion of the file");
        continue;
      }
      if (auto m = ReadMotion(name, kv.second)) patterns_.push_back(std::move(*m));
    }
    if (y_.has_errors()) return Fail();
    return Result<std::vector<MotionPattern>>(std::move(patterns_), y_.TakeDiagnostics());
  }

 private:
  Result<std::vector<MotionPattern>> Fail() {
    return Result<std::vector<MotionPattern>>::Failure(y_.TakeDiagnostics());
  }

  static bool ValidName(const std::string& name) {
    if (name.empty() || name.size() > kMaxName) return false;
    for (const char c : name) {
      if (!NameCharacter(c)) return false;
    }
    return true;
  }

  std::optional<MotionPattern> ReadMotion(const std::string& name, const YAML::Node& n) {
    if (!n.IsMap()) {
      y_.Error(n.Mark(),
               "motion '" + name +
                   "' is a mapping: {duration: S, strokes: {...}} or {duration: S, wrap: {...}}");
      return std::nullopt;
    }
    y_.CheckKeys(n, {"duration", "strokes", "wrap", "turn", "recording", "check"},
                 "motion '" + name + "'");
    MotionPattern m;
    m.name = name;
    bool ok = true;
    // The period.
    if (!n["duration"]) {
      y_.Error(n.Mark(), "motion '" + name + "' needs 'duration' (its period, s)");
      ok = false;
    } else if (const auto d = y_.Number(n["duration"], "duration", 0.0, kMaxPatternDuration)) {
      if (*d > 0) {
        m.duration = *d;
      } else {
        y_.Error(n["duration"].Mark(), "'duration' must be positive");
        ok = false;
      }
    } else {
      ok = false;
    }
    // Exactly one shape.
    if (n["strokes"] && n["wrap"]) {
      y_.Error(n["wrap"].Mark(),
               "motion '" + name + "' has two shapes ('strokes' and 'wrap'); give one");
      return std::nullopt;
    }
    if (n["strokes"]) {
      const auto s = ReadStrokes(n["strokes"]);
      if (!s) return std::nullopt;
      m.shape = *s;
    } else if (n["wrap"]) {
      const auto w = ReadWrap(n["wrap"]);
      if (!w) return std::nullopt;
      m.shape = *w;
    } else {
      y_.Error(n.Mark(), "motion '" + name + "' needs a shape: 'strokes' or 'wrap'");
      return std::nullopt;
    }
    if (n["turn"]) {
      m.turn = ReadTurn(n["turn"]);
      if (!m.turn) ok = false;
    }
    if (n["recording"]) {
      m.recording = ReadRecording(n["recording"]);
      if (!m.recording) ok = false;
    }
    if (n["check"]) {
      m.check = ReadCheck(n["check"]);
      if (!m.check) ok = false;
    }
    if (!ok) return std::nullopt;
    return m;
  }

  std::optional<RecordingShape> ReadRecording(const YAML::Node& g) {
    if (!g.IsMap()) {
      y_.Error(g.Mark(),
               "'recording' is {speed_ratio, pauses, pause_samples, gap, extent, samples, rest}");
      return std::nullopt;
    }
    y_.CheckKeys(g, {"speed_ratio", "pauses", "pause_samples", "gap", "extent", "samples", "rest"},
                 "'recording'");
    RecordingShape r;
    bool ok = true;
    auto take = [&ok](auto v, auto& into) {
      if (v) {
        into = static_cast<std::remove_reference_t<decltype(into)>>(*v);
      } else {
        ok = false;
      }
    };
    if (g["speed_ratio"])
      take(y_.Number(g["speed_ratio"], "speed_ratio", 1.0, 100.0), r.speed_ratio);
    if (g["pauses"]) take(y_.Integer(g["pauses"], "pauses", 0, 10), r.pauses);
    if (g["pause_samples"])
      take(y_.Integer(g["pause_samples"], "pause_samples", 1, 20), r.pause_samples);
    if (g["samples"]) take(y_.Integer(g["samples"], "samples", 2, 10000), r.samples);
    if (g["rest"]) take(y_.Bool(g["rest"], "rest"), r.rest);
    if (const YAML::Node gap = g["gap"]) {  // a length, or a range [min, max]
      if (gap.IsSequence()) {
        if (const auto v = y_.Numbers(gap, "gap", 2, 0.0, 0.2)) {
          if ((*v)[0] > (*v)[1]) {
            y_.Error(gap.Mark(), "'gap' is [min, max] with min <= max");
            ok = false;
          } else {
            r.gap_min = (*v)[0];
            r.gap_max = (*v)[1];
          }
        } else {
          ok = false;
        }
      } else if (const auto v = y_.Number(gap, "gap", 0.0, 0.2)) {
        r.gap_min = r.gap_max = *v;
      } else {
        ok = false;
      }
    }
    if (const YAML::Node e = g["extent"]) {
      if (const auto v = y_.Numbers(e, "extent", 2, 0.0, 2.0)) {
        if (!((*v)[0] < 1.0 && (*v)[1] > (*v)[0] && (*v)[1] <= (*v)[0] + 1.0)) {
          y_.Error(e.Mark(),
                   "'extent' is [begin, end] in periods: begin in [0, 1), end after it and at "
                   "most one period later");
          ok = false;
        } else {
          r.extent_begin = (*v)[0];
          r.extent_end = (*v)[1];
        }
      } else {
        ok = false;
      }
    }
    if (ok && r.pauses * r.pause_samples > 100) {
      y_.Error(g.Mark(), "at most 100 repeated samples in all ('pauses' × 'pause_samples')");
      ok = false;
    }
    if (ok && r.open() && r.gap_max > 0) {
      y_.Error(g["gap"].Mark(),
               "'gap' is a loop's: an open stroke ('extent' less than a period) has no gap to "
               "miss");
      ok = false;
    }
    if (!ok) return std::nullopt;
    return r;
  }

  std::optional<FitTarget> ReadCheck(const YAML::Node& g) {
    if (!g.IsMap()) {
      y_.Error(g.Mark(), "'check' is {rmse, period_error, orientation_rmse}");
      return std::nullopt;
    }
    y_.CheckKeys(g, {"rmse", "period_error", "orientation_rmse"}, "'check'");
    FitTarget t;
    bool ok = true;
    auto take = [&](const char* key, double hi, double& into) {
      if (!g[key]) return;
      if (const auto v = y_.Number(g[key], key, 1e-6, hi)) {
        into = *v;
      } else {
        ok = false;
      }
    };
    take("rmse", 1.0, t.rmse);
    take("period_error", 1.0, t.period_error);
    take("orientation_rmse", 3.0, t.orientation_rmse);
    if (!ok) return std::nullopt;
    return t;
  }

  std::optional<TurnShape> ReadTurn(const YAML::Node& g) {
    if (!g.IsMap()) {
      y_.Error(g.Mark(), "'turn' is {base, amplitude, phase, count}");
      return std::nullopt;
    }
    y_.CheckKeys(g, {"base", "amplitude", "phase", "count"}, "'turn'");
    TurnShape t;
    bool ok = true;
    if (g["base"]) {
      if (const auto q = y_.Numbers(g["base"], "base", 4, -1.0, 1.0)) {
        const Quat b((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
        if (std::abs(b.norm() - 1.0) > 1e-3) {
          y_.Error(g["base"].Mark(), "'base' is a unit quaternion [w, x, y, z]");
          ok = false;
        } else {
          t.base = b.normalized();
        }
      } else {
        ok = false;
      }
    }
    if (!Need(g, "turn", "amplitude")) return std::nullopt;
    if (const auto a = y_.Numbers(g["amplitude"], "amplitude", 3, 0.0, kMaxTurn)) {
      t.amplitude = Vec3((*a)[0], (*a)[1], (*a)[2]);
    } else {
      ok = false;
    }
    if (g["phase"]) {
      if (const auto p =
              y_.Numbers(g["phase"], "phase", 3, -2 * std::numbers::pi, 2 * std::numbers::pi)) {
        t.phase = Vec3((*p)[0], (*p)[1], (*p)[2]);
      } else {
        ok = false;
      }
    }
    if (g["count"]) {
      if (const auto c = Count(g["count"])) {
        t.count = *c;
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return t;
  }

  // A required key of shape mapping `g` named `shape`; an error when it is missing.
  bool Need(const YAML::Node& g, const char* shape, const char* key) {
    if (g[key]) return true;
    y_.Error(g.Mark(), std::string("'") + shape + "' needs '" + key + "'");
    return false;
  }

  std::optional<Vec3> Point(const YAML::Node& n, const char* what, double bound) {
    const auto v = y_.Numbers(n, what, 3, -bound, bound);
    if (!v) return std::nullopt;
    return Vec3((*v)[0], (*v)[1], (*v)[2]);
  }
  // A vector of length at most kAmplitude.
  std::optional<Vec3> Amplitude(const YAML::Node& n, const char* what) {
    const auto v = Point(n, what, kAmplitude);
    if (v && v->norm() > kAmplitude) {
      std::ostringstream message;
      message << "'" << what << "' is " << std::setprecision(4) << v->norm() << " m long; at most "
              << kAmplitude << " m";
      y_.Error(n.Mark(), message.str());
      return std::nullopt;
    }
    return v;
  }
  // A direction: not zero, normalised.
  std::optional<Vec3> Direction(const YAML::Node& n, const char* what) {
    const auto v = Point(n, what, kCoord);
    if (!v) return std::nullopt;
    if (v->norm() < 1e-9) {
      y_.Error(n.Mark(), std::string("'") + what + "' is a direction and must not be zero");
      return std::nullopt;
    }
    return v->normalized();
  }
  std::optional<int> Count(const YAML::Node& n) {
    const auto c = y_.Integer(n, "count", 1, kMaxPatternCount);
    if (!c) return std::nullopt;
    return static_cast<int>(*c);
  }

  std::optional<StrokesShape> ReadStrokes(const YAML::Node& g) {
    if (!g.IsMap()) {
      y_.Error(g.Mark(), "'strokes' is {center, stroke, count, travel, lift, curvature}");
      return std::nullopt;
    }
    y_.CheckKeys(g, {"center", "stroke", "count", "travel", "lift", "curvature"}, "'strokes'");
    StrokesShape s;
    bool ok = true;
    auto take = [&ok](auto v, auto& into) {
      if (v) {
        into = *v;
      } else {
        ok = false;
      }
    };
    if (Need(g, "strokes", "center"))
      take(Point(g["center"], "center", kCoord), s.center);
    else
      ok = false;
    if (Need(g, "strokes", "stroke"))
      take(Amplitude(g["stroke"], "stroke"), s.stroke);
    else
      ok = false;
    if (Need(g, "strokes", "count"))
      take(Count(g["count"]), s.count);
    else
      ok = false;
    if (Need(g, "strokes", "travel"))
      take(Amplitude(g["travel"], "travel"), s.travel);
    else
      ok = false;
    if (g["lift"]) take(y_.Number(g["lift"], "lift", 0.0, kAmplitude), s.lift);
    if (g["curvature"]) {
      if (const auto c = y_.Numbers(g["curvature"], "curvature", 2, -kCurvature, kCurvature)) {
        s.curvature_x = (*c)[0];
        s.curvature_y = (*c)[1];
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    if (s.stroke.isZero(0.0) && s.travel.isZero(0.0)) {
      y_.Error(g.Mark(), "this path does not move: 'stroke' and 'travel' are both zero");
      return std::nullopt;
    }
    return s;
  }

  std::optional<WrapShape> ReadWrap(const YAML::Node& g) {
    if (!g.IsMap()) {
      y_.Error(g.Mark(), "'wrap' is {center, travel, side, up, radius, sweep, count, lift}");
      return std::nullopt;
    }
    y_.CheckKeys(g, {"center", "travel", "side", "up", "radius", "sweep", "count", "lift"},
                 "'wrap'");
    WrapShape w;
    bool ok = true;
    auto take = [&ok](auto v, auto& into) {
      if (v) {
        into = *v;
      } else {
        ok = false;
      }
    };
    if (Need(g, "wrap", "center"))
      take(Point(g["center"], "center", kCoord), w.center);
    else
      ok = false;
    if (Need(g, "wrap", "travel"))
      take(Amplitude(g["travel"], "travel"), w.travel);
    else
      ok = false;
    if (Need(g, "wrap", "side"))
      take(Direction(g["side"], "side"), w.side);
    else
      ok = false;
    if (g["up"]) take(Direction(g["up"], "up"), w.up);
    if (Need(g, "wrap", "radius")) {
      if (const auto r = y_.Number(g["radius"], "radius", 0.0, kAmplitude)) {
        if (*r > 0) {
          w.radius = *r;
        } else {
          y_.Error(g["radius"].Mark(), "'radius' must be positive");
          ok = false;
        }
      } else {
        ok = false;
      }
    } else {
      ok = false;
    }
    if (Need(g, "wrap", "sweep"))
      take(y_.Number(g["sweep"], "sweep", 0.0, std::numbers::pi), w.sweep);
    else
      ok = false;
    if (Need(g, "wrap", "count"))
      take(Count(g["count"]), w.count);
    else
      ok = false;
    if (g["lift"]) take(y_.Number(g["lift"], "lift", 0.0, kAmplitude), w.lift);
    if (!ok) return std::nullopt;
    // side and up span the cross-section: perpendicular to each other and to the axis.
    const YAML::Node up_node = g["up"] ? g["up"] : g["travel"];
    const std::string up_name = g["up"] ? "'up'" : "'up' (by default [0, 0, 1])";
    if (std::abs(w.side.dot(w.up)) > kRightAngle) {
      y_.Error(g["side"].Mark(), "'side' must be perpendicular to " + up_name +
                                     ": the pad swings round the axis in the plane of the two");
      ok = false;
    }
    if (!w.travel.isZero(0.0)) {
      const Vec3 axis = w.travel.normalized();
      if (std::abs(w.side.dot(axis)) > kRightAngle) {
        y_.Error(g["side"].Mark(),
                 "'side' must be perpendicular to 'travel' (the axis); otherwise the pad "
                 "leaves the surface at 'radius' from it as it swings");
        ok = false;
      }
      if (std::abs(w.up.dot(axis)) > kRightAngle) {
        y_.Error(up_node.Mark(), up_name +
                                     " must be perpendicular to 'travel' (the axis); otherwise the "
                                     "pad leaves the surface at 'radius' from it as it swings");
        ok = false;
      }
    } else if (w.sweep == 0.0) {
      y_.Error(g.Mark(), "this path does not move: 'sweep' and 'travel' are both zero");
      ok = false;
    }
    if (!ok) return std::nullopt;
    return w;
  }

  yaml::YamlReader y_;
  std::vector<MotionPattern> patterns_;
};

}  // namespace

Result<std::vector<MotionPattern>> LoadDemoRecipes(std::string_view yaml, const std::string& path) {
  return RecipeLoader(yaml, path).Run();
}

Result<std::vector<MotionPattern>> LoadDemoRecipesFile(const std::string& path) {
  std::string text;
  std::vector<Diagnostic> diags;
  if (!yaml::ReadTextFile(path, text, diags)) {
    return Result<std::vector<MotionPattern>>::Failure(std::move(diags));
  }
  return LoadDemoRecipes(text, path);
}

}  // namespace rtlplan::learn
