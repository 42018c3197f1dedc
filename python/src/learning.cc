// Learning nominal motions from Python: demos as numpy arrays (t, x, y, z[, qw, qx, qy,
// qz] per row) or files, the Fourier or Neural-ODE method of `rtlplan learn`, and the
// model: its figures against the demos, its field, rollouts, and its files.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "helpers.h"
#include "rtlplan/ds/demonstration.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/learn/evaluate.h"
#include "rtlplan/learn/learn.h"

namespace rtlplan::python {
namespace {

RTLPLAN_PY_HINT(DemosArg,
                "numpy.typing.ArrayLike | str | os.PathLike[str] | "
                "typing.Sequence[numpy.typing.ArrayLike | str | os.PathLike[str]]");
RTLPLAN_PY_HINT(ArrayLike, "numpy.typing.ArrayLike");
RTLPLAN_PY_HINT(OptionalFloat, "float | None");
RTLPLAN_PY_HINT(OptionalFloats, "list[float] | None");
RTLPLAN_PY_HINT(OptionalPair, "tuple[float, float] | None");

struct PyModel {
  std::string method;
  std::shared_ptr<const ds::NominalMotion> motion;
  std::optional<learn::MotionReport> report;  // none for a model read from files
  std::string training_json;
  double seconds = 0;
  std::vector<std::string> warnings;  // demos given twice, a bad fit
  bool bad_fit = false;
  std::vector<std::string> notes;  // how the demos were taken (an open stroke there and back)
};

double MeanRmse(const learn::MotionReport& r) {
  return std::accumulate(r.rmse.begin(), r.rmse.end(), 0.0) /
         static_cast<double>(std::max<std::size_t>(1, r.rmse.size()));
}

void CheckSamples(int samples) {
  if (samples < 2 || samples > ds::kMaxDemoSamples)
    RaiseMessage("samples must lie in [2, " + std::to_string(ds::kMaxDemoSamples) + "]");
}

PyModel FromLearned(learn::LearnedModel m) {
  return PyModel{m.method,  std::move(m.motion),   std::move(m.report), std::move(m.training_json),
                 m.seconds, std::move(m.warnings), m.bad_fit,           std::move(m.notes)};
}

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// One demo from an array of rows t, x, y, z[, qw, qx, qy, qz].
std::vector<ds::Demonstration> FromArray(const py::handle& obj, const std::string& name,
                                         const ds::DemoOptions& options) {
  // The shape before any conversion copies the data.
  if (py::isinstance<py::array>(obj)) {
    const auto raw = py::reinterpret_borrow<py::array>(obj);
    if (raw.ndim() == 2 && static_cast<std::size_t>(raw.shape(0)) > ds::kMaxDemoRows)
      RaiseMessage(name + ": at most " + std::to_string(ds::kMaxDemoRows) + " rows, got " +
                   std::to_string(raw.shape(0)));
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) RaiseMessage(name + ": expected an array of numbers");
  if (a.ndim() != 2 || (a.shape(1) != 4 && a.shape(1) != 8))
    RaiseMessage(name +
                 ": expected an array of shape (N, 4) (t, x, y, z) or (N, 8) (with qw, "
                 "qx, qy, qz), got shape " +
                 ShapeText(a));
  const auto n = static_cast<std::size_t>(a.shape(0));
  const auto cols = static_cast<std::size_t>(a.shape(1));
  if (n > ds::kMaxDemoRows)
    RaiseMessage(name + ": at most " + std::to_string(ds::kMaxDemoRows) + " rows, got " +
                 std::to_string(n));
  const double* v = a.data();
  std::vector<double> t(n);
  std::vector<Vec3> x(n);
  std::vector<Eigen::Vector4d> q(cols == 8 ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double* row = v + i * cols;
    t[i] = row[0];
    x[i] = Vec3(row[1], row[2], row[3]);
    if (cols == 8) q[i] = Eigen::Vector4d(row[4], row[5], row[6], row[7]);
  }
  Result<std::vector<ds::Demonstration>> r = ds::FromSamples(t, x, q, name, options);
  if (!r.ok()) Raise(r.diagnostics(), "");
  return std::move(r).value();
}

std::vector<ds::Demonstration> FromFile(const std::string& path, const ds::DemoOptions& options) {
  Result<std::vector<ds::Demonstration>> r = ds::LoadDemonstrations(path, options);
  if (!r.ok()) Raise(r.diagnostics(), "", true);
  return std::move(r).value();
}

bool IsPath(const py::handle& o) {
  return py::isinstance<py::str>(o) || py::isinstance<py::bytes>(o) ||
         py::isinstance(o, py::module_::import("os").attr("PathLike"));
}

std::vector<ds::Demonstration> Demos(const py::object& demos, int samples,
                                     const std::vector<int>& pick,
                                     std::vector<std::string>& files) {
  ds::DemoOptions options;
  options.samples = samples;
  std::vector<ds::Demonstration> out;
  auto add = [&](const py::handle& item, const std::string& name) {
    std::vector<ds::Demonstration> got;
    if (IsPath(item)) {
      const std::string path = PathArg(item, name);
      got = FromFile(path, options);
      files.push_back(path);
      if (!pick.empty()) {
        std::vector<ds::Demonstration> kept;
        for (const int k : pick) {
          if (k < 0 || static_cast<std::size_t>(k) >= got.size())
            RaiseMessage(path + " holds " + std::to_string(got.size()) +
                         " demonstration(s): demo " + std::to_string(k) + " is out of range");
          kept.push_back(got[static_cast<std::size_t>(k)]);
        }
        got = std::move(kept);
      }
    } else {
      if (!pick.empty())
        RaiseMessage(name + ": demo= picks demonstrations of files; an array is one demonstration");
      got = FromArray(item, name, options);
      files.push_back(name);
    }
    for (auto& d : got) out.push_back(std::move(d));
  };
  if (pick.size() > 1000) RaiseMessage("demo: at most 1000 indices");
  if (IsPath(demos) || py::isinstance<py::array>(demos)) {
    add(demos, "demos");
  } else if (py::isinstance<py::sequence>(demos)) {
    const auto seq = demos.cast<py::sequence>();
    if (py::len(seq) == 0) RaiseMessage("demos: no demonstrations to learn from");
    if (py::len(seq) > ds::kMaxDemos)
      RaiseMessage("demos: at most " + std::to_string(ds::kMaxDemos) + " demonstrations");
    for (std::size_t i = 0; i < py::len(seq); ++i) add(seq[i], "demos[" + std::to_string(i) + "]");
  } else {
    RaiseMessage("demos: expected arrays of shape (N, 4), file paths, or a list of them");
  }
  return out;
}

PyModel Learn(const DemosArg& demos_arg, const std::string& method, int samples,
              const std::optional<int>& harmonics, double gain, int look_ahead, int iterations,
              double max_seconds, std::int64_t seed, int batch, double push_sigma,
              const std::optional<std::vector<int>>& demo, bool strict, double max_rmse,
              double max_period_error, const std::string& stroke, const std::string& pose,
              double orientation_gain, double max_orientation_rmse, std::uint64_t max_work) {
  const py::object& demos = demos_arg.value;
  CheckSamples(samples);
  if (seed < 0) RaiseMessage("seed must be >= 0");
  learn::LearnOptions o;
  o.method = method;
  if (harmonics && *harmonics < 1) RaiseMessage("harmonics must be None (chosen) or at least 1");
  o.harmonics = harmonics.value_or(0);
  o.gain = gain;
  o.look_ahead = look_ahead;
  o.iterations = iterations;
  o.max_seconds = max_seconds;
  o.seed = static_cast<std::uint64_t>(seed);
  o.batch = batch;
  o.push_sigma = push_sigma;
  o.max_rmse = max_rmse;
  o.max_period_error = max_period_error;
  o.stroke = stroke;
  o.pose = pose;
  o.orientation_gain = orientation_gain;
  o.max_orientation_rmse = max_orientation_rmse;
  o.max_work = max_work;
  const std::vector<std::string> wrong = learn::CheckLearnOptions(o);
  if (!wrong.empty()) RaiseMessage(wrong.front());
  const std::vector<ds::Demonstration> d =
      Demos(demos, samples, demo.value_or(std::vector<int>{}), o.demo_files);
  // Ctrl-C stops a training between iterations (the best checkpoint so far is dropped
  // and KeyboardInterrupt raised): signals are seen only with the GIL, taken briefly.
  bool interrupted = false;
  o.stop = [&interrupted] {
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      interrupted = true;
    }
    return interrupted;
  };
  std::optional<Result<learn::LearnedModel>> r;
  {
    py::gil_scoped_release release;
    r.emplace(learn::Learn(d, o));
  }
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  if (!r->ok()) Raise(r->diagnostics(), "");
  learn::LearnedModel m = std::move(*r).value();
  if (strict && m.bad_fit) {
    std::string message = "the fit is bad (strict=True):";
    for (const std::string& w : m.warnings) message += "\n  " + w;
    RaiseMessage(message);
  }
  return FromLearned(std::move(m));
}

learn::LearnOptions Limits(double max_rmse, double max_period_error, int look_ahead = 0) {
  learn::LearnOptions o;
  o.method = "fourier";  // not used: only the limits and the look-ahead are read
  o.max_rmse = max_rmse;
  o.max_period_error = max_period_error;
  o.look_ahead = look_ahead;
  const std::vector<std::string> wrong = learn::CheckLearnOptions(o);
  if (!wrong.empty()) RaiseMessage(wrong.front());
  return o;
}

py::dict ReportDict(const learn::MotionReport& r, const std::vector<std::string>& warnings,
                    bool bad_fit) {
  py::dict d;
  d["rmse_per_demo"] = r.rmse;
  d["rmse"] = MeanRmse(r);
  d["orientation_rmse_per_demo"] = r.orientation_rmse;
  d["path_distance"] = std::pair{r.path_distance_mean, r.path_distance_max};
  d["diverged"] = r.diverged;
  d["period"] = r.period;
  d["demo_period"] = r.demo_period;
  d["warnings"] = warnings;
  d["bad_fit"] = bad_fit;
  return d;
}

PyModel Import(const PathLike& weights_arg, const DemosArg& demo_arg, int index, int samples,
               int look_ahead, double max_rmse, double max_period_error) {
  const py::object& weights = weights_arg.value;
  const py::object& demo = demo_arg.value;
  CheckSamples(samples);
  const learn::LearnOptions o = Limits(max_rmse, max_period_error, look_ahead);
  std::vector<std::string> files;
  if (!IsPath(demo) && index != 0)
    RaiseMessage("demo: index= picks a demonstration of a file; an array is one demonstration");
  const std::vector<ds::Demonstration> d =
      Demos(demo, samples, IsPath(demo) ? std::vector<int>{index} : std::vector<int>{}, files);
  if (d.size() != 1) RaiseMessage("demo: give the one demonstration the weights were trained on");
  const std::string path = PathArg(weights, "weights");
  std::optional<Result<learn::LearnedModel>> r;
  {
    py::gil_scoped_release release;
    r.emplace(learn::ImportNode(path, d.front(), o));
  }
  if (!r->ok()) Raise(r->diagnostics(), "", true);
  return FromLearned(std::move(*r).value());
}

py::dict EvaluateAgainst(const PyModel& model, const DemosArg& demos_arg,
                         const std::optional<std::vector<int>>& demo, int samples, double max_rmse,
                         double max_period_error) {
  CheckSamples(samples);
  const learn::LearnOptions o = Limits(max_rmse, max_period_error);
  std::vector<std::string> files;
  const std::vector<ds::Demonstration> d =
      Demos(demos_arg.value, samples, demo.value_or(std::vector<int>{}), files);
  std::optional<Result<learn::Evaluation>> r;
  {
    py::gil_scoped_release release;
    r.emplace(learn::EvaluateModel(*model.motion, d, o));
  }
  if (!r->ok()) Raise(r->diagnostics(), "");
  return ReportDict(r->value().report, r->value().warnings, r->value().bad_fit);
}

Vec3 Point(const py::handle& o, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    RaiseMessage(std::string(what) + ": expected 3 numbers (x, y, z in m)");
  const Vec3 p(a.at(0), a.at(1), a.at(2));
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 100)
    RaiseMessage(std::string(what) + ": expected finite numbers within ±100 m");
  return p;
}

