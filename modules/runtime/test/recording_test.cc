// Recordings (recording.h): what `rtlplan run --format jsonl` writes is what
// `rtlplan serve --replay` reads back, frame for frame; every frame agrees with the
// planner's own account (the set holds the committed state, the plan starts there,
// the set's size is the one the planner counts); every switch is in it, explained;
// a damaged file is refused with its line and column. (A replay served:
// apps/dashboard/test/dashboard_test.cc.)
#include "rtlplan/runtime/recording.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path d =
      fs::temp_directory_path() / ("rtlplan_recording_test_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// One recorded run of the whiteboard on the authors' 45-state automaton, shared by the
// tests: 16 s, with the first switches, the choice of the left half at 0 s and of the
// right half at 15 s.
struct Recorded {
  fs::path path;
  RunResult result;
  std::string text;
};
const Recorded& Whiteboard() {
  static const Recorded r = [] {
    Recorded out;
    out.path = TempDir() / "whiteboard.jsonl";
    auto sc =
        LoadScenarioFile((testing::SourceDir() / "examples/whiteboard_authors.yaml").string());
    EXPECT_TRUE(sc.ok());
    auto runner = std::move(Runner::Create(sc.value())).value();
    RunOptions o;
    o.duration = 16.0;
    out.result = RecordRun(*runner, out.path.string(), o);
    out.text = Slurp(out.path);
    return out;
  }();
  return r;
}

TEST(Recording, ReadsBackWhatARunWroteFrameForFrame) {
  const Recorded& w = Whiteboard();
  const auto read = ReadRecording(w.path.string());
  ASSERT_TRUE(read.ok()) << (read.diagnostics().empty() ? "" : read.diagnostics()[0].message);
  const Recording& rec = read.value();
  EXPECT_EQ(rec.frames, 1601u);  // t = 0, then every 10 ms for 16 s
  EXPECT_DOUBLE_EQ(rec.duration, 16.0);
  const Json page = Json::parse(rec.json);
  ASSERT_EQ(page["frames"].size(), rec.frames);
  EXPECT_EQ(page["info"]["automaton"]["states"], 45);
  // What each behaviour does, for the page's labels: a motion, or a reach's target and ε.
  EXPECT_EQ(page["info"]["behaviours"][0]["motion"], "wipe_left");
  EXPECT_EQ(page["info"]["behaviours"][2]["target"], "stain");
  EXPECT_EQ(page["info"]["behaviours"][2]["epsilon"], 0.05);
  EXPECT_EQ(page["info"]["behaviours"][3]["at"], "stain");
  EXPECT_EQ(page["info"]["workspace"]["max"], Json::array({0.8, 0.7, 0.8}));
  EXPECT_EQ(page["path"], w.path.string());
  // What the file says, line by line, is what the page gets (the reader drops nothing it checks).
  const auto lines = Lines(w.text);
  ASSERT_EQ(lines.size(), rec.frames + 2);  // header, frames, end
  for (std::size_t k = 0; k < rec.frames; ++k) {
    const Json f = Json::parse(lines[k + 1]);
    EXPECT_EQ(page["frames"][k], f) << "frame " << k;
  }
  // Every frame agrees with the planner; every switch of the run is in the frames,
  // explained; so is every event that happened.
  Json set, enabled;
  std::size_t switches = 0, events = 0;
  for (const Json& f : page["frames"]) {
    if (f.contains("set")) set = f["set"];
    if (f.contains("enabled")) enabled = f["enabled"];
    ASSERT_FALSE(set.is_null());
    EXPECT_EQ(set.size(), f["state_set"].get<std::size_t>()) << "t = " << f["t"];
    if (f["t"] > 0) {  // before the first tick the planner has decided nothing: an empty set
      EXPECT_NE(std::find(set.begin(), set.end(), f["state"]), set.end()) << "t = " << f["t"];
    }
    EXPECT_EQ(f["plan"][0], f["state"]);
    EXPECT_EQ(f["joints"].size(), 10u);
    EXPECT_EQ(f["joints"][9], f["x"]) << "the tool ends the chain";
    EXPECT_EQ(f["R"].size(), 9u);
    EXPECT_EQ(f["f_cmd"].size(), 3u);
    for (const Json& s : f.value("switches", Json::array())) {
      ASSERT_LT(switches, w.result.switches.size());
      EXPECT_NEAR(s["t"].get<double>(), w.result.switches[switches].first, 1e-9);
      EXPECT_EQ(s["to"],
                w.result.behaviours[static_cast<std::size_t>(w.result.switches[switches].second)]);
      EXPECT_NE(s["reason"].get<std::string>().find("takes edge"), std::string::npos)
          << s["reason"];
      EXPECT_FALSE(s["set"].empty());
      EXPECT_LE(s["t"].get<double>(), f["t"].get<double>());
      ++switches;
    }
    events += f.value("events", Json::array()).size();
  }
  EXPECT_EQ(switches, w.result.switches.size());
  EXPECT_GE(switches, 2u);  // to a at the start, to b at 15 s
  std::size_t happened = 0;
  for (const auto& e : w.result.events) happened += e.t <= 16.0;
  EXPECT_EQ(events, happened);
  // The end: the run's verdicts, in the one list's order.
  const auto verdicts = w.result.Verdicts();
  ASSERT_EQ(page["end"]["verdicts"].size(), verdicts.size());
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    EXPECT_EQ(page["end"]["verdicts"][i]["name"], verdicts[i].name);
    EXPECT_EQ(page["end"]["verdicts"][i]["holds"], verdicts[i].holds);
  }
  EXPECT_EQ(page["end"]["all_hold"], w.result.all_hold());
}

