// libFuzzer target for the dashboard's command bodies (POST /api/command), checked
// by a dashboard that is built but not serving: every body gets an HTTP status and a
// JSON reply with a message; nothing a client sends crashes the checker.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "rtlplan/dashboard/dashboard.h"
#include "rtlplan/runtime/runner.h"

#ifndef RTLPLAN_SOURCE_DIR
#define RTLPLAN_SOURCE_DIR "."
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  static dashboard::Dashboard* board = [] {
    auto sc = runtime::LoadScenarioFile(std::string(RTLPLAN_SOURCE_DIR) + "/examples/whiteboard.yaml");
    auto runner = runtime::Runner::Create(sc.value());
    return new dashboard::Dashboard(std::move(runner).value(), dashboard::ServeOptions{});
  }();
  const std::string body(reinterpret_cast<const char*>(data), size);
  const dashboard::CommandReply reply = board->Command(body);
  // 503: the loop is not running (this dashboard never starts), so commands cannot queue.
  if (reply.status != 200 && reply.status != 400 && reply.status != 413 && reply.status != 422 &&
      reply.status != 503)
    fuzz::Fail("dashboard_command_fuzzer", "an unexpected status", body);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(reply.message);
  } catch (const nlohmann::json::exception&) {
    fuzz::Fail("dashboard_command_fuzzer", "a reply that is not JSON", body);
  }
  if (!j.contains("message") || !j["message"].is_string() || j["message"].get<std::string>().empty())
    fuzz::Fail("dashboard_command_fuzzer", "a reply without a message", body);
  if ((reply.status == 200) != j.value("ok", false))
    fuzz::Fail("dashboard_command_fuzzer", "'ok' disagrees with the status", body);
  return 0;
}
