#include "rtlplan/ds/motion_model.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rtlplan/core/diagnostic.h"
#include "rtlplan/core/error.h"
#include "rtlplan/core/file.h"
#include "rtlplan/core/json_keys.h"

namespace rtlplan::ds {

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

}  // namespace

LearnedMotion::LearnedMotion(Mlp mlp, double duration, const Vec3& start,
                             const LearnedMotionOptions& options)
    : mlp_(std::move(mlp)), duration_(duration), options_(options) {
  RTLPLAN_THROW_UNLESS(mlp_.input_size() == 3 && mlp_.output_size() == 3, mlp_.input_size(),
                       mlp_.output_size());
  RTLPLAN_THROW_UNLESS(duration > 0.0 && std::isfinite(duration), duration);
  RTLPLAN_THROW_UNLESS(options.reference_samples >= 2, options.reference_samples);
  RTLPLAN_THROW_UNLESS(options.rk4_substeps >= 1, options.rk4_substeps);
  // One period in normalised time: a periodic reference of N samples spans N steps
  // of 1/N (the last step closes the loop), an open one N − 1 steps of 1/(N − 1).
  const int n = options.reference_samples;
  const int intervals = options.periodic ? n : n - 1;
  const double h = 1.0 / (intervals * options.rk4_substeps);
  const std::vector<Vec3> path = Rollout([&](const Vec3& x) { return NormalisedVelocity(x); },
                                         start, h, (n - 1) * options.rk4_substeps);
  for (int i = 0; i < n; ++i)
    reference_.position.push_back(path[static_cast<std::size_t>(i * options.rk4_substeps)]);
  FillVelocities();
}

LearnedMotion::LearnedMotion(Mlp mlp, double duration, const Vec3& start,
                             const Quat& start_orientation, const LearnedMotionOptions& options)
    : mlp_(std::move(mlp)), duration_(duration), options_(options) {
  RTLPLAN_THROW_UNLESS(mlp_.input_size() == 7 && mlp_.output_size() == 6, mlp_.input_size(),
                       mlp_.output_size());
  RTLPLAN_THROW_UNLESS(duration > 0.0 && std::isfinite(duration), duration);
  RTLPLAN_THROW_UNLESS(options.reference_samples >= 2, options.reference_samples);
  RTLPLAN_THROW_UNLESS(options.rk4_substeps >= 1, options.rk4_substeps);
  RTLPLAN_THROW_UNLESS(start_orientation.coeffs().allFinite() && start_orientation.norm() > 1e-6,
                       start_orientation.norm());
  const int n = options.reference_samples;
  const int intervals = options.periodic ? n : n - 1;
  const double h = 1.0 / (intervals * options.rk4_substeps);
  // State (p, q) in normalised time: ṗ = v, q̇ = ½ (0, ω) ⊗ q, the network's q in the
  // hemisphere of the rollout's last sample (`Twist` takes the reference's nearest:
  // the same, the rollout being hemisphere-continuous).
  using State = Eigen::Matrix<double, 7, 1>;
  const Quat q0 = start_orientation.normalized();
  Quat near = q0;
  auto field = [&](const State& s) {
    float in[7], out[6];
    Quat q(s[3], s[4], s[5], s[6]);
    q = SameHemisphere(q, near);
    for (int i = 0; i < 3; ++i) in[i] = static_cast<float>(s[i]);
    in[3] = static_cast<float>(q.w());
    in[4] = static_cast<float>(q.x());
    in[5] = static_cast<float>(q.y());
    in[6] = static_cast<float>(q.z());
    mlp_.Evaluate(in, out);
    const Quat qs(s[3], s[4], s[5], s[6]);
    const Quat dq = Quat(0.0, out[3], out[4], out[5]) * qs;
    State d;
    d << out[0], out[1], out[2], 0.5 * dq.w(), 0.5 * dq.x(), 0.5 * dq.y(), 0.5 * dq.z();
    return d;
  };
  State s;
  s << start, q0.w(), q0.x(), q0.y(), q0.z();
  for (int i = 0; i < n; ++i) {
    reference_.position.push_back(s.head<3>());
    near = Quat(s[3], s[4], s[5], s[6]);
    reference_.orientation.push_back(near);
    if (i + 1 == n) break;
    for (int k = 0; k < options.rk4_substeps; ++k) {
      const State k1 = field(s), k2 = field(s + 0.5 * h * k1), k3 = field(s + 0.5 * h * k2),
                  k4 = field(s + h * k3);
      s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      s.tail<4>().normalize();
      RTLPLAN_THROW_UNLESS(s.allFinite(), i, k);
    }
  }
  FillVelocities();
}

