// Runs the fuzz target on files (each whole, then line by line) and on every
// file of the directories given: the regression replay that runs in `make test`.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int Replay(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  int n = 1;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(line.data()), line.size());
    ++n;
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  int inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p)) {
        if (e.is_regular_file()) inputs += Replay(e.path());
      }
    } else if (std::filesystem::exists(p)) {
      inputs += Replay(p);
    } else {
      std::fprintf(stderr, "replay: no such file %s\n", argv[i]);
      return 1;
    }
  }
  std::printf("replayed %d inputs without a failure\n", inputs);
  return inputs > 0 ? 0 : 1;
}
