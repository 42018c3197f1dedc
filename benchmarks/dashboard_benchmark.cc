// What watching costs the live loop: the dashboard runs the whiteboard at 20 times real
// time (frames at 30 Hz), with no client and with three clients reading the event
// stream; the loop's mean wall time per 1 ms tick, the simulated seconds per wall
// second, the time to make a frame, and the frames each client received. Alternating
// runs, medians of 3. With two CPUs or more, the dashboard's threads (the loop, the
// request and stream threads) run on CPU 1 and the clients, which stand for browsers
// elsewhere, on CPU 0: the two CPUs of the machine this was measured on run ~30 %
// apart, and a loop the scheduler moves between them would measure that instead.
//   dashboard_benchmark [SECONDS_PER_RUN]
// rtlplan's headers (Eigen) before httplib's: glibc's <resolv.h>, which it includes,
// defines _res, a name Eigen uses.
#include "rtlplan/dashboard/dashboard.h"
#include "rtlplan/runtime/scenario.h"

#include <httplib.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace rtlplan;

// Pins the calling thread (and the threads it starts later) to one CPU, when there are two.
bool Pin(int cpu) {
  if (sysconf(_SC_NPROCESSORS_ONLN) < 2) return false;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

struct Run {
  double tick_us = 0, rate = 0, frame_us = 0, messages = 0, fewest = 0;
};

std::string Token(int port) {
  httplib::Client c("127.0.0.1", port);
  const auto page = c.Get("/");
  const std::string key = "name=\"rtlplan-token\" content=\"";
  const std::size_t at = page ? page->body.find(key) : std::string::npos;
  return at == std::string::npos ? "" : page->body.substr(at + key.size(), 32);
}

Run Measure(int clients, double seconds) {
  auto sc =
      runtime::LoadScenarioFile(std::string(RTLPLAN_SOURCE_DIR) + "/examples/whiteboard.yaml");
  auto runner = runtime::Runner::Create(sc.value());
  dashboard::ServeOptions o;
  o.port = 0;
  o.speed = 20.0;
  dashboard::Dashboard d(std::move(runner).value(), o);
  std::string error;
  if (!d.Start(&error)) {
    std::fprintf(stderr, "dashboard_benchmark: %s\n", error.c_str());
    std::exit(1);
  }
  const std::string token = Token(d.port());
  std::atomic<bool> stop{false};
  std::vector<std::thread> watchers;
  std::vector<long> received(static_cast<std::size_t>(clients), 0);
  for (int i = 0; i < clients; ++i) {
    watchers.emplace_back([&, i] {
      Pin(0);
      httplib::Client c("127.0.0.1", d.port());
      c.set_read_timeout(2, 0);
      c.Get("/api/stream?token=" + token, [&](const char* data, std::size_t n) {
        for (std::size_t k = 0; k + 1 < n; ++k)
          received[static_cast<std::size_t>(i)] += data[k] == '\n' && data[k + 1] == '\n';
        return !stop.load();
      });
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // warm-up
  const auto a = d.Stats();
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const auto b = d.Stats();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stop = true;
  d.Stop();
  for (auto& w : watchers) w.join();
  Run r;
  r.tick_us =
      (b.tick_us * static_cast<double>(b.ticks) - a.tick_us * static_cast<double>(a.ticks)) /
      static_cast<double>(std::max<std::uint64_t>(1, b.ticks - a.ticks));
  r.rate = (b.sim_seconds - a.sim_seconds) / wall;
  r.frame_us = b.frame_us;
  for (long m : received) r.messages += static_cast<double>(m) / std::max(1, clients);
  r.fewest = received.empty()
                 ? 0
                 : static_cast<double>(*std::min_element(received.begin(), received.end()));
  return r;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  const bool pinned = Pin(1);
  std::vector<double> tick[2], rate[2], frame[2], messages[2];
  for (int rep = 0; rep < 3; ++rep) {
    for (int k = 0; k < 2; ++k) {
      const Run r = Measure(k == 0 ? 0 : 3, seconds);
      tick[k].push_back(r.tick_us);
      rate[k].push_back(r.rate);
      frame[k].push_back(r.frame_us);
      messages[k].push_back(r.messages);
      if (k == 1 && r.fewest == 0) {  // the stream is broken: not a measurement
        std::fprintf(stderr, "dashboard_benchmark: a streaming client received no frame\n");
        return 1;
      }
    }
  }
  std::printf(
      "dashboard loop, whiteboard at 20x real time, frames at 30 Hz (%.1f s per run, "
      "medians of 3%s)\n",
      seconds, pinned ? "; the dashboard on CPU 1, the clients on CPU 0" : "");
  std::printf("%-22s %14s %16s %16s %22s\n", "clients", "us per tick", "sim s per s",
              "us per frame", "frames per client");
  for (int k = 0; k < 2; ++k)
    std::printf("%-22s %14.3f %16.2f %16.1f %22.0f\n", k == 0 ? "none" : "3 streaming",
                Median(tick[k]), Median(rate[k]), Median(frame[k]), Median(messages[k]));
  return 0;
}