LearnedMotion::LearnedMotion(Mlp mlp, double duration, std::vector<Vec3> reference,
                             const LearnedMotionOptions& options, std::vector<Quat> orientations)
    : mlp_(std::move(mlp)), duration_(duration), options_(options) {
  const bool pose = mlp_.input_size() == 7 && mlp_.output_size() == 6;
  RTLPLAN_THROW_UNLESS(pose || (mlp_.input_size() == 3 && mlp_.output_size() == 3),
                       mlp_.input_size(), mlp_.output_size());
  RTLPLAN_THROW_UNLESS(duration > 0.0 && std::isfinite(duration), duration);
  RTLPLAN_THROW_UNLESS(reference.size() >= 2, reference.size());
  RTLPLAN_THROW_UNLESS(orientations.size() == (pose ? reference.size() : 0), orientations.size(),
                       reference.size(), pose);
  for (const Quat& o : orientations)
    RTLPLAN_THROW_UNLESS(o.coeffs().allFinite() && o.norm() > 1e-6, o.norm());
  AlignHemispheres(orientations);
  reference_.position = std::move(reference);
  reference_.orientation = std::move(orientations);
  FillVelocities();
}

void LearnedMotion::FillVelocities() {
  reference_.velocity.clear();
  reference_.angular_velocity.clear();
  for (std::size_t i = 0; i < reference_.position.size(); ++i) {
    if (reference_.orientation.empty()) {
      reference_.velocity.push_back(Velocity(reference_.position[i]));
    } else {
      Vec3 v, w;
      Twist(reference_.position[i], reference_.orientation[i], v, w);
      reference_.velocity.push_back(v);
      reference_.angular_velocity.push_back(w);
    }
  }
  reference_.periodic = options_.periodic;
  reference_.period = duration_;
  reference_.look_ahead = options_.look_ahead;
}

