// Closed-loop runs from Python: scenarios, whole runs and their verdicts, sessions
// ticked by the caller (observations overridden and events sent between ticks, the
// dashboard's commands), and the log as a numpy structured array.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "helpers.h"
#include "rtlplan/runtime/events.h"
#include "rtlplan/runtime/recording.h"
#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/runtime/scenario.h"
#include "rtlplan/sim/scene_world.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/planner.h"
#ifdef RTLPLAN_HAVE_DDS
#include "rtlplan/bridge/bridge.h"
#endif

namespace rtlplan::python {

/// One row of the log as numpy holds it (fields as runner.h's LogRecord, SI units); the
/// array's rows hold the names after it (LogDtype).
struct LogRow {
  double t;
  double q[7];
  double x[3];
  double x_ref_dot[3];
  double target[3];
  std::int32_t behaviour;  // index into .behaviours; -1 hold
  std::uint32_t state, state_set;
  std::uint64_t sigma_u;  // bit i: observation i
  double barrier, stl_barrier, lyapunov, eta, contact_force;
  std::uint8_t plan_status, qp_status;
  bool blending;
  double orientation_error;  // rad
};

namespace {

// A name as numpy's 'U' fields hold it: UCS-4, native (little-endian) order.
std::string Ucs4(const std::string& name) {
  return Text(name).attr("encode")("utf-32-le").cast<std::string>();
}

// The log as a numpy structured array: LogRow's fields (the CSV's numbers), then what
// the CSV and the recordings write as names: `behaviour_name` (the CSV's `behaviour`:
// the behaviour's name, "hold"), `status` (the plan status's name, the recordings'
// `status`) and `sigma` (one bool per observation, by name: the recordings' `sigma`).
py::array Log(const std::vector<runtime::LogRecord>& log,
              const std::vector<std::string>& behaviours,
              const std::vector<std::string>& observations) {
  std::vector<std::string> names{Ucs4("hold")};  // names[b + 1]
  for (const std::string& b : behaviours) names.push_back(Ucs4(b));
  std::size_t name_chars = 1;
  for (const std::string& n : names) name_chars = std::max(name_chars, n.size() / 4);
  std::vector<std::string> statuses;
  std::size_t status_chars = 1;
  for (int k = 0; k <= static_cast<int>(task::PlanStatus::kRejected); ++k) {
    statuses.push_back(Ucs4(task::PlanStatusName(static_cast<task::PlanStatus>(k))));
    status_chars = std::max(status_chars, statuses.back().size() / 4);
  }

  // The layout: LogRow at 0, then the names (4-byte code points), then the bools.
  static_assert(sizeof(LogRow) % 4 == 0);
  const std::size_t name_at = sizeof(LogRow);
  const std::size_t status_at = name_at + 4 * name_chars;
  const std::size_t sigma_at = status_at + 4 * status_chars;
  const std::size_t itemsize = (sigma_at + observations.size() + 7) / 8 * 8;
  const py::object dtype = py::module_::import("numpy").attr("dtype");
  py::list sigma_names, sigma_formats, sigma_offsets;
  for (std::size_t k = 0; k < observations.size(); ++k) {
    sigma_names.append(Text(observations[k]));
    sigma_formats.append("?");
    sigma_offsets.append(k);
  }
  const py::object sigma = dtype(
      py::dict(py::arg("names") = sigma_names, py::arg("formats") = sigma_formats,
               py::arg("offsets") = sigma_offsets, py::arg("itemsize") = observations.size()));
  const py::dtype base = py::dtype::of<LogRow>();
  py::list field_names, formats, offsets;
  const py::dict fields = base.attr("fields");
  for (const py::handle n : base.attr("names")) {
    const py::tuple f = fields[n];
    field_names.append(n);
    formats.append(f[0]);
    offsets.append(f[1]);
  }
  field_names.append("behaviour_name");
  formats.append("<U" + std::to_string(name_chars));
  offsets.append(name_at);
  field_names.append("status");
  formats.append("<U" + std::to_string(status_chars));
  offsets.append(status_at);
  field_names.append("sigma");
  formats.append(sigma);
  offsets.append(sigma_at);
  const py::dtype row_type =
      dtype(py::dict(py::arg("names") = field_names, py::arg("formats") = formats,
                     py::arg("offsets") = offsets, py::arg("itemsize") = itemsize))
          .cast<py::dtype>();

  py::array out(row_type, py::array::ShapeContainer{static_cast<py::ssize_t>(log.size())});
  char* rows = static_cast<char*>(out.mutable_data());
  std::memset(rows, 0, log.size() * itemsize);
  for (std::size_t i = 0; i < log.size(); ++i) {
    const runtime::LogRecord& r = log[i];
    LogRow o{};
    o.t = r.t;
    for (int j = 0; j < 7; ++j) o.q[j] = r.q[j];
    for (int a = 0; a < 3; ++a) {
      o.x[a] = r.x[a];
      o.x_ref_dot[a] = r.x_ref_dot[a];
      o.target[a] = r.target[a];
    }
    o.behaviour = r.behaviour;
    o.state = r.state;
    o.state_set = r.state_set;
    o.sigma_u = r.sigma_u;
    o.barrier = r.barrier;
    o.stl_barrier = r.stl_barrier;
    o.lyapunov = r.lyapunov;
    o.eta = r.eta;
    o.contact_force = r.contact_force;
    o.plan_status = r.plan_status;
    o.qp_status = r.qp_status;
    o.blending = r.blending;
    o.orientation_error = r.orientation_error;
    char* row = rows + i * itemsize;
    std::memcpy(row, &o, sizeof o);
    const std::size_t b =
        r.behaviour >= 0 && static_cast<std::size_t>(r.behaviour) < behaviours.size()
            ? static_cast<std::size_t>(r.behaviour) + 1
            : 0;
    std::memcpy(row + name_at, names[b].data(), names[b].size());
    if (r.plan_status < statuses.size())
      std::memcpy(row + status_at, statuses[r.plan_status].data(), statuses[r.plan_status].size());
    for (std::size_t k = 0; k < observations.size(); ++k)
      row[sigma_at + k] = static_cast<char>((r.sigma_u >> k) & 1u);
  }
  return out;
}

py::object NameOrNone(const std::vector<std::string>& names, int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= names.size()) return py::none();
  return py::str(names[static_cast<std::size_t>(i)]);
}

py::dict ObservationsDict(const std::vector<std::string>& names, std::uint64_t sigma) {
  py::dict d;
  for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = ((sigma >> i) & 1u) != 0;
  return d;
}

py::object JsonValue(const std::string& json) {
  return py::module_::import("json").attr("loads")(json);
}

py::array_t<double> Array(const double* v, py::ssize_t n) {
  py::array_t<double> a(n);
  for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = v[i];
  return a;
}

struct PyRun {
  std::shared_ptr<const runtime::RunResult> r;
};

// --- Scenarios ---------------------------------------------------------------------

struct PyScenario {
  runtime::Scenario s;

