// `rtlplan learn DEMOS... -o MODEL` and `rtlplan demos RECIPES.yaml [MOTION|all] -o DIR`.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "commands.h"
#include "inputs.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/core/file.h"
#include "rtlplan/ds/demonstration.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/learn/demo_recipe.h"
#include "rtlplan/learn/evaluate.h"
#include "rtlplan/learn/learn.h"
#include "rtlplan/learn/node_trainer.h"
#include "rtlplan/learn/synthetic.h"

namespace rtlplan::cli {

namespace {

namespace fs = std::filesystem;

// The command's options, with the library's defaults (learn::LearnOptions), which the
// Python package's rtlplan.learn takes too.
inline const learn::LearnOptions kDefaults{};

struct LearnOptions {
  std::vector<std::string> demos;
  std::string output;
  std::string method = kDefaults.method;
  int samples = 200;
  std::string harmonics = "auto";  // kDefaults.harmonics == 0
  double gain = kDefaults.gain;
  int look_ahead = kDefaults.look_ahead;
  int iterations = kDefaults.iterations;  // 0: the recipe's
  double max_seconds = kDefaults.max_seconds;
  std::uint64_t seed = kDefaults.seed;
  int batch = kDefaults.batch;
  double push_sigma = kDefaults.push_sigma;
  bool quiet = false;
  bool no_plot = false;
  std::vector<int> demo;  // indices to keep from each file (empty: all)
  std::string stroke = kDefaults.stroke;
  std::string pose = kDefaults.pose;
  double orientation_gain = kDefaults.orientation_gain;
  double max_orientation_rmse = kDefaults.max_orientation_rmse;
  bool strict = false;
  double max_rmse_mm = kDefaults.max_rmse * 1e3;
  double max_period_percent = kDefaults.max_period_error * 1e2;
  std::uint64_t max_work = learn::kDefaultLearnWork;
};

// "[#####.....]  42%  loss 1.2e-05  best 4.1 mm  0:31 left"
void ProgressBar(std::ostream& err, const learn::NodeProgress& p) {
  const int width = 30;
  const double f = static_cast<double>(p.iteration) / std::max(1, p.total);
  const int filled = static_cast<int>(f * width);
  const double left = p.iteration > 0 ? p.elapsed / p.iteration * (p.total - p.iteration) : 0;
  std::ostringstream line;
  line << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
       << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << std::setw(3)
       << static_cast<int>(100 * f) << "%  loss " << std::scientific << std::setprecision(2)
       << p.loss << std::fixed;
  if (p.best_rmse > 0) line << "  best " << std::setprecision(1) << p.best_rmse * 1e3 << " mm";
  line << "  " << static_cast<int>(left) / 60 << ":" << std::setw(2) << std::setfill('0')
       << static_cast<int>(left) % 60 << " left  ";
  err << line.str() << std::flush;
}

// A model's name (MODEL.json, MODEL.npy beside it), not a folder: 0, or the exit status.
int CheckModelName(const std::string& output, Streams& s) {
  std::error_code ec;
  if (output.empty() || output.back() == '/' || fs::is_directory(output, ec)) {
    s.err << "rtlplan: error: -o " << output << " is a folder; give the model's name, e.g. "
          << (fs::path(output) / "model").string() << "\n";
    return 2;
  }
  return 0;
}

// Writes MODEL.json (and MODEL.npy), its folder made first: 0, or the exit status after
// printing why it could not.
int SaveModel(const std::string& output, const ds::NominalMotion& motion,
              const std::string& training_json, Streams& s) {
  const fs::path parent = fs::path(output).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::create_directories(parent, ec) && !fs::is_directory(parent)) {
    s.err << "rtlplan: error: -o " << output << ": cannot make the folder " << parent.string()
          << " (" << (ec ? ec.message() : "it is not a folder") << ")\n";
    return 1;
  }
  try {
    ds::SaveMotionModel(output, motion, training_json);
  } catch (const std::runtime_error& e) {
    s.err << "rtlplan: error: " << e.what() << " (the model)\n";
    return 1;
  }
  return 0;
}

// Loads the demos of every file, resampled to `samples`, keeping the `pick`ed ones of
// each (all when empty): 0, or the exit status after printing the problem.
int LoadDemos(const std::vector<std::string>& paths, int samples, const std::vector<int>& pick,
              Streams& s, std::vector<ds::Demonstration>& demos) {
  if (pick.size() > 1000) {
    s.err << "rtlplan: error: at most 1000 demo indices, got " << pick.size() << "\n";
    return 2;
  }
  ds::DemoOptions demo_options;
  demo_options.samples = samples;
  bool ok = true;
  for (const std::string& path : paths) {
    auto r = ds::LoadDemonstrations(path, demo_options);
    if (!r.ok()) {
      // (The lines shown come from the file again, bounded: only a regular file is read.)
      s.err << RenderFromFiles(r.diagnostics());
      ok = false;
      continue;
    }
    std::vector<ds::Demonstration> got = std::move(r).value();
    if (demos.size() + (pick.empty() ? got.size() : pick.size()) > ds::kMaxDemos) {
      s.err << "rtlplan: error: " << path << ": more than " << ds::kMaxDemos
            << " demonstrations in all (learning takes at most " << ds::kMaxDemos << ")\n";
      return 2;
    }
    if (pick.empty()) {
      for (auto& d : got) demos.push_back(std::move(d));
      continue;
    }
    for (const int k : pick) {
      if (k < 0 || static_cast<std::size_t>(k) >= got.size()) {
        s.err << "rtlplan: error: " << path << " holds " << got.size() << " demonstration(s): demo "
              << k << " is out of range (0 to " << got.size() - 1 << ")\n";
        return 2;
      }
      demos.push_back(got[static_cast<std::size_t>(k)]);
    }
  }
  return ok ? 0 : 1;
}

int RunLearn(const LearnOptions& o, Streams& s) {
  if (const int status = CheckModelName(o.output, s); status != 0) return status;
  // Demonstrations, all resampled to the same N.
  std::vector<ds::Demonstration> demos;
  if (const int status = LoadDemos(o.demos, o.samples, o.demo, s, demos); status != 0)
    return status;
  double duration = 0;
  for (const auto& d : demos) duration += d.duration / static_cast<double>(demos.size());
  if (!o.quiet)
    s.err << "rtlplan learn: " << demos.size() << " demonstration(s) of " << o.samples
          << " samples, mean duration " << std::fixed << std::setprecision(2) << duration << " s\n";

  learn::LearnOptions options;
  options.method = o.method;
  options.harmonics = o.harmonics == "auto" ? 0 : std::stoi(o.harmonics);  // checked by CLI11
  options.gain = o.gain;
  options.look_ahead = o.look_ahead;
  options.iterations = o.iterations;
  options.max_seconds = o.max_seconds;
  options.seed = o.seed;
  options.batch = o.batch;
  options.push_sigma = o.push_sigma;
  options.demo_files = o.demos;
  options.max_rmse = o.max_rmse_mm * 1e-3;
  options.max_period_error = o.max_period_percent * 1e-2;
  options.stroke = o.stroke;
  options.pose = o.pose;
  options.orientation_gain = o.orientation_gain;
  options.max_orientation_rmse = o.max_orientation_rmse;
  options.max_work = o.max_work;
  if (const auto wrong = learn::CheckLearnOptions(options); !wrong.empty()) {
    for (const std::string& w : wrong) s.err << "rtlplan learn: error: " << w << "\n";
    return 2;
  }
  auto learned = learn::Learn(demos, options, [&](const learn::NodeProgress& p) {
    if (!o.quiet && (p.iteration % 5 == 0 || p.iteration == p.total)) ProgressBar(s.err, p);
  });
  if (!o.quiet && o.method == "node") s.err << "\n";
  if (!learned.ok()) {
    s.err << Render(learned.diagnostics(), "");
    return 1;
  }
  const learn::LearnedModel& model = learned.value();
  const ds::NominalMotion* motion = model.motion.get();
  const learn::MotionReport& report = model.report;
  const double seconds = model.seconds;
  for (const std::string& n : model.notes) s.err << "rtlplan learn: note: " << n << "\n";
  for (const std::string& w : model.warnings) s.err << "rtlplan learn: warning: " << w << "\n";
  if (o.strict && model.bad_fit) {
    s.out << learn::FormatReport(report);
    s.err << "rtlplan learn: error: the fit is bad and --strict was given: nothing written\n";
    return 4;
  }
  if (const int status = SaveModel(o.output, *motion, model.training_json, s); status != 0)
    return status;
  const fs::path stem(ds::ModelStem(o.output));
  if (!o.quiet)
    s.err << "trained " << model.method << " model in " << std::fixed << std::setprecision(1)
          << seconds << " s\n";
  s.out << learn::FormatReport(report);
  s.out << "wrote " << stem.string() << ".json";
  if (model.method == "node") s.out << " and " << stem.string() << ".npy";
  if (!o.no_plot) {
    const std::string svg = learn::PlotSvg(*motion, model.demos, report,
                                           stem.filename().string() + " (" + model.method + ")");
    if (std::string error; !WriteFileChecked(stem.string() + ".svg", svg, error)) {
      s.out << "\n";
      s.err << "rtlplan learn: error: " << error << " (the plot)\n";
      return 1;
    }
    s.out << ", plot " << stem.string() << ".svg";
  }
  s.out << "\n";
  return 0;
}

struct ModelOptions {
  // import
  std::string weights, demo_file, output;
  int index = 0;
  int look_ahead = 0;
  bool no_plot = false;
  // eval
  std::string model;
  std::vector<std::string> demos;
  std::vector<int> pick;
  // both
  int samples = 200;
  bool strict = false;
  double max_rmse_mm = 10.0;
  double max_period_percent = 2.0;
  std::uint64_t max_work = learn::kDefaultLearnWork;
};

learn::LearnOptions Limits(const ModelOptions& o) {
  learn::LearnOptions l;
  l.max_work = o.max_work;
  l.look_ahead = o.look_ahead;
  l.max_rmse = o.max_rmse_mm * 1e-3;
  l.max_period_error = o.max_period_percent * 1e-2;
  return l;
}

void PrintWarnings(const std::vector<std::string>& warnings, const char* verb, Streams& s) {
  for (const std::string& w : warnings) s.err << "rtlplan " << verb << ": warning: " << w << "\n";
}

// `rtlplan model import WEIGHTS --demo DEMO -o MODEL`: the sidecar for weights trained
// elsewhere, the period and the reference from the demo they were trained on.
int RunModelImport(const ModelOptions& o, Streams& s) {
  if (const int status = CheckModelName(o.output, s); status != 0) return status;
  std::vector<ds::Demonstration> demos;
  if (const int status = LoadDemos({o.demo_file}, o.samples, {o.index}, s, demos); status != 0)
    return status;
  auto imported = learn::ImportNode(o.weights, demos.front(), Limits(o));
  if (!imported.ok()) {
    s.err << RenderFromFiles(imported.diagnostics());
    return 1;
  }
  const learn::LearnedModel& m = imported.value();
  s.out << learn::FormatReport(m.report);
  PrintWarnings(m.warnings, "model import", s);
  if (o.strict && m.bad_fit) {
    s.err << "rtlplan model import: error: the fit is bad and --strict was given: nothing "
             "written\n";
    return 4;
  }
  if (const int status = SaveModel(o.output, *m.motion, m.training_json, s); status != 0)
    return status;
  const fs::path stem(ds::ModelStem(o.output));
  s.out << "wrote " << stem.string() << ".json and " << stem.string() << ".npy";
  if (!o.no_plot) {
    const std::string svg =
        learn::PlotSvg(*m.motion, demos, m.report, stem.filename().string() + " (imported)");
    if (std::string error; !WriteFileChecked(stem.string() + ".svg", svg, error)) {
      s.out << "\n";
      s.err << "rtlplan model import: error: " << error << " (the plot)\n";
      return 1;
    }
    s.out << ", plot " << stem.string() << ".svg";
  }
  s.out << "\n";
  return 0;
}

// `rtlplan model eval MODEL DEMOS...`: the report of `learn` for a model on disk.
int RunModelEval(const ModelOptions& o, Streams& s) {
  auto model = ds::LoadMotionModel(o.model);
  if (!model.ok()) {
    s.err << RenderFromFiles(model.diagnostics());
    return 1;
  }
  std::vector<ds::Demonstration> demos;
  if (const int status = LoadDemos(o.demos, o.samples, o.pick, s, demos); status != 0)
    return status;
  auto e = learn::EvaluateModel(*model.value().motion, demos, Limits(o));
  if (!e.ok()) {
    s.err << Render(e.diagnostics(), "");
    return 1;
  }
  s.out << learn::FormatReport(e.value().report);
  PrintWarnings(e.value().warnings, "model eval", s);
  return o.strict && e.value().bad_fit ? 4 : 0;
}

struct DemosOptions {
  std::string recipes;
  std::string motion = "all";
  std::string output = ".";
  int count = 3;
  int samples = 0;  // 0: the recipe's (recording.samples), else 200
  std::uint64_t seed = 1;
  std::string format = "csv";
};

int RunDemos(const DemosOptions& o, Streams& s) {
  // The recipe file: its mistakes with their places, and exit status 2.
  auto loaded = learn::LoadDemoRecipesFile(o.recipes);
  s.err << RenderFromFiles(loaded.diagnostics());
  if (!loaded.ok()) return 2;
  const std::vector<learn::MotionPattern>& all = loaded.value();
  std::vector<const learn::MotionPattern*> chosen;
  for (const learn::MotionPattern& m : all) {
    if (o.motion == "all" || m.name == o.motion) chosen.push_back(&m);
  }
  if (chosen.empty()) {
    std::string names;
    for (const learn::MotionPattern& m : all) names += (names.empty() ? "" : ", ") + m.name;
    s.err << "rtlplan demos: error: " << o.recipes << " has no motion '" << o.motion << "' (it has "
          << names << ", or all)\n";
    return 2;
  }
  if (std::error_code ec; !fs::create_directories(o.output, ec) && !fs::is_directory(o.output)) {
    s.err << "rtlplan demos: error: -o " << o.output << ": cannot make the folder ("
          << (ec ? ec.message() : "it is not a folder") << ")\n";
    return 1;
  }
  for (const learn::MotionPattern* m : chosen) {
    const auto demos = learn::GenerateDemonstrations(*m, o.count, o.seed, o.samples);
    if (o.format == "npy") {  // the authors' pair, float32, every demo in one file
      std::string why;
      if (!ds::WriteAuthorsNpy(o.output, m->name, demos, &why)) {
        s.err << "rtlplan demos: error: " << why << "\n";
        return 1;
      }
      const fs::path base = fs::path(o.output) / ("trajectory_data_" + m->name);
      s.out << base.string() << ".npy\n" << base.string() << "_orig.npy\n";
      continue;
    }
    for (std::size_t d = 0; d < demos.size(); ++d) {
      const fs::path path = fs::path(o.output) / (m->name + "_" + std::to_string(d + 1) + ".csv");
      if (std::string error; !WriteFileChecked(path.string(), ds::ToCsv(demos[d]), error)) {
        s.err << "rtlplan demos: error: " << error << "\n";
        return 1;
      }
      s.out << path.string() << "\n";
    }
  }
  return 0;
}

// --max-rmse and --max-period-error: what a good fit is (learn::FitProblems).
void AddFitLimits(CLI::App* c, double& max_rmse_mm, double& max_period_percent) {
  c->add_option("--max-rmse", max_rmse_mm, "a good fit's one-period RMSE, at most, mm")
      ->capture_default_str()
      ->check(FiniteIn(1e-3, 1000));
  c->add_option("--max-period-error", max_period_percent,
                "a good fit's period error, at most, % of the demos'")
      ->capture_default_str()
      ->check(FiniteIn(1e-4, 100));
}

}  // namespace

