// `rtlplan serve SCENARIO`: the closed loop live, with the dashboard.
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include "commands.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/dashboard/dashboard.h"
#include "rtlplan/runtime/recording.h"
#include "rtlplan/runtime/runner.h"

namespace rtlplan::cli {

namespace {

struct ServeCliOptions {
  std::string scenario;
  std::string host = "127.0.0.1";
  int port = 8080;
  double speed = 1.0;
  std::string plant;
  std::vector<std::string> allowed_hosts;
  std::string replay, compare;
};

std::atomic<bool> g_stop{false};

int Serve(const ServeCliOptions& o, Streams& s) {
  // The options first, by the dashboard's own rules (it checks them again).
  dashboard::ServeOptions so;
  so.host = o.host;
  so.port = o.port;
  so.speed = o.speed;
  so.allowed_hosts = o.allowed_hosts;
  if (const std::string problem = dashboard::CheckServeOptions(so); !problem.empty()) {
    s.err << "rtlplan serve: error: " << problem << "\n";
    return 2;
  }
  std::unique_ptr<dashboard::Dashboard> made;
  std::string title;
  if (!o.replay.empty()) {
    // Recorded runs (rtlplan run --log FILE --format jsonl), checked before serving.
    std::vector<runtime::Recording> runs;
    for (const std::string& path : {o.replay, o.compare}) {
      if (path.empty()) continue;
      auto read = runtime::ReadRecording(path);
      s.err << RenderFromFiles(read.diagnostics());
      if (!read.ok()) return 2;
      runs.push_back(std::move(read).value());
    }
    title = "replay of " + o.replay + (o.compare.empty() ? "" : " and " + o.compare);
    made = std::make_unique<dashboard::Dashboard>(std::move(runs), so);
  } else {
    auto loaded = runtime::LoadScenarioFile(o.scenario);
    s.err << RenderFromFiles(loaded.diagnostics());
    if (!loaded.ok()) return 2;
    runtime::Scenario sc = std::move(loaded).value();
    if (!o.plant.empty()) sc.plant = o.plant;
    auto runner = runtime::Runner::Create(sc);
    s.err << RenderFromFiles(runner.diagnostics());
    if (!runner.ok()) return 2;
    title = sc.name.empty() ? sc.scene.name : sc.name;
    made = std::make_unique<dashboard::Dashboard>(std::move(runner).value(), so);
  }
  dashboard::Dashboard& d = *made;
  std::string error;
  if (!d.Start(&error)) {
    s.err << "rtlplan serve: error: " << error << "\n";
    return 1;
  }
  // An address the page answers under: a wildcard's is the loopback one, IPv6 in brackets.
  const bool wildcard = o.host == "0.0.0.0" || o.host == "::";
  const std::string shown = wildcard                                ? std::string("127.0.0.1")
                            : o.host.find(':') != std::string::npos ? "[" + o.host + "]"
                                                                    : o.host;
  s.out << "rtlplan serve: " << title << " on http://" << shown << ":" << d.port()
        << "/ (Ctrl-C to stop)" << std::endl;
  // The signal handlers only raise a flag (async-signal-safe); this thread stops.
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  d.Stop();
  return 0;
}

}  // namespace

void AddServeCommand(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<ServeCliOptions>();
  CLI::App* serve = app.add_subcommand("serve", "run a scenario live with the web dashboard");
  CLI::Option* scenario =
      serve->add_option("scenario", o->scenario, "the scenario (YAML)")->check(CLI::ExistingFile);
  CLI::Option* replay =
      serve
          ->add_option("--replay", o->replay,
                       "show a recorded run instead (rtlplan run --log FILE --format jsonl)")
          ->check(CLI::ExistingFile)
          ->excludes(scenario);
  serve->add_option("--compare", o->compare, "with --replay: a second recording, overlaid")
      ->check(CLI::ExistingFile)
      ->needs(replay);
  serve->add_option("--host", o->host, "address to listen on")->capture_default_str();
  serve->add_option("--port", o->port, "port, 1 to 65535 (0: any free one)")->capture_default_str();
  serve->add_option("--speed", o->speed, "simulated seconds per second, 0.05 to 20")
      ->capture_default_str();
  serve->add_option("--allow-host", o->allowed_hosts,
                    "another host name the page may be opened under (repeatable); by default "
                    "only 127.0.0.1, localhost, [::1] and --host");
  serve->add_option("--plant", o->plant, "kinematic (default) or mujoco");
  serve->callback([o, &runner, scenario, replay] {
    if (scenario->count() == 0 && replay->count() == 0)
      throw CLI::RequiredError("a scenario, or --replay LOG");
    runner = [o](Streams& s) { return Serve(*o, s); };
  });
}

}  // namespace rtlplan::cli