  // A copy with what the caller overrides; the random events redrawn as `rtlplan run`
  // redraws them.
  runtime::Scenario With(const std::optional<std::string>& plant, std::optional<std::int64_t> seed,
                         std::optional<double> duration) const {
    runtime::Scenario out = s;
    if (plant) {
      if (*plant != "kinematic" && *plant != "mujoco")
        RaiseMessage("plant must be 'kinematic' or 'mujoco', got '" + *plant + "'");
      out.plant = *plant;
    }
    if (duration) {
      if (!(std::isfinite(*duration) && *duration >= 1e-3 &&
            *duration <= runtime::Scenario::kMaxDuration))
        RaiseMessage("duration must lie in [0.001, 3600] s");
      out.duration = *duration;
    }
    if (seed) {
      if (*seed < 0) RaiseMessage("seed must be >= 0");
      out.random.seed = static_cast<std::uint64_t>(*seed);
    }
    if (seed || duration) runtime::DrawEvents(out);
    return out;
  }
};

// `overrides={KEY.PATH: value}` as the command line's --set KEY.PATH=VALUE: each value
// written as JSON (a YAML flow value), a str taken as the YAML text itself.
RTLPLAN_PY_HINT(OverridesArg, "dict[str, typing.Any] | None");
RTLPLAN_PY_HINT(ObservationValue, "bool | None");

std::vector<yaml::YamlOverride> Overrides(const py::object& given) {
  std::vector<yaml::YamlOverride> out;
  if (given.is_none()) return out;
  if (!py::isinstance<py::dict>(given))
    RaiseMessage("overrides must be a dict {'random.push': 3, 'scene:...': value}");
  const py::dict d = given.cast<py::dict>();
  if (d.size() > yaml::YamlOverride::kMaxCount)
    RaiseMessage("at most " + std::to_string(yaml::YamlOverride::kMaxCount) + " overrides");
  const py::object dumps = py::module_::import("json").attr("dumps");
  std::vector<Diagnostic> bad;
  for (const auto& [k, v] : d) {
    if (!PyUnicode_Check(k.ptr())) RaiseMessage("overrides: keys must be str (KEY.PATH)");
    const std::string key = Utf8(k, "an override's key");
    std::string value;
    if (PyUnicode_Check(v.ptr())) {
      value = Utf8(v, "the override of '" + key + "'");
    } else {
      py::object text;
      try {
        text = dumps(v, py::arg("allow_nan") = false);
      } catch (const py::error_already_set&) {
        RaiseMessage("the override of '" + key +
                     "' must be a str, a finite number, a bool, or a list or dict of them");
      }
      value = Utf8(text, "an override");
    }
    if (auto o = yaml::ParseOverride(key + "=" + value, bad)) out.push_back(std::move(*o));
  }
  if (!bad.empty()) Raise(bad, "", true);
  return out;
}

Result<runtime::Scenario> LoadScenarioArg(const PathLike& path, const OverridesArg& overrides) {
  const std::vector<yaml::YamlOverride> o = Overrides(overrides.value);
  return runtime::LoadScenarioFile(PathArg(path.value), o);
}

std::unique_ptr<runtime::Runner> MakeRunner(const runtime::Scenario& s) {
  auto runner = runtime::Runner::Create(s);
  if (!runner.ok()) Raise(runner.diagnostics(), "", true);
  return std::move(runner).value();
}

PyRun RunScenario(const PyScenario& sc, const std::optional<std::string>& plant,
                  std::optional<std::int64_t> seed, std::optional<double> duration,
                  const OptionalPath& record) {
  const std::unique_ptr<runtime::Runner> runner = MakeRunner(sc.With(plant, seed, duration));
  const std::string path = record.value.is_none() ? std::string() : PathArg(record.value);
  auto result = std::make_shared<runtime::RunResult>();
  {
    py::gil_scoped_release release;
    // With `record`, the recording `rtlplan serve --replay` shows (the same run).
    *result = path.empty() ? runner->Run() : runtime::RecordRun(*runner, path);
  }
  return PyRun{std::move(result)};
}

// --- Sessions ----------------------------------------------------------------------

// An event's fields in a Python dict, in the scenario files' vocabulary; the first
// mistake is kept.
// A numpy real scalar (float64, int32, ...): taken like a float; complex ones are not.
bool IsNumpyReal(const py::handle& v) {
  const std::string_view type = Py_TYPE(v.ptr())->tp_name;
  return type.starts_with("numpy.") && (type.find("float") != std::string_view::npos ||
                                        type.find("int") != std::string_view::npos);
}

class DictEventFields final : public runtime::EventFields {
 public:
  explicit DictEventFields(const py::dict& d) : d_(d) {}
  std::vector<std::string> Keys() const override {
    std::vector<std::string> out;
    for (const auto& [k, v] : d_) {
      if (!PyUnicode_Check(k.ptr())) RaiseMessage("event: keys must be strings");
      out.push_back(Utf8(k, "event: a key"));
    }
    return out;
  }
  bool Has(const std::string& key) const override { return d_.contains(py::str(key)); }
  std::optional<std::string> String(const std::string& key) override {
    const py::object v = d_[py::str(key)];
    if (!py::isinstance<py::str>(v) || py::len(v) > 128) {
      Error(key, "'" + key + "' must be a name (a string of at most 128 bytes)");
      return std::nullopt;
    }
    std::string text = Utf8(v, "'" + key + "'");
    if (text.size() > 128) {
      Error(key, "'" + key + "' must be a name (a string of at most 128 bytes)");
      return std::nullopt;
    }
    return text;
  }
  std::optional<double> Number(const std::string& key, double lo, double hi) override {
    double v = 0;
    if (!AsNumber(d_[py::str(key)], v) || v < lo || v > hi) {
      Error(key, Range(key, lo, hi, "must be a number"));
      return std::nullopt;
    }
    return v;
  }
  std::optional<std::vector<double>> Numbers(const std::string& key, std::size_t size, double lo,
                                             double hi) override {
    const py::object v = d_[py::str(key)];
    const std::string what = "must be a list of " + std::to_string(size) + " numbers";
    if (py::isinstance<py::str>(v) || !py::isinstance<py::sequence>(v) || py::len(v) != size) {
      Error(key, Range(key, lo, hi, what));
      return std::nullopt;
    }
    // Exactly `size` items, each owned while it is read (a sequence may make them on
    // demand, and may change its length meanwhile).
    const auto seq = v.cast<py::sequence>();
    std::vector<double> out;
    for (std::size_t i = 0; i < size; ++i) {
      py::object item;
      try {
        item = seq[i];
      } catch (py::error_already_set&) {
        Error(key, Range(key, lo, hi, what));
        return std::nullopt;
      }
      double x = 0;
      if (!AsNumber(item, x) || x < lo || x > hi) {
        Error(key, Range(key, lo, hi, what));
        return std::nullopt;
      }
      out.push_back(x);
    }
    return out;
  }
  std::optional<bool> Bool(const std::string& key) override {
    const py::object v = d_[py::str(key)];
    if (!py::isinstance<py::bool_>(v)) {
      Error(key, "'" + key + "' must be True or False");
      return std::nullopt;
    }
    return v.cast<bool>();
  }
  void Error(const std::string&, const std::string& message) override {
    if (message_.empty()) message_ = message;
  }
  const std::string& message() const noexcept { return message_; }

