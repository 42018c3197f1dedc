// `rtlplan run SCENARIO`: one closed-loop episode, its log and its report.
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/runtime/scenario.h"

namespace rtlplan::cli {

namespace {

struct RunCliOptions {
  std::string scenario;
  std::string log;
  std::string format = "csv";
  std::string report;
  double duration = 0;
  std::int64_t seed = -1;
  std::string plant;
};

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return in ? std::string(std::istreambuf_iterator<char>(in), {}) : std::string();
}

int RunScenario(const RunCliOptions& o, Streams& s) {
  auto loaded = runtime::LoadScenarioFile(o.scenario);
  if (!loaded.ok()) {
    s.err << Render(loaded.diagnostics(), FileText(o.scenario));
    return 1;
  }
  runtime::Scenario sc = std::move(loaded).value();
  if (!o.plant.empty()) sc.plant = o.plant;
  if (o.duration > 0) sc.duration = o.duration;
  if (o.seed >= 0) sc.random.seed = static_cast<std::uint64_t>(o.seed);
  if (o.seed >= 0 || o.duration > 0) runtime::DrawEvents(sc);  // redraw the random events
  auto runner = runtime::Runner::Create(sc);
  if (!runner.ok()) {
    s.err << Render(runner.diagnostics(), "");
    return 1;
  }
  const runtime::RunResult r = runner.value()->Run();
  s.out << runtime::Summary(r);
  if (!o.log.empty()) {
    runtime::WriteLog(
        r, o.log, o.format == "jsonl" ? runtime::LogFormat::kJsonLines : runtime::LogFormat::kCsv);
    s.out << "log: " << o.log << "\n";
  }
  const std::string dir =
      o.report.empty()
          ? (std::filesystem::path("rtlplan-runs") / std::filesystem::path(o.scenario).stem())
                .string()
          : o.report;
  s.out << "report: " << runtime::WriteReport(r, dir) << "\n";
  return r.all_hold() ? 0 : 3;
}

}  // namespace

void AddRunCommand(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* run =
      app.add_subcommand("run", "run a scenario in closed loop: planner, motion, robot, world");
  run->add_option("scenario", o->scenario, "the scenario (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--log", o->log, "write the log here");
  run->add_option("--format", o->format, "log format: csv or jsonl")
      ->check(CLI::IsMember({"csv", "jsonl"}))
      ->capture_default_str();
  run->add_option("--report", o->report, "report folder (default rtlplan-runs/<scenario>)");
  run->add_option("--duration", o->duration, "seconds (default: the scenario's)");
  run->add_option("--seed", o->seed, "redraw the scenario's random events with this seed");
  run->add_option("--plant", o->plant, "kinematic (default) or mujoco");
  run->callback([o, &runner] { runner = [o](Streams& s) { return RunScenario(*o, s); }; });
}

}  // namespace rtlplan::cli
