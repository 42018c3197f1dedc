// `rtlplan bridge SCENARIO` and `rtlplan sim-robot SCENARIO --dds`: the loop against a
// robot over DDS as a ROS 2 peer, and a simulated robot behind the same topics.
#include <atomic>
#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.h"
#include "inputs.h"
#include "rtlplan/bridge/bridge.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/dashboard/dashboard.h"
#include "rtlplan/runtime/recording.h"
#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/scenario.h"

namespace rtlplan::cli {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }

struct BridgeCliOptions {
  std::string scenario;
  std::optional<double> duration;
  std::string report;
  std::string log;
  std::vector<std::string> set;
  std::optional<int> serve;  // the dashboard's port
  bool topics = false;
  // sim-robot
  bool dds = false, lockstep = false;
  double rate = 1000.0, idle = 2.0, wait = 30.0;
};

std::optional<runtime::Scenario> Load(const BridgeCliOptions& o, const char* verb, Streams& s) {
  auto loaded = runtime::LoadScenarioSetting(o.scenario, o.set);
  s.err << RenderFromFiles(loaded.diagnostics());
  if (!loaded.ok()) return std::nullopt;
  runtime::Scenario sc = std::move(loaded).value();
  if (o.duration) {
    sc.duration = *o.duration;
    runtime::DrawEvents(sc);
  }
  if (!bridge::Available()) {
    s.err << "rtlplan " << verb
          << ": error: this build has no DDS bridge (install cyclonedds-dev and cyclonedds-tools, "
             "then reconfigure)\n";
    return std::nullopt;
  }
  return sc;
}

// The topics a ROS 2 side meets, one per line.
int Topics(const runtime::Scenario& sc, Streams& s) {
  auto runner = runtime::Runner::Create(sc);
  s.err << RenderFromFiles(runner.diagnostics());
  if (!runner.ok()) return 2;
  std::vector<std::string> observations;
  for (const auto& o : runner.value()->spec().observations) observations.push_back(o.name);
  const Result<int> domain = bridge::DomainId(sc.bridge);
  s.out << "DDS domain " << (domain.ok() ? std::to_string(domain.value()) : "?") << ", discovery "
        << (sc.bridge.localhost ? "localhost (multicast off, 127.0.0.1 the only peer)"
                                : "network (Cyclone DDS's configuration, CYCLONEDDS_URI)")
        << ", state timeout " << sc.bridge.state_timeout * 1e3 << " ms\n";
  for (const bridge::Endpoint& e : bridge::Endpoints(sc, observations)) {
    s.out << (e.rtlplan_writes ? "  out " : "  in  ") << e.ros_topic << "  " << e.ros_type << "  ("
          << (e.reliable ? "reliable" : "best effort") << ", depth " << e.depth << ")\n"
          << "        " << e.what << "\n";
  }
  return 0;
}