// A damaged copy of the recording: (what was done, the text, the line, the column or
// 0 for any, what the message must say, and the key whose first occurrence on the line
// the column must point at, if any).
struct Damage {
  std::string what, text;
  int line, column;
  std::string says, key = "";
};

// A JSON value nested `depth` lists deep.
std::string Nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') +
         std::string(static_cast<std::size_t>(depth), ']');
}

// 200,001 frames (258 MB) were parsed for 21 s before the refusal; the
// lines are counted first.
TEST(Recording, TooManyFramesAreRefusedBeforeAnyIsParsed) {
  std::string text = Lines(Whiteboard().text)[0] + "\n";
  for (int i = 0; i < 200001; ++i) text += "{}\n";
  text += "{\"end\": {}}\n";
  const auto r = ParseRecording(text, "big.jsonl");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].location.line, 200003);
  EXPECT_NE(r.diagnostics()[0].message.find("at most 200000 frames"), std::string::npos)
      << r.diagnostics()[0].message;
  // A FIFO is refused without being opened (it blocked for ever).
  const fs::path fifo = TempDir() / "fifo.jsonl";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const auto f = ReadRecording(fifo.string());
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.diagnostics()[0].message.find("a FIFO (a named pipe)"), std::string::npos);
}

TEST(Recording, RefusesADamagedFileWithItsLineAndColumn) {
  const Recorded& w = Whiteboard();
  const auto lines = Lines(w.text);
  auto with = [&](std::size_t i, const std::string& line) {
    auto l = lines;
    l[i] = line;
    return Join(l);
  };
  auto edited = [&](std::size_t i, const std::function<void(Json&)>& edit) {
    Json j = Json::parse(lines[i]);
    edit(j);
    return with(i, j.dump());
  };
  auto first = Json::parse(lines[1]);
  std::vector<Damage> cases = {
      {"empty", "", 1, 0, "empty"},
      {"no header", Join({lines.begin() + 1, lines.end()}), 1, 0, "not an rtlplan recording"},
      {"another version", edited(0, [](Json& j) { j["rtlplan_recording"] = 2; }), 1, 0,
       "version 1, not 2"},
      {"cut in the middle of a line", with(5, lines[5].substr(0, 40)), 6, 41, "not JSON"},
      {"a stray comma", with(3, "{\"t\": 0.02,, \"x\": 1}"), 4, 12, "not JSON"},
      {"time goes back", edited(4, [](Json& j) { j["t"] = 0.001; }), 5, 0, "goes back in time"},
      {"a state the automaton lacks", edited(3, [](Json& j) { j["state"] = 45; }), 4, 0,
       "'state' must be a whole number below 45", "state"},
      {"a negative state", edited(3, [](Json& j) { j["state"] = -1; }), 4, 0,
       "'state' must be a whole number below 45"},
      {"a behaviour the header lacks", edited(3, [](Json& j) { j["behaviour"] = "dance"; }), 4, 0,
       "'dance' is not one of the header's"},
      {"a huge number", edited(3, [](Json& j) { j["x"][0] = 1e300; }), 4, 0,
       "'x' must be a finite number", "x"},
      {"a plan longer than any walk",
       edited(3, [](Json& j) { j["plan"] = Json(std::vector<int>(45 * 6 + 2, 0)); }), 4, 0,
       "'plan' must be a list of at most 271", "plan"},
      {"joint angles nested a million deep",
       with(3,
            [&] {
              const std::string l = lines[3];
              const auto at = l.find("\"q\":") + 4;
              return l.substr(0, at) + "[" + Nested(1000000) + "]" + l.substr(l.find(']', at) + 1);
            }()),
       4, 0, "'q' must be a list of 7 joint angles", "q"},
      {"a state nested a million deep",
       with(3,
            [&] {
              const std::string l = lines[3];
              const auto at = l.find("\"state\":") + 8;
              return l.substr(0, at) + Nested(1000000) + l.substr(l.find(',', at));
            }()),
       4, 0, "got a list", "state"},
      {"a version nested a million deep", "{\"rtlplan_recording\":" + Nested(1000000) + "}\n", 1, 0,
       "not a list"},
      {"a missing field", edited(3, [](Json& j) { j.erase("joints"); }), 4, 0, "has no 'joints'"},
      {"a missing observation", edited(3, [](Json& j) { j["sigma"].erase("y"); }), 4, 0,
       "'sigma' must give every observation"},
      {"too many visuals",
       edited(1,
              [&](Json& j) {
                j["visuals"] = Json::array();
                for (int i = 0; i <= sim::kMaxVisuals; ++i)
                  j["visuals"].push_back(first["visuals"][0]);
              }),
       2, 0, "at most " + std::to_string(sim::kMaxVisuals)},
      {"a shape that is none", edited(1, [](Json& j) { j["visuals"][0]["shape"] = "torus"; }), 2, 0,
       "shape must be box"},
      {"a first frame not whole", edited(1, [](Json& j) { j.erase("set"); }), 2, 0,
       "first frame must be whole"},
      {"a set with a state too many", edited(1, [](Json& j) { j["set"].push_back(99); }), 2, 0,
       "a state of 'set'"},
      {"a line after the end", Join(lines) + lines[2] + "\n", static_cast<int>(lines.size()) + 1, 0,
       "nothing may follow the end"},
      {"an automaton edge to nowhere",
       edited(0, [](Json& j) { j["info"]["automaton"]["edges"][0]["to"] = 1000; }), 1, 0,
       "an edge's 'to' must be a whole number below 45"},
      {"an observation twice",
       edited(0,
              [](Json& j) { j["info"]["observations"].push_back(j["info"]["observations"][0]); }),
       1, 0, "listed twice"},
      {"a switch to nothing", edited(2, [](Json& j) { j["switches"][0]["to"] = "fly"; }), 3, 0,
       "a switch to 'fly'"},
      {"the header only", lines[0] + "\n", 1, 0, "no frames"},
      // An edge label that is no formula, a key given twice, no scene.
      {"an edge label that is not a formula",
       edited(0, [](Json& j) { j["info"]["automaton"]["edges"][0]["label"] = "G ("; }), 1, 0,
       "an edge's label 'G (' is not a formula"},
      {"a temporal edge label",
       edited(0, [](Json& j) { j["info"]["automaton"]["edges"][0]["label"] = "F y"; }), 1, 0,
       "is not a Boolean formula"},
      {"an edge label naming another proposition",
       edited(0, [](Json& j) { j["info"]["automaton"]["edges"][0]["label"] = "y & zz"; }), 1, 0,
       "names 'zz', neither a behaviour nor an observation"},
      {"a header without its scene", edited(0, [](Json& j) { j["info"].erase("scene"); }), 1, 0,
       "has no 'scene'"},
      {"a key given twice", with(3, "{\"t\":0.0," + lines[3].substr(1)), 4, 0,
       "the key 't' is given twice in one object"},
      // The barriers' volumes and the tool's orientation (what the page's 3-D view draws).
      {"a barrier of no known kind", edited(1, [](Json& j) { j["barriers"][0]["kind"] = "cone"; }),
       2, 0, "a barrier's kind must be half_space, sphere or capsule, got 'cone'"},
      {"a half-space without its offset", edited(1, [](Json& j) { j["barriers"][0].erase("d"); }),
       2, 0, "a half-space has no 'd'"},
      {"a rotation of 8 numbers", edited(3, [](Json& j) { j["R"].erase(0); }), 4, 0,
       "'R' must be a list of 9 numbers"},
      {"a commanded force too large", edited(3, [](Json& j) { j["f_cmd"][2] = 1e7; }), 4, 0,
       "'f_cmd' must be a finite number", "f_cmd"},
  };
  for (const Damage& c : cases) {
    const auto r = ParseRecording(c.text, "damaged.jsonl");
    ASSERT_FALSE(r.ok()) << c.what;
    ASSERT_EQ(r.diagnostics().size(), 1u) << c.what;
    const Diagnostic& d = r.diagnostics()[0];
    EXPECT_EQ(d.source, "damaged.jsonl") << c.what;
    EXPECT_EQ(d.location.line, c.line) << c.what << ": " << d.message;
    if (c.column > 0) {
      EXPECT_EQ(d.location.column, c.column) << c.what << ": " << d.message;
    }
    if (!c.key.empty()) {
      const std::string line = Lines(c.text)[static_cast<std::size_t>(c.line - 1)];
      EXPECT_EQ(d.location.column, static_cast<int>(line.find("\"" + c.key + "\"")) + 1)
          << c.what << ": the column of '" << c.key << "'";
    }
    EXPECT_NE(d.message.find(c.says), std::string::npos) << c.what << ": " << d.message;
  }
  // A plan may be longer than the automaton has states (a walk visits a state once per
  // behaviour running), and still be read.
  {
    const auto r = ParseRecording(
        edited(3, [](Json& j) { j["plan"] = Json(std::vector<int>(60, 0)); }), "long.jsonl");
    EXPECT_TRUE(r.ok()) << (r.diagnostics().empty() ? "" : r.diagnostics()[0].message);
  }
  // A recording made before the 3-D view drew barriers, forces and frames still reads.
  {
    const auto r = ParseRecording(edited(0,
                                         [](Json& j) {
                                           j["info"].erase("workspace");
                                           for (Json& b : j["info"]["behaviours"]) {
                                             b.erase("motion");
                                             b.erase("target");
                                           }
                                         }),
                                  "older.jsonl");
    EXPECT_TRUE(r.ok()) << (r.diagnostics().empty() ? "" : r.diagnostics()[0].message);
    auto older = lines;
    for (std::size_t i = 1; i + 1 < older.size(); ++i) {
      Json f = Json::parse(older[i]);
      for (const char* key : {"R", "f_cmd", "barriers"}) f.erase(key);
      older[i] = f.dump();
    }
    EXPECT_TRUE(ParseRecording(Join(older), "older.jsonl").ok());
  }
  // Without its end line (a run cut short) a recording still replays, without verdicts.
  auto cut = lines;
  cut.pop_back();
  const auto r = ParseRecording(Join(cut), "cut.jsonl");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(Json::parse(r.value().json)["end"].is_null());
  // A folder, a missing file.
  EXPECT_NE(ReadRecording(TempDir().string()).diagnostics().at(0).message.find("a directory"),
            std::string::npos);
  EXPECT_NE(ReadRecording((TempDir() / "none.jsonl").string())
                .diagnostics()
                .at(0)
                .message.find("cannot open"),
            std::string::npos);
}

}  // namespace
}  // namespace rtlplan::runtime

