// `rtlplan run SCENARIO`: one closed-loop episode, its log and its report.
#include <filesystem>
#include <fstream>
#include <memory>

#include <limits>
#include <optional>

#include "commands.h"
#include "inputs.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/core/file.h"
#include "rtlplan/runtime/recording.h"
#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/runtime/scenario.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::cli {

namespace {

struct RunCliOptions {
  std::string scenario;
  std::string log;
  std::string format = "csv";
  std::string report;
  std::optional<double> duration;
  std::optional<std::int64_t> seed;
  std::string plant;
  std::vector<std::string> set;  // KEY.PATH=VALUE overrides
  runtime::ReportOptions figures;
};

int RunScenario(const RunCliOptions& o, Streams& s) {
  auto loaded = runtime::LoadScenarioSetting(o.scenario, o.set);
  s.err << RenderFromFiles(loaded.diagnostics());
  if (!loaded.ok()) return 2;
  runtime::Scenario sc = std::move(loaded).value();
  if (!o.plant.empty()) sc.plant = o.plant;
  if (o.duration) sc.duration = *o.duration;
  if (o.seed) sc.random.seed = static_cast<std::uint64_t>(*o.seed);
  if (o.seed || o.duration) runtime::DrawEvents(sc);  // redraw the random events
  auto runner = runtime::Runner::Create(sc);
  s.err << RenderFromFiles(runner.diagnostics());
  if (!runner.ok()) return 2;
  // Where the run's files go, made (and the log created) before the run: a folder that
  // cannot be made or a log that cannot be written is said before, not after, the run.
  const std::string dir =
      o.report.empty()
          ? (std::filesystem::path("rtlplan-runs") / std::filesystem::path(o.scenario).stem())
                .string()
          : o.report;
  try {
    runtime::MakeOutputFolder(dir);
  } catch (const std::runtime_error& e) {
    s.err << "rtlplan run: error: the report (--report): " << e.what() << "\n";
    return 2;
  }
  if (!o.log.empty()) {
    std::string error;
    try {
      const std::string log_dir = std::filesystem::path(o.log).parent_path().string();
      if (!log_dir.empty()) runtime::MakeOutputFolder(log_dir);
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    if (!error.empty() || !WriteFileChecked(o.log, "", error)) {
      s.err << "rtlplan run: error: the log (--log): " << error << "\n";
      return 2;
    }
  }
  // A JSON Lines log is the dashboard's recording (replayable with serve --replay):
  // written while the run goes, one frame per log period.
  const bool record = !o.log.empty() && o.format == "jsonl";
  try {
    const runtime::RunResult r =
        record ? runtime::RecordRun(*runner.value(), o.log) : runner.value()->Run();
    s.out << runtime::Summary(r);
    if (!o.log.empty()) {
      if (!record) runtime::WriteLog(r, o.log);
      s.out << "log: " << o.log << "\n";
    }
    s.out << "report: " << runtime::WriteReport(r, dir, o.figures) << "\n";
    return r.all_hold() ? 0 : 3;
  } catch (const std::runtime_error& e) {  // a log or report file that cannot be written
    s.err << "rtlplan run: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void AddRunCommand(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* run =
      app.add_subcommand("run", "run a scenario in closed loop: planner, motion, robot, world");
  run->add_option("scenario", o->scenario, "the scenario (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--log", o->log, "write the log here")->check(OutputPath());
  run->add_option("--format", o->format,
                  "log format: csv, or jsonl (a recording the dashboard replays: serve --replay)")
      ->check(CLI::IsMember({"csv", "jsonl"}))
      ->capture_default_str();
  run->add_option("--report", o->report, "report folder (default rtlplan-runs/<scenario>)")
      ->check(OutputPath());
  run->add_option("--duration", o->duration, "seconds, at most 3600 (default: the scenario's)")
      ->check(FiniteIn(1e-3, runtime::Scenario::kMaxDuration));
  run->add_option("--seed", o->seed, "redraw the scenario's random events with this seed (>= 0)")
      ->check(Seed());
  run->add_option("--plant", o->plant, "kinematic (default) or mujoco")
      ->check(CLI::IsMember({"kinematic", "mujoco"}));
  run->add_flag("--pdf", o->figures.pdf, "also write each figure of the report as a PDF");
  run->add_option("--figure-width", o->figures.width_in,
                  "the report's figures' width, in (7: a page; 3.5: one column of two)")
      ->check(FiniteIn(2.0, 20.0))
      ->capture_default_str();
  run->add_option("--set", o->set,
                  "[scene:|spec:]KEY.PATH=VALUE: a value of the scenario (or its scene or spec) "
                  "set as if the file said it, e.g. random.push=3, "
                  "scene:observations.stain.latency=0.1 (repeatable, at most 64)")
      ->allow_extra_args(false);
  run->callback([o, &runner] { runner = [o](Streams& s) { return RunScenario(*o, s); }; });
}

}  // namespace rtlplan::cli