std::size_t LearnedMotion::Nearest(const Vec3& x) const noexcept {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < reference_.position.size(); ++i) {
    const double d = (reference_.position[i] - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

Vec3 LearnedMotion::Velocity(const Vec3& x) const noexcept {
  if (reference_.orientation.empty()) return mlp_.Evaluate3(x) / duration_;
  Vec3 v, w;
  Twist(x, reference_.orientation[Nearest(x)], v, w);
  return v;
}

void LearnedMotion::Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept {
  if (reference_.orientation.empty()) {
    v = mlp_.Evaluate3(x) / duration_;
    w.setZero();
    return;
  }
  const Quat qn = SameHemisphere(q, reference_.orientation[Nearest(x)]);
  const float in[7] = {static_cast<float>(x[0]),   static_cast<float>(x[1]),
                       static_cast<float>(x[2]),   static_cast<float>(qn.w()),
                       static_cast<float>(qn.x()), static_cast<float>(qn.y()),
                       static_cast<float>(qn.z())};
  float out[6];
  mlp_.Evaluate(in, out);
  v = Vec3(out[0], out[1], out[2]) / duration_;
  w = Vec3(out[3], out[4], out[5]) / duration_;
}

namespace {

// Where a key appears in the text, for diagnostics on well-formed JSON: "a/b" is the
// first "b" after the first "a" (a key inside an object: fourier/orientation/a).
SourceLocation KeyLocation(std::string_view text, std::string_view path) {
  std::size_t at = 0, found = std::string_view::npos;
  while (!path.empty()) {
    const std::size_t slash = path.find('/');
    const std::string quoted = "\"" + std::string(path.substr(0, slash)) + "\"";
    const std::size_t next = text.find(quoted, at);
    if (next == std::string_view::npos) break;
    found = at = next;
    path = slash == std::string_view::npos ? std::string_view() : path.substr(slash + 1);
  }
  return found == std::string_view::npos ? SourceLocation{1, 1} : LocationOf(text, found);
}

struct SidecarError {
  std::string key;
  std::string message;
};

constexpr std::size_t kMaxSidecarBytes = std::size_t{16} << 20;
constexpr int kMaxJsonDepth = 64;
constexpr std::size_t kMaxReferencePoints = 1000000;

std::vector<Vec3> ReadPoints(const Json& j, const char* key, double bound) {
  if (!j.is_array())
    throw SidecarError{key, std::string("'") + key + "' must be a list of [x, y, z]"};
  if (j.size() > kMaxReferencePoints)
    throw SidecarError{key, std::string("'") + key + "' has more than " +
                                std::to_string(kMaxReferencePoints) + " points"};
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Json& p = j[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number())
      throw SidecarError{key, std::string("'") + key + "[" + std::to_string(i) +
                                  "]' must be three numbers [x, y, z]"};
    const Vec3 v(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > bound)
      throw SidecarError{key, std::string("'") + key + "[" + std::to_string(i) +
                                  "]' is not finite or beyond ±" +
                                  std::to_string(static_cast<int>(bound))};
    out.push_back(v);
  }
  return out;
}

// Unit quaternions [w, x, y, z] (normalised; a zero or huge one is an error).
std::vector<Quat> ReadQuats(const Json& j, const char* key) {
  if (!j.is_array())
    throw SidecarError{key, std::string("'") + key + "' must be a list of [w, x, y, z]"};
  if (j.size() > kMaxReferencePoints)
    throw SidecarError{key, std::string("'") + key + "' has more than " +
                                std::to_string(kMaxReferencePoints) + " quaternions"};
  std::vector<Quat> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Json& p = j[i];
    const std::string at = std::string("'") + key + "[" + std::to_string(i) + "]'";
    if (!p.is_array() || p.size() != 4)
      throw SidecarError{key, at + " must be four numbers [w, x, y, z]"};
    for (const Json& c : p)
      if (!c.is_number()) throw SidecarError{key, at + " must be four numbers [w, x, y, z]"};
    const Quat q(p[0].get<double>(), p[1].get<double>(), p[2].get<double>(), p[3].get<double>());
    if (!q.coeffs().allFinite() || !(q.norm() > 0.5 && q.norm() < 2.0))
      throw SidecarError{key, at + " is not a unit quaternion"};
    out.push_back(q.normalized());
  }
  return out;
}

double ReadNumber(const Json& j, const char* key, double lo, double hi) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number())
    throw SidecarError{key, std::string("expected a number for '") + key + "'"};
  const double v = j[key].get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream m;
    m << "'" << key << "' must be a finite number in [" << lo << ", " << hi << "] (got " << v
      << ")";
    throw SidecarError{key, m.str()};
  }
  return v;
}