 private:
  static bool AsNumber(const py::handle v, double& out) {
    if (py::isinstance<py::bool_>(v) ||
        !(PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr()) || IsNumpyReal(v)))
      return false;
    const double x = PyFloat_AsDouble(v.ptr());
    if (x == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      return false;
    }
    out = x;
    return std::isfinite(x);
  }
  static std::string Range(const std::string& key, double lo, double hi, const std::string& what) {
    return "'" + key + "' " + what + " in [" + py::repr(py::float_(lo)).cast<std::string>() + ", " +
           py::repr(py::float_(hi)).cast<std::string>() + "]";
  }

  const py::dict& d_;
  std::string message_;
};

class PySession {
 public:
  explicit PySession(const runtime::Scenario& s)
      : runner_(MakeRunner(s)),
        session_(runner_->Start()),
        checker_(sim::MakeSceneWorld(runner_->scenario().scene)) {
    const spec::Spec& sp = runner_->spec();
    for (const auto& o : sp.observations) observations_.push_back(o.name);
    for (const auto& b : sp.behaviours) behaviours_.push_back(b.name);
    name_ = s.name;
    duration_ = s.duration;
  }

  long Tick(long n) {
    if (n < 0) RaiseMessage("tick(n): n must be >= 0");
    long done = 0;
    bool spent = false;
    if (n > 200) {
      // Without the GIL while it runs, and holding the lock only then: a thread waiting
      // for the lock with the GIL gets it before this one needs the GIL back.
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(busy_);
      spent = !session_;
      for (; !spent && done < n && !session_->finished(); ++done) session_->Tick();
    } else {
      const std::unique_lock<std::mutex> lock = Lock();
      spent = !session_;
      for (; !spent && done < n && !session_->finished(); ++done) session_->Tick();
    }
    if (spent) RaiseMessage("the session has finished: finish() was called");
    return done;
  }

  void Observe(const std::string& name, const ObservationValue& given) {
    // The value as the planner takes them: True, False (numpy's too), or None.
    const py::object& value = given.value;
    const std::optional<bool> b = AsBool(value);
    if (!b && !value.is_none())
      RaiseMessage("observe: the value of '" + name + "' must be True, False or None");
    const int v = b ? (*b ? 1 : 0) : -1;
    const int i = runner_->spec().ObservationIndex(name);  // the spec never changes
    if (i < 0) RaiseMessage("'" + name + "' is not an observation of the spec");
    runtime::LiveCommand c;
    c.kind = runtime::LiveCommand::Kind::kOverride;
    c.observation = i;
    c.value = v;
    const std::unique_lock<std::mutex> lock = Lock();
    Live();
    Push(c);
  }

  void Event(const py::dict& fields) {
    // Decoded before the lock is taken: reading the caller's values may run the
    // caller's code, which may call this session again. The checker is not the loop's.
    DictEventFields f(fields);
    runtime::LiveCommand c;
    c.kind = runtime::LiveCommand::Kind::kEvent;
    if (!runtime::DecodeEvent(f, *checker_, c.event)) RaiseMessage("event: " + f.message());
    const std::unique_lock<std::mutex> lock = Lock();
    Live();
    Push(c);
  }

  py::dict State() const {
    const std::unique_lock<std::mutex> lock = Lock();
    Live();
    const runtime::Snapshot s = session_->Look();
    py::dict d;
    d["t"] = s.t;
    d["q"] = Array(s.q.data(), 7);
    d["x"] = Array(s.x.data(), 3);
    d["x_ref_dot"] = Array(s.x_ref_dot.data(), 3);
    d["target"] = Array(s.target.data(), 3);
    d["speed"] = s.speed;
    d["contact_force"] = s.contact_force;
    d["behaviour"] = NameOrNone(behaviours_, s.behaviour);
    d["status"] = task::PlanStatusName(static_cast<task::PlanStatus>(s.plan_status));
    d["state"] = s.state;
    d["next_state"] = s.next_state;
    d["state_set"] = s.state_set;
    d["observations"] = ObservationsDict(observations_, session_->Observations());
    std::vector<std::string> overridden;
    for (std::size_t i = 0; i < observations_.size(); ++i)
      if ((s.override_mask >> i) & 1u) overridden.push_back(observations_[i]);
    d["overridden"] = overridden;
    d["barrier"] = s.barrier;
    d["stl_barrier"] = s.stl_barrier;
    d["lyapunov"] = s.lyapunov;
    d["eta"] = s.eta;
    // What the recorder has judged so far (the spec itself is judged by finish()).
    const runtime::RunResult& r = session_->result();
    py::dict so_far;
    so_far["reaches_met"] = r.reaches_met();
    so_far["reaches_judged"] = r.reaches_judged();
    so_far["switches"] = r.switches.size();
    so_far["min_barrier"] = r.min_barrier;
    so_far["min_person_distance"] = r.min_person_distance;
    so_far["deadlock_ticks"] = r.deadlock_ticks;
    so_far["rejected_ticks"] = r.rejected_ticks;
    d["so_far"] = so_far;
    return d;
  }