void AddLearnCommands(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* learn = app.add_subcommand(
      "learn", "learn a nominal motion from demonstrations (.npy, .csv, .txt drawings)");
  learn->add_option("demos", o->demos, "demonstration files")->required()->check(CLI::ExistingFile);
  learn
      ->add_option("-o,--output", o->output,
                   "the model: writes MODEL.json (+ MODEL.npy, MODEL.svg)")
      ->required()
      ->check(OutputPath());
  learn
      ->add_option("--method", o->method,
                   "fourier (a Fourier curve with a phase) or node (Neural ODE, needs libtorch)")
      ->capture_default_str();
  learn->add_option("--samples", o->samples, "resample each demo to N points (2 to 10000)")
      ->capture_default_str()
      ->check(CLI::Range(2, ds::kMaxDemoSamples));
  learn
      ->add_option("--harmonics", o->harmonics,
                   "fourier: harmonics H (1 to 200), or auto: H and the smoothing chosen by "
                   "held-out error, and printed")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            if (v == "auto") return "";
            int h = 0;
            const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), h);
            if (ec != std::errc() || end != v.data() + v.size() || h < 1 || h > 200)
              return "expected auto or a whole number from 1 to 200, got " + v;
            return "";
          },
          "auto|1..200"));
  learn->add_option("--gain", o->gain, "fourier: pull towards the curve, 1/s")
      ->capture_default_str()
      ->check(FiniteIn(1e-3, 1e4));
  learn->add_option("--look-ahead", o->look_ahead, "target look-ahead L, samples")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  learn
      ->add_option("--demo", o->demo,
                   "keep only this demonstration (0-based) of each file; repeat for more")
      ->expected(1)
      ->check(CLI::Range(0, 100000));
  learn
      ->add_option("--stroke", o->stroke,
                   "an open stroke (end far from start): there-and-back (learn the cycle "
                   "there and back, lifted), once (run it once and rest at its end), loop "
                   "(close it as it is); auto is once")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "there-and-back", "once", "loop"}));
  learn
      ->add_option("--pose", o->pose,
                   "position, or full: learn the demos' orientation too (method fourier, or "
                   "--stroke once; the demos need quaternions)")
      ->capture_default_str()
      ->check(CLI::IsMember({"position", "full"}));
  learn
      ->add_option("--orientation-gain", o->orientation_gain,
                   "full pose: pull towards the learned orientation, 1/s")
      ->capture_default_str()
      ->check(FiniteIn(1e-3, 1e3));
  learn
      ->add_option("--max-orientation-rmse", o->max_orientation_rmse,
                   "full pose: a good fit's largest orientation RMSE, rad")
      ->capture_default_str()
      ->check(FiniteIn(1e-6, 3.0));
  learn->add_flag("--strict", o->strict,
                  "a bad fit (see --max-rmse, --max-period-error, diverging pushed starts) "
                  "writes nothing and exits 4");
  AddFitLimits(learn, o->max_rmse_mm, o->max_period_percent);
  learn
      ->add_option("--iterations", o->iterations,
                   "node: total iterations, 1 to 1000000 (default: the recipe's 8500)")
      ->check(WholeIn(1, 1000000));
  learn
      ->add_option("--max-seconds", o->max_seconds,
                   "node: stop training after this long, 0.001 to 86400 (default: no limit)")
      ->check(FiniteIn(1e-3, 86400.0));
  AddMaxWork(learn, o->max_work,
             "learning and judging the motion (demos x samples x (64 + harmonics))");
  learn->add_option("--seed", o->seed, "node: random seed, 0 to 2^63 - 1")
      ->capture_default_str()
      ->check(Seed());
  learn->add_option("--batch", o->batch, "node: window starts per iteration")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  learn->add_option("--push-sigma", o->push_sigma, "node: push off the path for the windows, m")
      ->capture_default_str()
      ->check(FiniteIn(0.0, 1.0));
  learn->add_flag("-q,--quiet", o->quiet, "no progress bar");
  learn->add_flag("--no-plot", o->no_plot, "do not write MODEL.svg");
  learn->callback([o, &runner] { runner = [o](Streams& s) { return RunLearn(*o, s); }; });

  auto d = std::make_shared<DemosOptions>();
  CLI::App* demos = app.add_subcommand(
      "demos",
      "write synthetic human-like demonstrations as CSV, of the motions a recipe file describes");
  demos->add_option("recipes", d->recipes, "the demo recipe file (YAML)")->required();
  demos->add_option("motion", d->motion, "one of the file's motions, or all")
      ->capture_default_str();
  demos->add_option("-o,--output", d->output, "directory")
      ->capture_default_str()
      ->check(OutputPath());
  demos->add_option("-n,--count", d->count, "demos per motion")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  demos->add_option("--samples", d->samples, "samples per demo (default: the recipe's, else 200)")
      ->check(CLI::Range(2, ds::kMaxDemoSamples));
  demos
      ->add_option("--format", d->format,
                   "csv (one file per demo) or npy (the authors' float32 pair, "
                   "trajectory_data_MOTION.npy and _orig.npy, every demo in one)")
      ->capture_default_str()
      ->check(CLI::IsMember({"csv", "npy"}));
  demos->add_option("--seed", d->seed, "random seed, 0 to 2^63 - 1")
      ->capture_default_str()
      ->check(Seed());
  demos->callback([d, &runner] { runner = [d](Streams& s) { return RunDemos(*d, s); }; });

  auto m = std::make_shared<ModelOptions>();
  CLI::App* model = app.add_subcommand("model", "models trained elsewhere, and models on disk");
  model->require_subcommand(1);
  auto add_limits = [&](CLI::App* c) {
    c->add_option("--samples", m->samples, "resample each demo to N points (2 to 10000)")
        ->capture_default_str()
        ->check(CLI::Range(2, ds::kMaxDemoSamples));
    c->add_flag("--strict", m->strict, "a bad fit exits 4 (import: and writes nothing)");
    AddFitLimits(c, m->max_rmse_mm, m->max_period_percent);
    AddMaxWork(c, m->max_work, "judging the motion (demos x samples x (64 + harmonics))");
  };
  CLI::App* import_cmd = model->add_subcommand(
      "import", "write the sidecar for Neural-ODE weights trained elsewhere (an authors' .eqx)");
  import_cmd->add_option("weights", m->weights, "the weights: W0, b0, ..., float32 .npy records")
      ->required()
      ->check(CLI::ExistingFile);
  import_cmd->add_option("--demo", m->demo_file, "the demonstration the weights were trained on")
      ->required()
      ->check(CLI::ExistingFile);
  import_cmd->add_option("--index", m->index, "which demo of the file (0-based)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  import_cmd
      ->add_option("-o,--output", m->output, "the model: writes MODEL.json, MODEL.npy, MODEL.svg")
      ->required()
      ->check(OutputPath());
  import_cmd->add_option("--look-ahead", m->look_ahead, "target look-ahead L, samples")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  import_cmd->add_flag("--no-plot", m->no_plot, "do not write MODEL.svg");
  add_limits(import_cmd);
  import_cmd->callback(
      [m, &runner] { runner = [m](Streams& s) { return RunModelImport(*m, s); }; });

  CLI::App* eval = model->add_subcommand("eval", "judge a model on disk against demonstrations");
  eval->add_option("model", m->model, "the model's MODEL.json")
      ->required()
      ->check(CLI::ExistingFile);
  eval->add_option("demos", m->demos, "demonstration files")->required()->check(CLI::ExistingFile);
  eval->add_option("--demo", m->pick,
                   "keep only this demonstration (0-based) of each file; repeat for more")
      ->expected(1)
      ->check(CLI::Range(0, 100000));
  add_limits(eval);
  eval->callback([m, &runner] { runner = [m](Streams& s) { return RunModelEval(*m, s); }; });
}

}  // namespace rtlplan::cli