// Optional typed fields: absent gives `otherwise`; present but of another type or out
// of range is an error naming the key.
double OptNumber(const Json& j, const char* key, double otherwise, double lo, double hi) {
  if (!j.is_object() || !j.contains(key)) return otherwise;
  return ReadNumber(j, key, lo, hi);
}
int OptInt(const Json& j, const char* key, int otherwise, int lo, int hi) {
  if (!j.is_object() || !j.contains(key)) return otherwise;
  if (!j[key].is_number_integer())
    throw SidecarError{key, std::string("'") + key + "' must be a whole number"};
  const auto v = j[key].get<long long>();
  if (v < lo || v > hi)
    throw SidecarError{key, std::string("'") + key + "' must lie in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "] (got " + std::to_string(v) + ")"};
  return static_cast<int>(v);
}
bool OptBool(const Json& j, const char* key, bool otherwise) {
  if (!j.is_object() || !j.contains(key)) return otherwise;
  if (!j[key].is_boolean())
    throw SidecarError{key, std::string("'") + key + "' must be true or false"};
  return j[key].get<bool>();
}
std::string OptString(const Json& j, const char* key, const std::string& otherwise) {
  if (!j.is_object() || !j.contains(key)) return otherwise;
  if (!j[key].is_string()) throw SidecarError{key, std::string("'") + key + "' must be a string"};
  return j[key].get<std::string>();
}

Result<MotionModel> Failure(const std::string& source, SourceLocation where, std::string message) {
  Diagnostic d;
  d.source = source;
  d.location = where;
  d.message = std::move(message);
  return Result<MotionModel>::Failure({d});
}

// Nesting of [ and { outside strings, before the JSON library's recursive parser.
bool NestingWithin(std::string_view text, int limit, std::size_t& where) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) {
        where = i;
        return false;
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

}  // namespace

std::string ModelSidecarPath(const std::string& path, std::string& problem) {
  fs::path json_path(path);
  const std::string ext = json_path.extension().string();
  if (ext == ".json") return path;
  if (ext == ".npy" || ext == ".eqx") return json_path.replace_extension(".json").string();
  if (ext.empty() && !path.empty() && path.back() != '/') return path + ".json";
  problem = "'" + path + "' is not a model file: a model is <name>.json (with <name>.npy " +
            "beside it for a Neural ODE); give <name>.json, <name>.npy or <name>";
  return "";
}