  py::array LogSoFar() const {
    const std::unique_lock<std::mutex> lock = Lock();
    Live();
    return Log(session_->result().log, behaviours_, observations_);
  }

  // <rtlplan.Session kitchen: t = 1.25 s of 30 s, scoop (ok)>
  std::string Repr() const {
    const std::unique_lock<std::mutex> lock = Lock();
    std::string s = "<rtlplan.Session " + name_ + ": ";
    if (!session_) return s + "finished, judged by finish()>";
    const runtime::Snapshot now = session_->Look();
    const std::string behaviour =
        now.behaviour >= 0 && static_cast<std::size_t>(now.behaviour) < behaviours_.size()
            ? behaviours_[static_cast<std::size_t>(now.behaviour)]
            : std::string("hold");
    return s + "t = " + Short(session_->time()) + " s of " + Short(duration_) + " s, " + behaviour +
           " (" + task::PlanStatusName(static_cast<task::PlanStatus>(now.plan_status)) + ")" +
           (session_->finished() ? ", at its end" : "") + ">";
  }

  PyRun Finish() {
    const std::unique_lock<std::mutex> lock = Lock();
    Live();
    auto result = std::make_shared<runtime::RunResult>(session_->Finish());
    session_.reset();
    return PyRun{std::move(result)};
  }

  bool finished() const {
    const std::unique_lock<std::mutex> lock = Lock();
    return !session_ || session_->finished();
  }
  double time() const {
    const std::unique_lock<std::mutex> lock = Lock();
    Live();
    return session_->time();
  }
  const std::vector<std::string>& observations() const { return observations_; }
  const std::vector<std::string>& behaviours() const { return behaviours_; }

 private:
  // The lock, waited for without the GIL (a long tick holds it without the GIL too).
  std::unique_lock<std::mutex> Lock() const {
    std::unique_lock<std::mutex> lock(busy_, std::defer_lock);
    if (!lock.try_lock()) {
      py::gil_scoped_release release;
      lock.lock();
    }
    return lock;
  }
  void Live() const {
    if (!session_) RaiseMessage("the session has finished: finish() was called");
  }
  void Push(const runtime::LiveCommand& c) {
    // The queue is drained every tick; it fills only when a caller sends more than
    // it holds between two ticks.
    if (!session_->Push(c)) RaiseMessage("too many commands before the next tick: tick first");
  }

  // One call at a time: tick() runs without the GIL, and another thread may look.
  mutable std::mutex busy_;
  std::unique_ptr<runtime::Runner> runner_;    // outlives the session, which refers to it
  std::unique_ptr<runtime::Session> session_;  // null once finished
  std::unique_ptr<sim::World> checker_;        // validates events apart from the loop's world
  std::vector<std::string> observations_, behaviours_;
  std::string name_;     // the scenario's
  double duration_ = 0;  // s
};

}  // namespace