int Bridge(const BridgeCliOptions& o, Streams& s) {
  std::optional<runtime::Scenario> sc = Load(o, "bridge", s);
  if (!sc) return 2;
  if (o.topics) return Topics(*sc, s);
  const std::string dir = o.report.empty()
                              ? (std::filesystem::path("rtlplan-runs") /
                                 (std::filesystem::path(o.scenario).stem().string() + "-bridge"))
                                    .string()
                              : o.report;
  try {
    runtime::MakeOutputFolder(dir);
  } catch (const std::runtime_error& e) {
    s.err << "rtlplan bridge: error: the report (--report): " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  bridge::BridgeOptions bo;
  bo.stop = &g_stop;
  // --serve: the dashboard watches the run (the robot's state paces it).
  std::unique_ptr<dashboard::Dashboard> watcher;
  std::string serve_error;
  if (o.serve) {
    bo.on_start = [&](const runtime::Runner& runner) {
      dashboard::ServeOptions so;
      so.port = *o.serve;
      watcher = dashboard::Dashboard::Watching(runner, so);
      if (!watcher->Start(&serve_error)) {
        watcher.reset();
        s.err << "rtlplan bridge: warning: no dashboard: " << serve_error << "\n";
        return;
      }
    };
    // The address once the page has the run to show (its first tick watched).
    bo.on_tick = [&, told = false](runtime::Session& session) mutable {
      if (!watcher) return;
      watcher->Watch(session);
      if (!told) {
        s.out << "dashboard: http://127.0.0.1:" << watcher->port() << "/ (watching)\n"
              << std::flush;
        told = true;
      }
    };
  }
  // The dashboard stops with the run, before the task it shows goes.
  bo.on_end = [&] {
    if (watcher) {
      watcher->Unwatch();
      watcher->Stop();
    }
  };
  auto run = bridge::RunBridge(*sc, bo);
  s.err << RenderFromFiles(run.diagnostics());
  if (!run.ok()) return 2;
  const bridge::BridgeRun& r = run.value();
  s.out << runtime::Summary(r.result);
  s.out << bridge::Describe(r.stats);
  try {
    if (!o.log.empty()) {
      runtime::WriteLog(r.result, o.log);
      s.out << "log: " << o.log << "\n";
    }
    s.out << "report: " << runtime::WriteReport(r.result, dir) << "\n";
  } catch (const std::runtime_error& e) {
    s.err << "rtlplan bridge: error: " << e.what() << "\n";
    return 2;
  }
  if (r.stats.state_lost) s.err << r.stats.lost << "\n";
  if (r.stats.interrupted) {
    s.err << "rtlplan bridge: interrupted: the run was cut short (the robot was sent a stop)\n";
    return 130;
  }
  return r.ok() ? 0 : 3;
}

int SimRobot(const BridgeCliOptions& o, Streams& s) {
  if (!o.dds) {
    s.err << "rtlplan sim-robot: error: say where the robot is: --dds (its topics are the "
             "scenario's bridge: settings)\n";
    return 2;
  }
  std::optional<runtime::Scenario> sc = Load(o, "sim-robot", s);
  if (!sc) return 2;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  bridge::SimRobotOptions ro;
  ro.lockstep = o.lockstep;
  ro.rate = o.rate;
  ro.idle = o.idle;
  ro.wait_for_bridge = o.wait;
  ro.stop = &g_stop;
  auto run = bridge::RunSimRobot(*sc, ro);
  s.err << RenderFromFiles(run.diagnostics());
  if (!run.ok()) return 2;
  s.out << bridge::Describe(run.value());
  return 0;
}

void AddCommon(CLI::App* c, BridgeCliOptions& o) {
  c->add_option("scenario", o.scenario, "the scenario (YAML; its bridge: section names the topics)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--set", o.set,
                "[scene:|spec:]KEY.PATH=VALUE, as for run (e.g. bridge.domain=7, "
                "bridge.state_timeout=100ms)")
      ->allow_extra_args(false);
}

}  // namespace

void AddBridgeCommands(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<BridgeCliOptions>();
  CLI::App* b = app.add_subcommand(
      "bridge", "run a scenario's planners against a robot over DDS, as a ROS 2 peer");
  AddCommon(b, *o);
  b->add_option("--duration", o->duration, "seconds, at most 3600 (default: the scenario's)")
      ->check(FiniteIn(1e-3, runtime::Scenario::kMaxDuration));
  b->add_option("--report", o->report, "report folder (default rtlplan-runs/<scenario>-bridge)")
      ->check(OutputPath());
  b->add_option("--log", o->log, "write the CSV log here")->check(OutputPath());
  b->add_option("--serve", o->serve,
                "watch the run in the dashboard on this port of 127.0.0.1 (0: any free port)")
      ->check(CLI::Range(0, 65535));
  b->add_flag("--topics", o->topics,
              "print the topics, types and QoS the bridge would use, and stop");
  b->callback([o, &runner] { runner = [o](Streams& s) { return Bridge(*o, s); }; });

  auto r = std::make_shared<BridgeCliOptions>();
  CLI::App* sr = app.add_subcommand(
      "sim-robot", "a simulated robot (the scenario's plant and world) behind the bridge's topics");
  AddCommon(sr, *r);
  sr->add_flag("--dds", r->dds, "on DDS, as a ROS 2 robot (the only kind there is)");
  sr->add_flag("--lockstep", r->lockstep,
               "step only when the command for the last state came: deterministic whatever "
               "the load (default: free-running at --rate)");
  sr->add_option("--rate", r->rate, "Hz of the free-running plant")
      ->check(FiniteIn(10, 5000))
      ->capture_default_str();
  sr->add_option("--idle", r->idle, "s without a command after the first: stop")
      ->check(FiniteIn(0.01, 600))
      ->capture_default_str();
  sr->add_option("--wait", r->wait, "s to wait for the bridge's first command")
      ->check(FiniteIn(0.01, 3600))
      ->capture_default_str();
  sr->add_option("--duration", r->duration,
                 "the scenario's duration, s, as the bridge is given it (the robot runs until "
                 "the bridge stops, at most twice that)")
      ->check(FiniteIn(1e-3, runtime::Scenario::kMaxDuration));
  sr->callback([r, &runner] { runner = [r](Streams& s) { return SimRobot(*r, s); }; });
}

}  // namespace rtlplan::cli