Result<MotionModel> LoadMotionModel(const std::string& path) {
  std::string problem;
  const fs::path json_path = ModelSidecarPath(path, problem);
  if (!problem.empty()) return Failure(path, {}, problem);
  const std::string source = json_path.string();
  std::string text;
  std::vector<Diagnostic> diags;
  if (FileProblem(source) == "no such file") {
    return Failure(source, {},
                   "cannot open the model sidecar" +
                       (json_path.string() != path ? " for " + path : std::string()) +
                       " (a model is <name>.json next to <name>.npy)");
  }
  if (!ReadFileBounded(source, kMaxSidecarBytes, text, diags, "the model sidecar")) {
    return Result<MotionModel>::Failure(std::move(diags));
  }
  std::size_t deep = 0;
  if (!NestingWithin(text, kMaxJsonDepth, deep)) {
    return Failure(source, LocationOf(text, deep),
                   "nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
  }
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    std::string what = e.what();
    const std::size_t colon = what.rfind(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    return Failure(source, LocationOf(text, std::min(at, text.size())), "invalid JSON: " + what);
  } catch (const Json::exception& e) {
    // A number too large for a double: placed at the number the message quotes.
    std::string what = e.what();
    SourceLocation where{1, 1};
    const std::size_t open = what.find('\'');
    const std::size_t close = open == std::string::npos ? open : what.find('\'', open + 1);
    if (close != std::string::npos) {
      const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string::npos) where = LocationOf(text, at);
    }
    const std::size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    return Failure(source, where, "invalid JSON: " + what);
  }
  // (nlohmann keeps the last of two equal keys; NumPy's and our writers never repeat one.)
  if (const std::optional<DuplicateKey> twice = FindDuplicateKey(text)) {
    return Failure(source, LocationOf(text, twice->offset),
                   "the key '" + twice->key + "' is given twice in one object");
  }
  try {
    if (!j.is_object()) throw SidecarError{"", "the model file must be a JSON object"};
    if (!j.contains("format") || j["format"] != "rtlplan-motion")
      throw SidecarError{"format", "expected \"format\": \"rtlplan-motion\""};
    if (!j.contains("version") || j["version"] != 1)
      throw SidecarError{"version", "unsupported model version (this build reads version 1)"};
    MotionModel model;
    model.method = OptString(j, "method", "node");
    if (j.contains("training")) model.training_json = j["training"].dump();
    const double duration = ReadNumber(j, "duration", 1e-3, 3600.0);
    if (j.contains("reference") && !j["reference"].is_object())
      throw SidecarError{"reference", "'reference' must be an object"};
    const Json& ref = j.contains("reference") ? j["reference"] : Json::object();
    LearnedMotionOptions options;
    options.periodic = OptBool(ref, "periodic", true);
    options.look_ahead = OptInt(ref, "look_ahead", 0, 0, 100000);
    options.loop_index = OptInt(ref, "loop_index", 0, 0, 1000000);
    if (model.method == "fourier") {
      if (!j.contains("fourier") || !j["fourier"].is_object())
        throw SidecarError{"fourier", "method \"fourier\" needs a \"fourier\" object"};
      const Json& f = j["fourier"];
      std::vector<Vec3> a = ReadPoints(f.contains("a") ? f["a"] : Json::array(), "a", 100.0);
      std::vector<Vec3> b = ReadPoints(f.contains("b") ? f["b"] : Json::array(), "b", 100.0);
      if (a.empty() || a.size() != b.size() || a.size() > 1001)
        throw SidecarError{"a", "'a' and 'b' must hold H + 1 coefficients each (H <= 1000)"};
      FourierCurve::Options fo;
      fo.harmonics = static_cast<int>(a.size()) - 1;
      // The harmonics the file states (SaveMotionModel writes them) must be the coefficients'.
      if (f.contains("harmonics")) {
        const int h = OptInt(f, "harmonics", fo.harmonics, 1, 1000);
        if (h != fo.harmonics)
          throw SidecarError{"harmonics", "'harmonics' is " + std::to_string(h) + " but 'a' and " +
                                              "'b' hold " + std::to_string(a.size()) +
                                              " coefficients (H + 1)"};
      }
      fo.gain = OptNumber(f, "gain", fo.gain, 1e-6, 1e4);
      fo.look_ahead = options.look_ahead;
      CurveOrientation orientation;
      if (f.contains("orientation")) try {
          const Json& o = f["orientation"];
          if (!o.is_object())
            throw SidecarError{"orientation", "'orientation' must be an object (mean, gain, a, b)"};
          const std::vector<Quat> mean =
              ReadQuats(Json::array({o.contains("mean") ? o["mean"] : Json()}), "mean");
          orientation.mean = mean.front();
          orientation.gain = OptNumber(o, "gain", orientation.gain, 1e-6, 1e4);
          orientation.a = ReadPoints(o.contains("a") ? o["a"] : Json::array(), "a", 100.0);
          orientation.b = ReadPoints(o.contains("b") ? o["b"] : Json::array(), "b", 100.0);
          if (orientation.a.size() != a.size() || orientation.b.size() != a.size())
            throw SidecarError{"",
                               "the orientation's 'a' and 'b' must hold H + 1 coefficients each, "
                               "as the position's"};
        } catch (const SidecarError& e) {
          // Placed inside fourier.orientation, not at the position's keys of the same name.
          throw SidecarError{"fourier/orientation" + (e.key.empty() ? "" : "/" + e.key), e.message};
        }
      model.motion = std::make_shared<FourierCurve>(std::move(a), std::move(b), duration, fo,
                                                    std::move(orientation));
      return model;
    }
    if (model.method == "stroke") {
      if (!j.contains("stroke") || !j["stroke"].is_object())
        throw SidecarError{"stroke", "method \"stroke\" needs a \"stroke\" object"};
      if (!ref.contains("position"))
        throw SidecarError{"reference", "method \"stroke\" needs the stroke as 'position'"};
      std::vector<Vec3> points = ReadPoints(ref["position"], "position", 100.0);
      if (points.size() < 3 || points.size() > StrokeMotion::kMaxPoints)
        throw SidecarError{"position", "a stroke needs 3 to " +
                                           std::to_string(StrokeMotion::kMaxPoints) + " points"};
      const double gain = OptNumber(j["stroke"], "gain", 20.0, 1e-3, 1e4);
      if (ref.contains("orientation")) {
        std::vector<Quat> q = ReadQuats(ref["orientation"], "orientation");
        if (q.size() != points.size())
          throw SidecarError{"orientation", "the stroke needs one orientation per point"};
        const double k_r = OptNumber(j["stroke"], "orientation_gain", 5.0, 1e-3, 1e4);
        model.motion = std::make_shared<StrokeMotion>(std::move(points), std::move(q), duration,
                                                      gain, k_r, options.look_ahead);
        return model;
      }
      model.motion =
          std::make_shared<StrokeMotion>(std::move(points), duration, gain, options.look_ahead);
      return model;
    }
    if (model.method != "node")
      throw SidecarError{
          "method", "unknown method '" + model.method + "' (expected node, fourier or stroke)"};
    if (OptString(j, "activation", "tanh") != "tanh")
      throw SidecarError{"activation", "only the tanh activation is supported"};
    if (j.contains("input_normalisation") && !j["input_normalisation"].is_null())
      throw SidecarError{"input_normalisation",
                         "input normalisation must be folded into the weights (null)"};
    const std::string weights_name = OptString(j, "weights", json_path.stem().string() + ".npy");
    if (weights_name.empty() || fs::path(weights_name).has_parent_path())
      throw SidecarError{"weights", "'weights' names a file next to the sidecar"};
    const fs::path weights = json_path.parent_path() / weights_name;
    Result<std::vector<NpyArray>> arrays = ReadNpyFile(weights.string());
    if (!arrays.ok()) return Result<MotionModel>::Failure(arrays.diagnostics());
    Result<Mlp> mlp = Mlp::FromArrays(arrays.value(), weights.string());
    if (!mlp.ok()) return Result<MotionModel>::Failure(mlp.diagnostics());
    if (j.contains("layers")) {
      const std::vector<int> sizes = mlp.value().sizes();
      bool same = j["layers"].is_array() && j["layers"].size() == sizes.size();
      for (std::size_t i = 0; same && i < sizes.size(); ++i) {
        same = j["layers"][i].is_number_integer() && j["layers"][i].get<long long>() == sizes[i];
      }
      if (!same)
        throw SidecarError{"layers", "'layers' does not match the weights in " + weights.string()};
    }
    const bool pose = mlp.value().input_size() == 7 && mlp.value().output_size() == 6;
    if (!pose && (mlp.value().input_size() != 3 || mlp.value().output_size() != 3))
      throw SidecarError{"layers",
                         "a field needs 3 inputs and 3 outputs (position) or 7 and 6 (full pose)"};
    if (!ref.contains("position"))
      throw SidecarError{"reference", "the model needs \"reference\": {\"position\": [...]}"};
    std::vector<Vec3> points = ReadPoints(ref["position"], "position", 100.0);
    if (points.size() < 2) throw SidecarError{"position", "the reference needs at least 2 points"};
    if (options.look_ahead >= static_cast<int>(points.size()))
      throw SidecarError{"look_ahead", "'look_ahead' must be smaller than the reference"};
    if (options.loop_index >= static_cast<int>(points.size()))
      throw SidecarError{"loop_index", "'loop_index' must be a sample of the reference (below " +
                                           std::to_string(points.size()) + ")"};
    std::vector<Quat> orientations;
    if (pose) {
      if (!ref.contains("orientation"))
        throw SidecarError{"reference",
                           "a full-pose model needs the reference's \"orientation\": [[w, x, y, "
                           "z], ...]"};
      orientations = ReadQuats(ref["orientation"], "orientation");
      if (orientations.size() != points.size())
        throw SidecarError{"orientation", "the reference needs one orientation per position"};
    } else if (ref.contains("orientation")) {
      throw SidecarError{"orientation", "a position model (3 inputs) has no orientation"};
    }
    model.motion = std::make_shared<LearnedMotion>(
        std::move(mlp).value(), duration, std::move(points), options, std::move(orientations));
    return model;
  } catch (const SidecarError& e) {
    return Failure(source, e.key.empty() ? SourceLocation{1, 1} : KeyLocation(text, e.key),
                   e.message);
  } catch (const Json::exception& e) {
    return Failure(source, {1, 1}, "a value of an unexpected type in the model file");
  } catch (const std::invalid_argument& e) {
    return Failure(source, {1, 1}, e.what());
  }
}