// The log's fields, for the docstrings that name them.
constexpr const char* kLogDoc = R"doc(
The fields are the CSV log's columns (docs/formats.md §7), SI units: ``t`` (s), ``q``
(rad, 7), ``x`` (m, 3: the CSV's ``x, y, z``), ``x_ref_dot`` (m/s, 3: ``xd_ref`` …),
``target`` (m, 3: ``x_star`` …), ``behaviour_name`` (the CSV's ``behaviour``: the running
behaviour's name, ``'hold'``), ``state``, ``state_set`` (its size), ``sigma`` (one bool per
observation, by name: ``log["sigma"]["hot"]``), ``barrier`` (m or m²), ``stl_barrier``
(m²), ``lyapunov`` (m², the recordings' ``V``), ``eta`` (m²/s), ``contact_force`` (N),
``status`` (the plan status's name: ``'ok'``, ``'holding'``, ``'deadlock'``,
``'rejected'``), ``qp_status``, ``blending``, ``orientation_error`` (rad). The numbers
behind the names are there too: ``behaviour`` (an index into ``behaviours``, -1 for hold),
``sigma_u`` (bit i: observation i) and ``plan_status``.
)doc";

// --- The ROS 2 bridge ------------------------------------------------------------------

void BindBridge(py::module_& m) {
#ifdef RTLPLAN_HAVE_DDS
  const auto latency = [](const bridge::Latency& l) {
    py::dict d;
    d["p50_us"] = l.p50_us;
    d["p99_us"] = l.p99_us;
    d["max_us"] = l.max_us;
    d["count"] = l.count;
    return d;
  };
  m.def(
      "bridge",
      [latency](const PathLike& path, std::optional<double> duration,
                const OverridesArg& overrides) {
        Result<runtime::Scenario> r = LoadScenarioArg(path, overrides);
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        runtime::Scenario sc = std::move(r).value();
        if (duration) sc = PyScenario{sc}.With(std::nullopt, std::nullopt, duration);
        Result<bridge::BridgeRun> run = Result<bridge::BridgeRun>::Failure({});
        {
          py::gil_scoped_release release;
          run = bridge::RunBridge(sc);
        }
        if (!run.ok()) Raise(run.diagnostics(), "", true);
        const bridge::BridgeStats& st = run.value().stats;
        py::dict stats;
        stats["domain"] = st.domain;
        stats["states"] = st.states;
        stats["repeats"] = st.repeats;
        stats["commands"] = st.commands;
        stats["observations"] = st.observations;
        stats["events"] = st.events;
        stats["events_refused"] = st.events_refused;
        stats["refused"] = st.refused;
        stats["state_to_command"] = latency(st.state_to_command);
        stats["state_lost"] = st.state_lost;
        stats["lost"] = st.lost.empty() ? py::object(py::none()) : py::object(py::str(st.lost));
        auto result = std::make_shared<runtime::RunResult>(std::move(run.value().result));
        return py::make_tuple(PyRun{std::move(result)}, stats);
      },
      py::arg("scenario"), py::arg("duration") = py::none(), py::arg("overrides") = py::none(),
      R"doc(Runs a scenario's planners against a robot over DDS, as ``rtlplan bridge`` does
(docs/bridge.md): its ``bridge:`` section names the topics, the domain and the discovery.

Parameters
----------
scenario : str, bytes or os.PathLike
    The scenario's YAML file.
duration : float, optional
    s, in [0.001, 3600]; the scenario's when None.
overrides : dict of str to object, optional
    As for :func:`run`, e.g. ``{"bridge.domain": 7}``.

Returns
-------
tuple of (RunResult, dict)
    The run, and what crossed the wire: states, commands, observations and events taken,
    the state-to-command latency (``p50_us``, ``p99_us``, ``max_us``), and whether the
    robot's state was lost (``lost``: why).

Raises
------
rtlplan.Error
    A mistake in the files, or no robot state within the startup timeout.
)doc");
  m.def(
      "sim_robot",
      [latency](const PathLike& path, bool lockstep, double rate, double idle, double wait,
                std::optional<double> duration, const OverridesArg& overrides) {
        Result<runtime::Scenario> r = LoadScenarioArg(path, overrides);
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        bridge::SimRobotOptions o;
        o.lockstep = lockstep;
        o.rate = rate;
        o.idle = idle;
        o.wait_for_bridge = wait;
        o.duration = duration.value_or(0.0);
        Result<bridge::SimRobotStats> run = Result<bridge::SimRobotStats>::Failure({});
        {
          py::gil_scoped_release release;
          run = bridge::RunSimRobot(r.value(), o);
        }
        if (!run.ok()) Raise(run.diagnostics(), "", true);
        const bridge::SimRobotStats& st = run.value();
        py::dict d;
        d["steps"] = st.steps;
        d["commands"] = st.commands;
        d["stale_commands"] = st.stale_commands;
        d["resent_states"] = st.resent_states;
        d["round_trip"] = latency(st.round_trip);
        d["ended_at"] = st.ended_at;
        d["ended"] = st.ended;
        return d;
      },
      py::arg("scenario"), py::arg("lockstep") = false, py::arg("rate") = 1000.0,
      py::arg("idle") = 2.0, py::arg("wait") = 30.0, py::arg("duration") = py::none(),
      py::arg("overrides") = py::none(),
      R"doc(The scenario's plant and world behind the bridge's topics, as ``rtlplan sim-robot
--dds`` (docs/bridge.md §5): until the bridge stops commanding or the robot's time is up.

Parameters
----------
scenario : str, bytes or os.PathLike
    The scenario's YAML file (its ``bridge:`` section names the topics).
lockstep : bool
    Each step waits for the command that answers the last state (deterministic); else
    free-running at ``rate``.
rate : float
    Hz of the free-running plant, in [10, 5000].
idle : float
    s without a command, once commands came, after which it stops.
wait : float
    s to wait for the first command.
duration : float, optional
    s of robot time; twice the scenario's + 2 idle + 1 s when None.
overrides : dict of str to object, optional
    As for :func:`run`, e.g. ``{"bridge.domain": 7}``.

Returns
-------
dict
    steps, commands, stale_commands, resent_states, round_trip (p50_us, p99_us, max_us),
    ended_at (s), ended (why).
)doc");
  m.def(
      "bridge_topics",
      [](const PathLike& path, const OverridesArg& overrides) {
        Result<runtime::Scenario> r = LoadScenarioArg(path, overrides);
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        const std::unique_ptr<runtime::Runner> runner = MakeRunner(r.value());
        std::vector<std::string> observations;
        for (const auto& o : runner->spec().observations) observations.push_back(o.name);
        py::list out;
        for (const bridge::Endpoint& e : bridge::Endpoints(r.value(), observations)) {
          py::dict d;
          d["ros_topic"] = e.ros_topic;
          d["dds_topic"] = e.dds_topic;
          d["ros_type"] = e.ros_type;
          d["dds_type"] = e.dds_type;
          d["direction"] = e.rtlplan_writes ? "out" : "in";
          d["reliability"] = e.reliable ? "reliable" : "best_effort";
          d["depth"] = e.depth;
          d["what"] = e.what;
          out.append(d);
        }
        return out;
      },
      py::arg("scenario"), py::arg("overrides") = py::none(),
      R"doc(The topics a bridged run of the scenario reads ('in') and writes ('out'), as a
ROS 2 node would name them: ``ros_topic`` and ``ros_type`` for rclpy
(``geometry_msgs/msg/TwistStamped``), ``dds_topic`` and ``dds_type`` as they are on the
wire, the reliability and the history depth to match.

Parameters
----------
scenario : str, bytes or os.PathLike
    The scenario's YAML file.
overrides : dict of str to object, optional
    As for :func:`run`, e.g. ``{"bridge.topics.twist": "/cmd_vel"}``.

Returns
-------
list of dict
)doc");
#else
  (void)m;
#endif
}

void BindRuns(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(LogRow, t, q, x, x_ref_dot, target, behaviour, state, state_set, sigma_u,
                       barrier, stl_barrier, lyapunov, eta, contact_force, plan_status, qp_status,
                       blending, orientation_error);

  // Made first, so that every signature names them (Scenario.session returns a Session).
  py::class_<PyRun> run_type(m, "RunResult",
                             R"doc(A closed-loop run and its verdicts (``rtlplan run``).

True when every verdict holds (``rtlplan run``'s exit status 0). Made by :func:`run`,
:meth:`Scenario.run` and :meth:`Session.finish`; :meth:`to_pandas` gives its log as a
DataFrame with the CSV's columns.
)doc");
  py::class_<PyScenario> scenario_type(
      m, "Scenario",
      R"doc(A closed-loop scenario file: spec, scene, motions, events.

Read with :meth:`Scenario.load`; :meth:`run` runs the whole episode, :meth:`session`
gives one to tick from Python.
)doc");
  py::class_<PySession> session_type(
      m, "Session", R"doc(An episode ticked by the caller (:meth:`Scenario.session`).

One :meth:`tick` is one 1 ms step of the loop; the planner runs every fifth. Between
ticks, :meth:`observe` overrides an observation and :meth:`event` sends a world event;
:meth:`state` says where everything is, :meth:`finish` judges the run.
)doc");

  run_type
      .def_property_readonly(
          "verdicts",
          [](const PyRun& r) {
            py::dict out;
            for (const runtime::Verdict& v : r.r->Verdicts()) {
              py::dict d;
              d["holds"] = v.holds;
              d["detail"] = v.detail;
              d["margin"] = v.margin ? py::cast(*v.margin) : py::object(py::none());
              d["unit"] = v.unit;
              out[py::str(v.name)] = d;
            }
            return out;
          },
          "dict of str to dict: per verdict, in the order the report prints them, "
          "``{'holds': bool, 'detail': str (the figures), 'margin': float or None (the figure "
          "behind it, in 'unit'; negative when it fails; None for the spec), 'unit': str}``")
      .def_property_readonly(
          "all_hold", [](const PyRun& r) { return r.r->all_hold(); },
          "bool: every verdict holds (rtlplan run's exit status 0)")
      .def_property_readonly(
          "satisfied", [](const PyRun& r) { return r.r->satisfied(); },
          "bool: the spec holds on the run's word and its planned continuation")
      .def_property_readonly(
          "duration", [](const PyRun& r) { return r.r->duration; }, "float: s, simulated")
      .def_property_readonly(
          "plant", [](const PyRun& r) { return r.r->plant; }, "str: 'kinematic' or 'mujoco'")
      .def_property_readonly(
          "behaviours", [](const PyRun& r) { return r.r->behaviours; },
          "list of str: the spec's behaviours (``log['behaviour']`` indexes them)")
      .def_property_readonly(
          "observations", [](const PyRun& r) { return r.r->observations; },
          "list of str: the spec's observations (bit i of ``log['sigma_u']``)")
      .def_property_readonly(
          "switches",
          [](const PyRun& r) {
            std::vector<py::tuple> out;
            for (const auto& [t, b] : r.r->switches)
              out.push_back(py::make_tuple(t, NameOrNone(r.r->behaviours, b)));
            return out;
          },
          "list of (float, str or None): (t in s, the behaviour's name, None for hold) at every "
          "change")
      .def_property_readonly(
          "word",
          [](const PyRun& r) {
            std::vector<py::tuple> out;
            for (std::size_t i = 0; i < r.r->letters.size(); ++i) {
              const auto& [sigma, b] = r.r->letters[i];
              out.push_back(py::make_tuple(r.r->letter_times[i],
                                           ObservationsDict(r.r->observations, sigma),
                                           NameOrNone(r.r->behaviours, b)));
            }
            return out;
          },
          "list of (float, dict of str to bool, str or None): the run's word, (t in s, the "
          "observations, the behaviour) per letter, a held reach being one")
      .def_property_readonly(
          "reaches",
          [](const PyRun& r) {
            std::vector<py::dict> out;
            for (const runtime::ReachEpisode& e : r.r->reaches) {
              py::dict d;
              d["behaviour"] = NameOrNone(r.r->behaviours, e.behaviour);
              d["target"] = e.target;
              d["start"] = e.start;
              d["deadline"] = e.deadline;
              d["epsilon"] = e.epsilon;
              d["reached_at"] = e.reached_at >= 0 ? py::cast(e.reached_at) : py::object(py::none());
              d["met"] = e.met();
              d["judged"] = e.judged();
              d["interrupted"] = e.interrupted;
              d["min_distance"] = e.min_distance;
              if (e.stuck_at >= 0) {
                d["stuck"] = py::dict(
                    py::arg("at") = e.stuck_at, py::arg("distance") = e.stuck_distance,
                    py::arg("by") =
                        e.stuck_by >= 0 &&
                                static_cast<std::size_t>(e.stuck_by) < r.r->obstacle_names.size()
                            ? py::cast(r.r->obstacle_names[static_cast<std::size_t>(e.stuck_by)])
                        : e.stuck_by == runtime::ReachEpisode::kWorkspace ? py::cast("workspace")
                                                                          : py::object(py::none()),
                    py::arg("clearance") = e.stuck_clearance);
              } else {
                d["stuck"] = py::none();
              }
              out.push_back(d);
            }
            return out;
          },
          "list of dict: every reach instance, judged by its own epsilon and t*: 'behaviour', "
          "'target', 'start' and 'deadline' (s), 'epsilon' (m), 'reached_at' (s, None: not "
          "reached), 'met', 'judged', 'interrupted', 'min_distance' (m), 'stuck' (None, or "
          "'at' in s, 'distance' in m, 'by' the barrier's name, 'clearance' in m)")
      .def_property_readonly(
          "events",
          [](const PyRun& r) {
            py::list out;
            for (std::size_t i = 0; i < r.r->events.size(); ++i) {
              py::object e = JsonValue(runtime::EventJson(r.r->events[i]));
              const char* why = i < r.r->event_effect.size() ? r.r->event_effect[i] : nullptr;
              if (why != nullptr) e["no_effect"] = std::string(why);
              out.append(e);
            }
            return JsonList{out};
          },
          "list of dict: the world's events as applied, in order, in the scenario files' "
          "vocabulary; one that changed nothing has 'no_effect': the world's reason")
      .def_property_readonly(
          "switching",
          [](const PyRun& r) {
            const runtime::Switching& sw = r.r->switching;
            py::dict d;
            d["count"] = sw.count;
            d["most_in_a_second"] = sw.most_in_a_second;
            d["most_at"] = sw.most_at;
            d["shortest_back"] =
                sw.shortest_back ? py::cast(*sw.shortest_back) : py::object(py::none());
            d["switch_rate_limit"] = r.r->limits.switch_rate;
            d["dwell_limit"] = r.r->limits.dwell;
            return d;
          },
          "dict: how the run switched behaviours: 'count' (the switches after the first "
          "choice), 'most_in_a_second' (in any 1 s, from 'most_at', s), 'shortest_back' (s, the "
          "shortest stay switched straight back from; None: never), and the scenario's limits "
          "'switch_rate_limit' (per s) and 'dwell_limit' (s)")
      .def_property_readonly(
          "notes", [](const PyRun& r) { return runtime::RunNotes(*r.r); },
          "str: what to know before the verdicts: a run cut short, events that changed "
          "nothing")
      .def_property_readonly(
          "min_barrier", [](const PyRun& r) { return r.r->min_barrier; },
          "float: the smallest safety barrier B(x) over the run (m or m²)")
      .def_property_readonly(
          "figures",
          [](const PyRun& r) {
            const runtime::RunResult& x = *r.r;
            auto some = [](double v) { return v < 1e299 ? py::cast(v) : py::object(py::none()); };
            py::dict d;
            d["min_barrier"] = some(x.min_barrier);
            d["min_barrier_controller"] = some(x.min_barrier_controller);
            d["min_person_distance"] = some(x.min_person_distance);
            d["min_person_clearance"] = some(x.min_person_clearance);
            d["deadlock_ticks"] = x.deadlock_ticks;
            d["rejected_ticks"] = x.rejected_ticks;
            d["qp_infeasible"] = x.qp_infeasible;
            d["qp_relaxed"] = x.qp_relaxed;
            d["watchdog_trips"] = x.watchdog_trips;
            d["switches"] = x.switching.count;
            d["most_switches_in_a_second"] = x.switching.most_in_a_second;
            return d;
          },
          "dict: the figures behind the verdicts: 'min_barrier' (B(x), all) and "
          "'min_barrier_controller' (under the controller alone), 'min_person_distance' and "
          "'min_person_clearance' (m; beyond the margin; None without people), "
          "'deadlock_ticks', 'rejected_ticks', 'qp_infeasible', 'qp_relaxed', "
          "'watchdog_trips', 'switches', 'most_switches_in_a_second'")
      .def_property_readonly(
          "wall_seconds", [](const PyRun& r) { return r.r->wall_seconds; },
          "float: s of wall time the run took")
      .def_property_readonly(
          "tick_us",
          [](const PyRun& r) { return py::make_tuple(r.r->timing.p50_us, r.r->timing.p99_us); },
          "(float, float): the controller's compute per 1 ms tick, (median, p99) in µs")
      .def_property_readonly(
          "timing",
          [](const PyRun& r) {
            const runtime::LoopTiming& t = r.r->timing;
            py::dict d;
            d["median_us"] = t.p50_us;
            d["p99_us"] = t.p99_us;
            d["max_us"] = t.max_us;
            d["max_at"] = t.max_at;
            d["max_cause"] = runtime::TickCauseName(t.max_cause);
            d["first_us"] = t.first_us;
            d["over_period"] = t.over_period;
            d["slow"] = t.slow;
            d["involuntary_switches"] = t.involuntary_switches;
            d["page_faults"] = t.page_faults;
            d["explain"] = t.Explain();
            return d;
          },
          "dict: the controller's time per 1 ms tick: 'median_us', 'p99_us', 'max_us' (µs), "
          "'max_at' (s) and 'max_cause', 'first_us' (the first tick, µs), 'over_period' (ticks "
          "over 1 ms), 'slow', 'involuntary_switches', 'page_faults', and 'explain' (one "
          "sentence on the max)")
      .def_property_readonly(
          "log", [](const PyRun& r) { return Log(r.r->log, r.r->behaviours, r.r->observations); },
          (std::string("numpy.ndarray: the log, a structured array, one row per 10 ms.\n") +
           kLogDoc)
              .c_str())
      .def("__bool__", [](const PyRun& r) { return r.r->all_hold(); })
      .def("__repr__", [](const PyRun& r) {
        return "<rtlplan.RunResult " + r.r->scenario_name + ": " + Short(r.r->duration) + " s, " +
               (r.r->all_hold() ? "every verdict holds" : "some verdicts FAIL") + ">";
      });

  scenario_type
      .def_static(
          "load",
          [](const PathLike& path, const OverridesArg& overrides) {
            Result<runtime::Scenario> r = LoadScenarioArg(path, overrides);
            if (!r.ok()) Raise(r.diagnostics(), "", true);
            return PyScenario{std::move(r).value()};
          },
          py::arg("path"), py::arg("overrides") = py::none(), R"doc(Reads a scenario file.

Parameters
----------
path : str, bytes or os.PathLike
    The scenario's YAML file (it names its spec and scene).
overrides : dict of str to object, optional
    Values set as ``rtlplan run --set KEY.PATH=VALUE`` sets them, e.g.
    ``{'random.push': 3, 'scene:observations.stain.latency': 0.1}``: each value written as
    JSON (a YAML flow value), a str taken as the YAML text itself.

Returns
-------
Scenario

Raises
------
rtlplan.Error
    The file, its spec or its scene cannot be read or is wrong; a bad override.
)doc")
      .def_property_readonly(
          "name", [](const PyScenario& s) { return s.s.name; }, "str: the scenario's name")
      .def_property_readonly(
          "duration", [](const PyScenario& s) { return s.s.duration; }, "float: s, simulated")
      .def_property_readonly(
          "plant", [](const PyScenario& s) { return s.s.plant; }, "str: 'kinematic' or 'mujoco'")
      .def_property_readonly(
          "seed", [](const PyScenario& s) { return s.s.random.seed; },
          "int: the seed of the random events")
      .def_property_readonly(
          "spec_path", [](const PyScenario& s) { return s.s.spec; }, "str: the spec's file")
      .def_property_readonly(
          "scene_path", [](const PyScenario& s) { return s.s.scene_path; }, "str: the scene's file")
      .def_property_readonly(
          "events",
          [](const PyScenario& s) {
            py::list out;
            for (const sim::WorldEvent& e : s.s.events)
              out.append(JsonValue(runtime::EventJson(e)));
            return JsonList{out};
          },
          "list of dict: the scripted and random events, sorted by time, in the scenario files' "
          "vocabulary")
      .def("run", &RunScenario, py::arg("plant") = py::none(), py::arg("seed") = py::none(),
           py::arg("duration") = py::none(), py::arg("record") = py::none(),
           R"doc(Runs the whole episode (``rtlplan run``); the GIL is released meanwhile.

Parameters
----------
plant : {'kinematic', 'mujoco'}, optional
    The plant; the scenario's when None.
seed : int, optional
    The seed of the random events (>= 0); they are drawn again with it.
duration : float, optional
    s, in [0.001, 3600]; the scenario's when None (the random events are drawn again).
record : str, bytes or os.PathLike, optional
    Also write the recording ``rtlplan serve --replay`` shows (JSON Lines).

Returns
-------
RunResult

Raises
------
rtlplan.Error
    A bad plant, seed or duration; a scenario whose parts cannot be built.
)doc")
      .def(
          "session",
          [](const PyScenario& s, const std::optional<std::string>& plant,
             std::optional<std::int64_t> seed, std::optional<double> duration) {
            return std::make_unique<PySession>(s.With(plant, seed, duration));
          },
          py::arg("plant") = py::none(), py::arg("seed") = py::none(),
          py::arg("duration") = py::none(), R"doc(An episode to tick from Python, at t = 0.

Parameters
----------
plant : {'kinematic', 'mujoco'}, optional
    The plant; the scenario's when None.
seed : int, optional
    The seed of the random events (>= 0).
duration : float, optional
    s, in [0.001, 3600]; the scenario's when None.

Returns
-------
Session
)doc")
      .def("__repr__", [](const PyScenario& s) {
        return "<rtlplan.Scenario " + s.s.name + ": " + Short(s.s.duration) + " s, " + s.s.plant +
               ", " + std::to_string(s.s.events.size()) +
               (s.s.events.size() == 1 ? " event>" : " events>");
      });

  session_type
      .def("tick", &PySession::Tick, py::arg("n") = 1,
           R"doc(Runs n ticks of 1 ms (fewer at the episode's end).

Over 200 ticks the GIL is released while they run.

Parameters
----------
n : int, default 1
    How many ticks, >= 0.

Returns
-------
int
    How many ran.

Raises
------
rtlplan.Error
    After :meth:`finish`.
)doc")
      .def("observe", &PySession::Observe, py::arg("name"), py::arg("value"),
           R"doc(Overrides an observation from the next tick on.

Parameters
----------
name : str
    An observation of the spec.
value : bool or None
    True or False (numpy's bools too); None gives the observation back to the world.

Raises
------
rtlplan.Error
    An observation the spec does not have, or a value that is not a bool or None.
)doc")
      .def("event", &PySession::Event, py::arg("event"),
           R"doc(Sends a world event, applied at the next tick.

Parameters
----------
event : dict of str to object
    The event in the scenario files' vocabulary, e.g. ``{'stain': [0.45, 0.25], 'on':
    'board'}`` (positions in m).

Raises
------
rtlplan.Error
    An event the scene cannot take (the first mistake in it).
)doc")
      .def("state", &PySession::State, R"doc(Where everything is now.

Returns
-------
dict
    't' (s), 'q' (rad, 7), 'x' (m, 3), 'x_ref_dot' (m/s, 3), 'target' (m, 3), 'speed'
    (m/s), 'contact_force' (N), 'behaviour' (its name, None for hold), 'status',
    'state', 'next_state', 'state_set' (its size), 'observations' (name to bool),
    'overridden' (names), 'barrier', 'stl_barrier', 'lyapunov' (m², the recordings'
    ``V``), 'eta', and 'so_far': what the recorder has judged up to now.
)doc")
      .def("finish", &PySession::Finish, R"doc(Judges the run so far; the session is spent after.

Returns
-------
RunResult
)doc")
      .def_property_readonly("log", &PySession::LogSoFar,
                             (std::string("numpy.ndarray: the log rows so far, as "
                                          ":attr:`RunResult.log`.\n") +
                              kLogDoc)
                                 .c_str())
      .def_property_readonly("time", &PySession::time, "float: s, simulated, since the start")
      .def_property_readonly("finished", &PySession::finished,
                             "bool: the episode is at its end (or finish() was called)")
      .def_property_readonly("observation_names", &PySession::observations,
                             "list of str: the spec's observations, in order")
      .def_property_readonly("behaviours", &PySession::behaviours,
                             "list of str: the spec's behaviours, in order")
      .def("__repr__", &PySession::Repr);

  m.def(
      "run",
      [](const PathLike& path, const std::optional<std::string>& plant,
         std::optional<std::int64_t> seed, std::optional<double> duration,
         const OptionalPath& record, const OverridesArg& overrides) {
        Result<runtime::Scenario> r = LoadScenarioArg(path, overrides);
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        return RunScenario(PyScenario{std::move(r).value()}, plant, seed, duration, record);
      },
      py::arg("scenario"), py::arg("plant") = py::none(), py::arg("seed") = py::none(),
      py::arg("duration") = py::none(), py::arg("record") = py::none(),
      py::arg("overrides") = py::none(),
      R"doc(Runs a scenario file: ``Scenario.load(scenario, overrides).run(...)``.

Parameters
----------
scenario : str, bytes or os.PathLike
    The scenario's YAML file.
plant : {'kinematic', 'mujoco'}, optional
    The plant; the scenario's when None.
seed : int, optional
    The seed of the random events (>= 0).
duration : float, optional
    s, in [0.001, 3600]; the scenario's when None.
record : str, bytes or os.PathLike, optional
    Also write the recording ``rtlplan serve --replay`` shows.
overrides : dict of str to object, optional
    Values set as ``rtlplan run --set`` sets them (see :meth:`Scenario.load`).

Returns
-------
RunResult

Raises
------
rtlplan.Error
    The scenario cannot be read, or an argument is out of range.
)doc");
  m.def(
      "read_recording",
      [](const PathLike& path) {
        const std::string file = PathArg(path.value);
        Result<runtime::Recording> r = [&] {
          py::gil_scoped_release release;
          return runtime::ReadRecording(file);
        }();
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        // The checked recording as the page takes it: {"info", "frames", "end", "path"}.
        return JsonObject{py::module_::import("json").attr("loads")(r.value().json)};
      },
      py::arg("path"), R"doc(Reads a recording back, checked as the dashboard checks it.

Parameters
----------
path : str, bytes or os.PathLike
    A recording: ``rtlplan run --format jsonl``, or :meth:`Scenario.run` with ``record=``.

Returns
-------
dict
    'info' (the scenario), 'frames' (the keys docs/formats.md §6 names; those written
    only when they change are left out of later frames), 'end' (verdicts, reaches) and
    'path'.

Raises
------
rtlplan.Error
    Located at the line of the first mistake.
)doc");
  BindBridge(m);
}

}  // namespace rtlplan::python