namespace rtlplan::runtime {
namespace {

// A scene the format accepts at its limits: a wipeable body whose name has 64 characters,
// and 40 more bodies (more than the 32 visuals a frame once held). Every visual of every
// frame names what it draws in full, as the scene does, so the page's pick (its set of
// the scene's wipeable bodies' names, view3d.js) finds the long name; none is left out.
TEST(Recording, AVisualNamesItsBodyInFullAndEveryBodyIsDrawn) {
  const fs::path dir = TempDir() / "long_names";
  fs::create_directories(dir);
  const std::string long_name(64, 'b');
  std::string scene = Slurp(testing::SourceDir() / "examples/whiteboard/scene.yaml");
  for (std::size_t at = scene.find("board"); at != std::string::npos;
       at = scene.find("board", at + long_name.size()))
    scene.replace(at, 5, long_name);
  std::string extra = "  # 40 more bodies\n";
  for (int i = 0; i < 40; ++i)
    extra += "  post_" + std::to_string(i) + ": {sphere: {center: [0.1, " +
             std::to_string(-0.6 + 0.03 * i) + ", 0.5], radius: 0.005}}\n";
  scene.replace(scene.find("holdables:"), 0, extra);
  std::ofstream(dir / "scene.yaml") << scene;
  const fs::path ex = testing::SourceDir() / "examples";
  std::ofstream(dir / "scenario.yaml")
      << "name: long names\nspec: " << (ex / "whiteboard/whiteboard.yaml").string()
      << "\nscene: scene.yaml\nduration: 1\nmotions:\n"
      << "  wipe_left: " << (ex / "models/wipe_left.json").string() << "\n"
      << "  wipe_right: " << (ex / "models/wipe_right.json").string() << "\n"
      << "  wipe_stain: {model: " << (ex / "models/wipe_stain.json").string() << ", at: stain}\n"
      << "events:\n  - {t: 0.1, stain: [0.45, 0.25], radius: 0.03}\n";
  auto sc = LoadScenarioFile((dir / "scenario.yaml").string());
  ASSERT_TRUE(sc.ok()) << (sc.diagnostics().empty() ? "" : sc.diagnostics()[0].message);
  ASSERT_EQ(sc.value().scene.bodies.size(), 41u);
  auto runner = std::move(Runner::Create(sc.value())).value();
  RunOptions o;
  o.duration = 1.0;
  const fs::path path = dir / "run.jsonl";
  RecordRun(*runner, path.string(), o);
  const auto read = ReadRecording(path.string());
  ASSERT_TRUE(read.ok()) << (read.diagnostics().empty() ? "" : read.diagnostics()[0].message);
  const Json page = Json::parse(read.value().json);
  // The live page's pickable set: the scene's wipeable bodies' names, from the info the
  // run wrote (the one /api/info serves; a replay drops the scene's controls).
  const Json header = Json::parse(Lines(Slurp(path)).at(0));
  std::set<std::string> pickable;
  for (const Json& b : header["info"]["scene"]["bodies"])
    if (b.value("wipeable", false)) pickable.insert(b["name"].get<std::string>());
  ASSERT_EQ(pickable, std::set<std::string>{long_name});
  Json visuals;
  bool stain_seen = false;
  for (const Json& f : page["frames"]) {
    if (!f.contains("visuals")) continue;
    visuals = f["visuals"];
    for (const Json& v : visuals) stain_seen = stain_seen || v["role"] == "stain";
  }
  int bodies = 0, picked = 0;
  for (const Json& v : visuals) {
    if (v["role"] != "body") continue;
    ++bodies;
    picked += pickable.count(v["name"].get<std::string>()) ? 1 : 0;
  }
  EXPECT_EQ(bodies, 41);  // every body drawn, past the old 32
  EXPECT_EQ(picked, 1);   // the long-named board is the one the page can pick
  EXPECT_TRUE(stain_seen);
}

}  // namespace
}  // namespace rtlplan::runtime