std::string ModelStem(const std::string& path) {
  fs::path stem(path);
  if (stem.extension() == ".json" || stem.extension() == ".npy") stem.replace_extension();
  return stem.string();
}

void SaveMotionModel(const std::string& path, const NominalMotion& motion,
                     const std::string& training_json) {
  const fs::path stem(ModelStem(path));
  Json j;
  j["format"] = "rtlplan-motion";
  j["version"] = 1;
  const Reference& r = motion.reference();
  Json ref;
  ref["periodic"] = r.periodic;
  ref["look_ahead"] = r.look_ahead;
  ref["loop_index"] = 0;
  auto points = [](const std::vector<Vec3>& v) {
    Json a = Json::array();
    for (const Vec3& p : v) a.push_back({p.x(), p.y(), p.z()});
    return a;
  };
  ref["position"] = points(r.position);
  ref["velocity"] = points(r.velocity);
  auto quats = [](const std::vector<Quat>& v) {
    Json a = Json::array();
    for (const Quat& q : v) a.push_back({q.w(), q.x(), q.y(), q.z()});
    return a;
  };
  if (!r.orientation.empty()) ref["orientation"] = quats(r.orientation);
  if (const auto* learned = dynamic_cast<const LearnedMotion*>(&motion)) {
    const fs::path weights = fs::path(stem.string() + ".npy");
    std::string error;
    if (!WriteNpyFile(weights.string(), learned->mlp().ToArrays(), &error))
      throw std::runtime_error(error);
    j["method"] = "node";
    j["duration"] = learned->duration();
    j["activation"] = "tanh";
    j["layers"] = learned->mlp().sizes();
    j["weights"] = weights.filename().string();
    j["input_normalisation"] = nullptr;
    ref["loop_index"] = learned->options().loop_index;
  } else if (const auto* fourier = dynamic_cast<const FourierCurve*>(&motion)) {
    j["method"] = "fourier";
    j["duration"] = fourier->period();
    Json f;
    f["harmonics"] = fourier->harmonics();
    f["gain"] = fourier->options().gain;
    f["a"] = points(fourier->cosine_coefficients());
    f["b"] = points(fourier->sine_coefficients());
    if (fourier->full_pose()) {
      const CurveOrientation& o = fourier->orientation();
      f["orientation"] = {{"mean", quats({o.mean}).front()},
                          {"gain", o.gain},
                          {"a", points(o.a)},
                          {"b", points(o.b)}};
    }
    j["fourier"] = f;
  } else if (const auto* stroke = dynamic_cast<const StrokeMotion*>(&motion)) {
    j["method"] = "stroke";
    j["duration"] = stroke->duration();
    j["stroke"] = {{"gain", stroke->gain()}};
    if (stroke->full_pose()) j["stroke"]["orientation_gain"] = stroke->orientation_gain();
  } else {
    throw std::invalid_argument(
        "SaveMotionModel: only learned, Fourier and stroke motions have a file form");
  }
  j["reference"] = ref;
  if (!training_json.empty()) j["training"] = Json::parse(training_json);
  std::string error;
  if (!WriteFileChecked(stem.string() + ".json", j.dump(1) + "\n", error))
    throw std::runtime_error(error);
}

}  // namespace rtlplan::ds