// A unit quaternion [w, x, y, z] from Python (finite, norm in (0.5, 2), normalised).
Quat Quaternion(const py::handle& o, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || a.ndim() != 1 || a.shape(0) != 4)
    RaiseMessage(std::string(what) + ": expected 4 numbers (w, x, y, z)");
  const Quat q(a.at(0), a.at(1), a.at(2), a.at(3));
  if (!q.coeffs().allFinite() || !(q.norm() > 0.5 && q.norm() < 2.0))
    RaiseMessage(std::string(what) + ": expected a unit quaternion (w, x, y, z)");
  return q.normalized();
}

// RK4 of the field from x0: rows t, x, y, z every dt.
py::array_t<double> Rollout(const PyModel& m, const ArrayLike& x0, double seconds, double dt) {
  const Vec3 start = Point(x0.value, "x0");
  if (!(std::isfinite(dt) && dt >= 1e-4 && dt <= 1)) RaiseMessage("dt must lie in [1e-4, 1] s");
  if (!(std::isfinite(seconds) && seconds > 0 && seconds <= 3600))
    RaiseMessage("seconds must lie in (0, 3600]");
  const auto steps = static_cast<long>(std::ceil(seconds / dt - 1e-9));
  if (steps > 1000000) RaiseMessage("at most 1,000,000 steps: use a larger dt");
  std::vector<Vec3> path;
  {
    py::gil_scoped_release release;
    const ds::NominalMotion& f = *m.motion;
    path = ds::Rollout([&f](const Vec3& x) { return f.Velocity(x); }, start, dt,
                       static_cast<int>(steps));
  }
  py::array_t<double> out({static_cast<py::ssize_t>(path.size()), py::ssize_t{4}});
  double* row = out.mutable_data();
  for (std::size_t i = 0; i < path.size(); ++i) {
    row[4 * i] = static_cast<double>(i) * dt;
    for (int a = 0; a < 3; ++a) row[4 * i + 1 + static_cast<std::size_t>(a)] = path[i][a];
  }
  return out;
}

