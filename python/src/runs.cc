// Closed-loop runs from Python: scenarios, whole runs and their verdicts, sessions
// ticked by the caller (observations overridden and events sent between ticks, the
// dashboard's commands), and the log as a numpy structured array.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "module.h"
#include "rtlplan/runtime/events.h"
#include "rtlplan/runtime/recording.h"
#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/runtime/scenario.h"
#include "rtlplan/sim/scene_world.h"
#include "rtlplan/spec/spec.h"

namespace rtlplan::python {

/// One row of the log as numpy holds it (fields as runner.h's LogRecord, SI units).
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
};

namespace {

py::array_t<LogRow> Log(const std::vector<runtime::LogRecord>& log) {
  py::array_t<LogRow> out(static_cast<py::ssize_t>(log.size()));
  LogRow* rows = out.mutable_data();
  for (std::size_t i = 0; i < log.size(); ++i) {
    const runtime::LogRecord& r = log[i];
    LogRow& o = rows[i];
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
std::vector<spec::YamlOverride> Overrides(const py::object& given) {
  std::vector<spec::YamlOverride> out;
  if (given.is_none()) return out;
  if (!py::isinstance<py::dict>(given))
    RaiseMessage("overrides must be a dict {'random.push': 3, 'scene:...': value}");
  const py::dict d = given.cast<py::dict>();
  if (d.size() > spec::YamlOverride::kMaxCount)
    RaiseMessage("at most " + std::to_string(spec::YamlOverride::kMaxCount) + " overrides");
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
    if (auto o = spec::ParseOverride(key + "=" + value, bad)) out.push_back(std::move(*o));
  }
  if (!bad.empty()) Raise(bad, "", true);
  return out;
}

Result<runtime::Scenario> LoadScenarioArg(const py::object& path, const py::object& overrides) {
  const std::vector<spec::YamlOverride> o = Overrides(overrides);
  return runtime::LoadScenarioFile(PathArg(path), o);
}

std::unique_ptr<runtime::Runner> MakeRunner(const runtime::Scenario& s) {
  auto runner = runtime::Runner::Create(s);
  if (!runner.ok()) Raise(runner.diagnostics(), "", true);
  return std::move(runner).value();
}

PyRun RunScenario(const PyScenario& sc, const std::optional<std::string>& plant,
                  std::optional<std::int64_t> seed, std::optional<double> duration,
                  const py::object& record) {
  const std::unique_ptr<runtime::Runner> runner = MakeRunner(sc.With(plant, seed, duration));
  const std::string path = record.is_none() ? std::string() : PathArg(record);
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

  void Observe(const std::string& name, const py::object& value) {
    // The value as the planner takes them: True, False (numpy's too), or None.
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

  py::array_t<LogRow> LogSoFar() const {
    const std::unique_lock<std::mutex> lock = Lock();
    Live();
    return Log(session_->result().log);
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
};

}  // namespace

void BindRuns(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(LogRow, t, q, x, x_ref_dot, target, behaviour, state, state_set, sigma_u,
                       barrier, stl_barrier, lyapunov, eta, contact_force, plan_status, qp_status,
                       blending);

  py::class_<PyRun>(m, "RunResult", "A closed-loop run and its verdicts (rtlplan run).")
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
          "{name: {'holds': bool, 'detail': figures, 'margin': the figure behind it, negative "
          "when it fails (None for the spec), 'unit': its unit}} in the order the report prints "
          "them")
      .def_property_readonly(
          "all_hold", [](const PyRun& r) { return r.r->all_hold(); },
          "every verdict holds (rtlplan run's exit status 0)")
      .def_property_readonly(
          "satisfied", [](const PyRun& r) { return r.r->satisfied(); },
          "the spec holds on the run's word and its planned continuation")
      .def_property_readonly("duration", [](const PyRun& r) { return r.r->duration; })
      .def_property_readonly("plant", [](const PyRun& r) { return r.r->plant; })
      .def_property_readonly("behaviours", [](const PyRun& r) { return r.r->behaviours; })
      .def_property_readonly("observations", [](const PyRun& r) { return r.r->observations; })
      .def_property_readonly(
          "switches",
          [](const PyRun& r) {
            std::vector<py::tuple> out;
            for (const auto& [t, b] : r.r->switches)
              out.push_back(py::make_tuple(t, NameOrNone(r.r->behaviours, b)));
            return out;
          },
          "(t, behaviour name or None) at every change")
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
          "the run's word: (t, observations, behaviour) per letter, a held reach being one")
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
          "every reach instance, judged by its own epsilon and t*")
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
            return out;
          },
          "the world's events as applied, in order, in the scenario files' vocabulary; one "
          "that changed nothing has 'no_effect': the world's reason")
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
          "how the run switched behaviours: the switches after the first choice, the most in "
          "any 1 s (from most_at, s), the shortest stay switched straight back from (s; None: "
          "never), and the scenario's limits on them")
      .def_property_readonly(
          "notes", [](const PyRun& r) { return runtime::RunNotes(*r.r); },
          "what to know before the verdicts: a run cut short, events that changed nothing")
      .def_property_readonly("min_barrier", [](const PyRun& r) { return r.r->min_barrier; })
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
          "the run's figures behind the verdicts: smallest B(x) (all, and under the controller "
          "alone), closest person (m, and beyond the margin; None without people), deadlock and "
          "rejected planner ticks, infeasible and relaxed QPs, watchdog trips, switches and the "
          "most in any 1 s")
      .def_property_readonly("wall_seconds", [](const PyRun& r) { return r.r->wall_seconds; })
      .def_property_readonly(
          "tick_us",
          [](const PyRun& r) { return py::make_tuple(r.r->timing.p50_us, r.r->timing.p99_us); },
          "controller compute per 1 ms tick: (median, p99), µs")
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
          "the controller's time per 1 ms tick: median, p99 and max (µs), when the max was (s) "
          "and its cause, the first tick (µs), ticks over the 1 ms period, and one sentence "
          "on the max")
      .def_property_readonly(
          "log", [](const PyRun& r) { return Log(r.r->log); },
          "numpy structured array, one row per 10 ms, one field per column")
      .def("__bool__", [](const PyRun& r) { return r.r->all_hold(); })
      .def("__repr__", [](const PyRun& r) {
        return "<rtlplan.RunResult " + r.r->scenario_name + ": " + std::to_string(r.r->duration) +
               " s, " + (r.r->all_hold() ? "every verdict holds" : "some verdicts FAIL") + ">";
      });

  py::class_<PyScenario>(m, "Scenario",
                         "A closed-loop scenario file: spec, scene, motions, events.")
      .def_static(
          "load",
          [](const py::object& path, const py::object& overrides) {
            Result<runtime::Scenario> r = LoadScenarioArg(path, overrides);
            if (!r.ok()) Raise(r.diagnostics(), "", true);
            return PyScenario{std::move(r).value()};
          },
          py::arg("path"), py::arg("overrides") = py::none(),
          "a scenario file; overrides={'random.push': 3, 'scene:observations.stain.latency': "
          "0.1} sets values as `rtlplan run --set` does")
      .def_property_readonly("name", [](const PyScenario& s) { return s.s.name; })
      .def_property_readonly("duration", [](const PyScenario& s) { return s.s.duration; })
      .def_property_readonly("plant", [](const PyScenario& s) { return s.s.plant; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.s.random.seed; })
      .def_property_readonly("spec_path", [](const PyScenario& s) { return s.s.spec; })
      .def_property_readonly("scene_path", [](const PyScenario& s) { return s.s.scene_path; })
      .def_property_readonly(
          "events",
          [](const PyScenario& s) {
            py::list out;
            for (const sim::WorldEvent& e : s.s.events)
              out.append(JsonValue(runtime::EventJson(e)));
            return out;
          },
          "scripted and random events, sorted by time")
      .def("run", &RunScenario, py::arg("plant") = py::none(), py::arg("seed") = py::none(),
           py::arg("duration") = py::none(), py::arg("record") = py::none(),
           "the whole episode (the GIL is released); seed or duration redraws the random events; "
           "record=PATH also writes the recording `rtlplan serve --replay` shows")
      .def(
          "session",
          [](const PyScenario& s, const std::optional<std::string>& plant,
             std::optional<std::int64_t> seed, std::optional<double> duration) {
            return std::make_unique<PySession>(s.With(plant, seed, duration));
          },
          py::arg("plant") = py::none(), py::arg("seed") = py::none(),
          py::arg("duration") = py::none(), "an episode ticked from Python")
      .def("__repr__", [](const PyScenario& s) {
        return "<rtlplan.Scenario " + s.s.name + ": " + std::to_string(s.s.duration) + " s>";
      });

  py::class_<PySession>(m, "Session",
                        "An episode ticked by the caller, 1 ms per tick (the planner every fifth).")
      .def("tick", &PySession::Tick, py::arg("n") = 1,
           "n ticks of 1 ms (fewer at the end); returns how many ran")
      .def("observe", &PySession::Observe, py::arg("name"), py::arg("value"),
           "override an observation from the next tick on (None gives it back to the world)")
      .def("event", &PySession::Event, py::arg("event"),
           "a world event at the next tick, e.g. {'stain': [0.45, 0.25], 'on': 'board'}")
      .def("state", &PySession::State, "the tool, joints, behaviour, planner and barriers now")
      .def("finish", &PySession::Finish, "the run so far, judged; the session is spent after")
      .def_property_readonly("log", &PySession::LogSoFar, "the log rows so far")
      .def_property_readonly("time", &PySession::time, "s")
      .def_property_readonly("finished", &PySession::finished)
      .def_property_readonly("observation_names", &PySession::observations)
      .def_property_readonly("behaviours", &PySession::behaviours);

  m.def(
      "run",
      [](const py::object& path, const std::optional<std::string>& plant,
         std::optional<std::int64_t> seed, std::optional<double> duration, const py::object& record,
         const py::object& overrides) {
        Result<runtime::Scenario> r = LoadScenarioArg(path, overrides);
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        return RunScenario(PyScenario{std::move(r).value()}, plant, seed, duration, record);
      },
      py::arg("scenario"), py::arg("plant") = py::none(), py::arg("seed") = py::none(),
      py::arg("duration") = py::none(), py::arg("record") = py::none(),
      py::arg("overrides") = py::none(), "Scenario.load(scenario, overrides).run(...)");
  m.def(
      "read_recording",
      [](const py::object& path) {
        const std::string file = PathArg(path);
        Result<runtime::Recording> r = [&] {
          py::gil_scoped_release release;
          return runtime::ReadRecording(file);
        }();
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        // The checked recording as the page takes it: {"info", "frames", "end", "path"}.
        return py::module_::import("json").attr("loads")(r.value().json);
      },
      py::arg("path"),
      "a recording (rtlplan run --format jsonl, Scenario.run(record=...)) read back and checked: "
      "a dict with 'info', 'frames' (the fields docs/formats.md §6 names; those written only "
      "when they change are left out of later frames), 'end' (verdicts, reaches) and 'path'");
}

}  // namespace rtlplan::python
