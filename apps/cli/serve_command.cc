// `rtlplan serve SCENARIO`: the closed loop live, with the dashboard.
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>
#include <thread>

#include "commands.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/dashboard/dashboard.h"
#include "rtlplan/runtime/runner.h"

namespace rtlplan::cli {

namespace {

struct ServeCliOptions {
  std::string scenario;
  std::string host = "127.0.0.1";
  int port = 8080;
  double speed = 1.0;
  std::string plant;
};

std::atomic<bool> g_stop{false};

int Serve(const ServeCliOptions& o, Streams& s) {
  auto loaded = runtime::LoadScenarioFile(o.scenario);
  if (!loaded.ok()) {
    std::ifstream in(o.scenario, std::ios::binary);
    s.err << Render(loaded.diagnostics(), std::string(std::istreambuf_iterator<char>(in), {}));
    return 1;
  }
  runtime::Scenario sc = std::move(loaded).value();
  if (!o.plant.empty()) sc.plant = o.plant;
  auto runner = runtime::Runner::Create(sc);
  if (!runner.ok()) {
    s.err << Render(runner.diagnostics(), "");
    return 1;
  }
  dashboard::ServeOptions so;
  so.host = o.host;
  so.port = o.port;
  so.speed = o.speed;
  dashboard::Dashboard d(std::move(runner).value(), so);
  std::string error;
  if (!d.Start(&error)) {
    s.err << "rtlplan serve: error: " << error << "\n";
    return 1;
  }
  s.out << "rtlplan serve: " << (sc.name.empty() ? sc.world : sc.name) << " on http://" << o.host
        << ":" << d.port() << "/ (Ctrl-C to stop)" << std::endl;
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
  serve->add_option("scenario", o->scenario, "the scenario (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  serve->add_option("--host", o->host, "address to listen on")->capture_default_str();
  serve->add_option("--port", o->port, "port (0: any free one)")->capture_default_str();
  serve->add_option("--speed", o->speed, "simulated seconds per second")->capture_default_str();
  serve->add_option("--plant", o->plant, "kinematic (default) or mujoco");
  serve->callback([o, &runner] { runner = [o](Streams& s) { return Serve(*o, s); }; });
}

}  // namespace rtlplan::cli