py::object Report(const PyModel& m, auto field) {
  if (!m.report) return py::none();
  return py::cast(field(*m.report));
}

}  // namespace

void BindLearning(py::module_& m) {
  py::class_<PyModel>(m, "Model",
                      R"doc(A nominal motion learned from demonstrations, or read from files.

Made by :func:`learn`, :func:`import_model` and :func:`load_model`; its field is
:meth:`velocity` (and :meth:`twist` with an orientation), :meth:`save` writes the files
``rtlplan run`` reads. The figures (``rmse`` …) are None for a model read from files.
)doc")
      .def_readonly("method", &PyModel::method, "str: 'fourier' or 'node'")
      .def_property_readonly(
          "rmse",
          [](const PyModel& p) {
            return OptionalFloat{
                Report(p, [](const learn::MotionReport& r) { return MeanRmse(r); })};
          },
          "float or None: m, the mean over the demos of the one-period rollout's RMSE (None "
          "when read from files)")
      .def_property_readonly(
          "rmse_per_demo",
          [](const PyModel& p) {
            return OptionalFloats{Report(p, [](const learn::MotionReport& r) { return r.rmse; })};
          },
          "list of float or None: m, the one-period rollout's RMSE against each demo")
      .def_property_readonly(
          "orientation_rmse_per_demo",
          [](const PyModel& p) {
            return OptionalFloats{
                Report(p, [](const learn::MotionReport& r) { return r.orientation_rmse; })};
          },
          "list of float or None: rad, per demo, a full-pose motion's one-period orientation "
          "RMSE (empty for a position-only motion; None when read from files)")
      .def_property_readonly(
          "period",
          [](const PyModel& p) {
            return OptionalFloat{Report(p, [](const learn::MotionReport& r) { return r.period; })};
          },
          "float or None: s, the rolled-out cycle's period (0 when none was found)")
      .def_property_readonly(
          "path_distance",
          [](const PyModel& p) {
            return OptionalPair{Report(p, [](const learn::MotionReport& r) {
              return std::pair{r.path_distance_mean, r.path_distance_max};
            })};
          },
          "(float, float) or None: m, the (mean, worst) distance to the demos' path after "
          "pushes off it")
      .def_readonly("seconds", &PyModel::seconds, "float: s of wall time the fit or training took")
      .def_readonly("warnings", &PyModel::warnings,
                    "list of str: demos given twice (learned from once) and what makes the fit "
                    "bad")
      .def_readonly("notes", &PyModel::notes,
                    "list of str: how the demos were taken, e.g. an open stroke learned there "
                    "and back")
      .def_readonly("bad_fit", &PyModel::bad_fit,
                    "bool: the RMSE, the period or a pushed start is beyond the limits")
      .def_property_readonly(
          "training",
          [](const PyModel& p) {
            return JsonObject{p.training_json.empty()
                                  ? py::object(py::dict())
                                  : py::module_::import("json").attr("loads")(p.training_json)};
          },
          "dict: what the model's sidecar records of the training")
      .def(
          "velocity",
          [](const PyModel& p, const ArrayLike& x) {
            const Vec3 v = p.motion->Velocity(Point(x.value, "x"));
            return std::vector<double>{v.x(), v.y(), v.z()};
          },
          py::arg("x"), R"doc(The nominal field f(x).

Parameters
----------
x : array_like
    The position, 3 numbers in m (base frame), within ±100 m.

Returns
-------
list of float
    The velocity, m/s (3).
)doc")
      .def_property_readonly(
          "full_pose", [](const PyModel& p) { return p.motion->full_pose(); },
          "bool: the motion prescribes an orientation (learned with pose='full', or a 7 → 6 "
          "network)")
      .def(
          "twist",
          [](const PyModel& p, const ArrayLike& x, const ArrayLike& q) {
            Vec3 v, w;
            p.motion->Twist(Point(x.value, "x"), Quaternion(q.value, "q"), v, w);
            return std::pair{std::vector<double>{v.x(), v.y(), v.z()},
                             std::vector<double>{w.x(), w.y(), w.z()}};
          },
          py::arg("x"), py::arg("q"), R"doc(The full-pose field at a pose.

Parameters
----------
x : array_like
    The position, 3 numbers in m (base frame).
q : array_like
    The orientation, a unit quaternion ``[w, x, y, z]``.

Returns
-------
(list of float, list of float)
    (v in m/s, ω in rad/s), base frame; a position-only motion gives ω = 0.
)doc")
      .def("evaluate", &EvaluateAgainst, py::arg("demos"), py::arg("demo") = py::none(),
           py::arg("samples") = 200, py::arg("max_rmse") = 0.010,
           py::arg("max_period_error") = 0.02,
           R"doc(Judges the model against demos (``rtlplan model eval``).

Parameters
----------
demos : array_like, path, or a list of them
    Arrays (N, 4) of rows t, x, y, z (s, m) or (N, 8) with qw, qx, qy, qz; files
    (.csv, .npy, .txt).
demo : list of int, optional
    The demonstrations of each file to take (all when None).
samples : int, default 200
    Samples each demo is resampled to, in [2, the most a demo has].
max_rmse : float, default 0.010
    m: a good fit's one-period RMSE at most this.
max_period_error : float, default 0.02
    A good fit's period within this fraction of the demos'.

Returns
-------
dict
    'rmse_per_demo' and 'rmse' (m), 'orientation_rmse_per_demo' (rad),
    'path_distance' ((mean, worst), m), 'diverged', 'period' and 'demo_period' (s),
    'warnings', 'bad_fit'.
)doc")
      .def("rollout", &Rollout, py::arg("x0"), py::arg("seconds"), py::arg("dt") = 0.01,
           R"doc(Integrates the field (RK4) from a start.

Parameters
----------
x0 : array_like
    The start, 3 numbers in m.
seconds : float
    s, in (0, 3600].
dt : float, default 0.01
    s, the step, in [1e-4, 1]; at most 1,000,000 steps.

Returns
-------
numpy.ndarray
    Rows t, x, y, z (s, m), one per step from t = 0.
)doc")
      .def(
          "save",
          [](const PyModel& p, const PathLike& path) {
            const std::string where = PathArg(path.value);
            // The files are MODEL.json (and MODEL.npy) beside each other: a folder, or a
            // name that is something other than a file, is not a model's name.
            if (where.back() == '/' || std::filesystem::is_directory(where))
              RaiseMessage(where + ": a folder; give the model's name, e.g. " +
                           (std::filesystem::path(where) / "model").string());
            const std::filesystem::path stem(ds::ModelStem(where));
            for (const char* ext : {".json", ".npy"}) {
              std::filesystem::path f = stem;
              f += ext;
              std::error_code ec;
              if (std::filesystem::exists(f, ec) && !std::filesystem::is_regular_file(f, ec))
                RaiseMessage(f.string() + ": exists and is not a regular file");
            }
            try {
              ds::SaveMotionModel(where, *p.motion, p.training_json);
            } catch (const std::exception& e) {
              RaiseMessage(e.what());
            }
          },
          py::arg("path"), R"doc(Writes the model's files, as ``rtlplan learn`` does.

Parameters
----------
path : str, bytes or os.PathLike
    The model's name: MODEL.json is written (and MODEL.npy for a network).

Raises
------
rtlplan.Error
    A folder, a name that is not a regular file, a file that cannot be written.
)doc")
      .def("__repr__", [](const PyModel& p) {
        std::string s = "<rtlplan.Model " + p.method;
        if (p.motion && p.motion->full_pose()) s += ", full pose";
        if (p.report && !p.report->rmse.empty()) {
          char rmse[32];
          std::snprintf(rmse, sizeof rmse, "%.3g", MeanRmse(*p.report) * 1e3);
          s += std::string(", rmse ") + rmse + " mm";
        }
        if (p.report && p.report->period > 0) s += ", period " + Short(p.report->period) + " s";
        if (p.bad_fit) s += ", bad fit";
        return s + ">";
      });

  // The defaults are the library's (learn::LearnOptions), as the command line's are.
  const learn::LearnOptions d;
  m.def("learn", &Learn, py::arg("demos"), py::arg("method") = d.method, py::arg("samples") = 200,
        py::arg("harmonics") = py::none(), py::arg("gain") = d.gain,
        py::arg("look_ahead") = d.look_ahead, py::arg("iterations") = d.iterations,
        py::arg("max_seconds") = d.max_seconds, py::arg("seed") = d.seed,
        py::arg("batch") = d.batch, py::arg("push_sigma") = d.push_sigma,
        py::arg("demo") = py::none(), py::arg("strict") = false, py::arg("max_rmse") = d.max_rmse,
        py::arg("max_period_error") = d.max_period_error, py::arg("stroke") = d.stroke,
        py::arg("pose") = d.pose, py::arg("orientation_gain") = d.orientation_gain,
        py::arg("max_orientation_rmse") = d.max_orientation_rmse, py::arg("max_work") = d.max_work,
        R"doc(Learns a nominal motion from demonstrations (``rtlplan learn``, its defaults).

The GIL is released while it learns; Ctrl-C stops a Neural-ODE training at its next
iteration (``KeyboardInterrupt``).

Parameters
----------
demos : array_like, path, or a list of them
    Arrays (N, 4) of rows t, x, y, z (s, m) or (N, 8) with qw, qx, qy, qz; files
    (.csv, .npy, .txt).
method : {'fourier', 'node'}, default 'fourier'
    A Fourier curve, or a Neural ODE (needs libtorch: :func:`has_node_trainer`).
samples : int, default 200
    Samples each demo is resampled to.
harmonics : int, optional
    The Fourier curve's order, >= 1; None chooses it by held-out error.
gain : float, default 20.0
    1/s, the pull towards the curve, in [1e-3, 1e4].
look_ahead : int, default 0
    Samples the target runs ahead of the nearest, in [0, 10000].
iterations : int, default 0
    The Neural ODE's training iterations; 0: the recipe's.
max_seconds : float, default 0
    s: stop training after this long; 0: no limit.
seed : int, default 0
    The training's random seed, >= 0.
batch : int, default 200
    The training's batch, in [1, 100000].
push_sigma : float, default 0.01
    m, the spread of the pushed starts that judge the fit, in [0, 1].
demo : list of int, optional
    The demonstrations of each file to take (``--demo``); all when None.
strict : bool, default False
    Raise on a bad fit (``--strict``).
max_rmse : float, default 0.010
    m: a good fit's one-period RMSE at most this.
max_period_error : float, default 0.02
    A good fit's period within this fraction of the demos'.
stroke : {'auto', 'once', 'there-and-back', 'loop'}, default 'auto'
    How an open stroke is learned (auto: once).
pose : {'position', 'full'}, default 'position'
    'full' learns the orientation too (method 'fourier', or an open stroke).
orientation_gain : float, default 5.0
    1/s, the pull towards the orientation, in [1e-3, 1e3].
max_orientation_rmse : float, default 0.05
    rad: a good full-pose fit's one-period orientation RMSE at most this.
max_work : int, default 400000
    The most steps of work (demos x samples x (64 + harmonics)), ``--max-work``.

Returns
-------
Model

Raises
------
rtlplan.Error
    Bad demos (located), an option out of range, a bad fit with ``strict=True``.
KeyboardInterrupt
    Ctrl-C during a training.
)doc");
  m.def("import_model", &Import, py::arg("weights"), py::arg("demo"), py::arg("index") = 0,
        py::arg("samples") = 200, py::arg("look_ahead") = 0, py::arg("max_rmse") = 0.010,
        py::arg("max_period_error") = 0.02,
        R"doc(A Neural-ODE model from weights trained elsewhere (``rtlplan model import``).

Parameters
----------
weights : str, bytes or os.PathLike
    The weights (an authors' .eqx, docs/formats.md §4).
demo : array_like or path
    The one demonstration they were trained on (its duration is the period).
index : int, default 0
    Which demonstration of a file.
samples : int, default 200
    Samples the demo is resampled to.
look_ahead : int, default 0
    Samples the target runs ahead of the nearest.
max_rmse : float, default 0.010
    m: a good fit's one-period RMSE at most this.
max_period_error : float, default 0.02
    A good fit's period within this fraction of the demo's.

Returns
-------
Model
    :meth:`Model.save` writes its files.
)doc");
  m.def("has_node_trainer", &learn::NodeTrainerAvailable,
        R"doc(Whether this build trains Neural ODEs.

Returns
-------
bool
    True when ``method='node'`` works (the build has libtorch).
)doc");
  m.def(
      "load_model",
      [](const PathLike& path) {
        Result<ds::MotionModel> r = ds::LoadMotionModel(PathArg(path.value));
        if (!r.ok()) Raise(r.diagnostics(), "", true);
        ds::MotionModel mm = std::move(r).value();
        return PyModel{
            mm.method, std::move(mm.motion), std::nullopt, mm.training_json, 0, {}, false, {}};
      },
      py::arg("path"), R"doc(Reads a model written by ``rtlplan learn`` or :meth:`Model.save`.

Parameters
----------
path : str, bytes or os.PathLike
    MODEL.json (its MODEL.npy beside it for a network).

Returns
-------
Model

Raises
------
rtlplan.Error
    The files cannot be read or are not a model: located diagnostics.
)doc");
}

}  // namespace rtlplan::python
