// Hostile input: files that are not files, writes that
// fail, JSON keys given twice, work and stack budgets, long lines in diagnostics.
#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "rtlplan/core/budget.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/core/file.h"
#include "rtlplan/core/json_keys.h"
#include "rtlplan/core/stack.h"

namespace rtlplan {
namespace {

namespace fs = std::filesystem;

fs::path Scratch() {
  std::string pattern = (fs::temp_directory_path() / "rtlplan_core_XXXXXX").string();
  const char* made = mkdtemp(pattern.data());
  EXPECT_NE(made, nullptr);
  return fs::path(pattern);
}

TEST(HostileFiles, EachKindOfNonFileIsNamedWithoutOpeningIt) {
  const fs::path dir = Scratch();
  const std::string fifo = (dir / "f.npy").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(dir / "loop", dir / "loop");
  std::ofstream(dir / "ok.txt") << "text\n";
  EXPECT_EQ(FileProblem((dir / "ok.txt").string()), "");
  EXPECT_EQ(FileProblem(fifo), "a FIFO (a named pipe), not a regular file");
  EXPECT_EQ(FileProblem("/dev/zero"), "a device, not a regular file");
  EXPECT_EQ(FileProblem(dir.string()), "a directory");
  EXPECT_EQ(FileProblem((dir / "loop").string()), "a loop of symbolic links");
  EXPECT_EQ(FileProblem((dir / "none").string()), "no such file");
  EXPECT_EQ(FileProblem(""), "an empty path");
  EXPECT_EQ(FileProblemSentence("no such file"), "does not exist");
  EXPECT_EQ(FileProblemSentence("a directory"), "is a directory");
  // Reading never blocks on the FIFO (no writer) nor reads /dev/zero for ever.
  std::string bytes;
  std::vector<Diagnostic> diags;
  EXPECT_FALSE(ReadFileBounded(fifo, 1 << 20, bytes, diags, "the demo"));
  EXPECT_FALSE(ReadFileBounded("/dev/zero", 1 << 20, bytes, diags, "the demo"));
  EXPECT_FALSE(ReadFileBounded((dir / "loop").string(), 1 << 20, bytes, diags, "the demo"));
  ASSERT_EQ(diags.size(), 3u);
  EXPECT_EQ(diags[0].message,
            "cannot read the demo: it is a FIFO (a named pipe), not a regular file");
  EXPECT_EQ(diags[1].message, "cannot read the demo: it is a device, not a regular file");
  EXPECT_EQ(diags[2].message, "cannot open the demo: a loop of symbolic links");
  EXPECT_TRUE(ReadFileBounded((dir / "ok.txt").string(), 1 << 20, bytes, diags));
  EXPECT_EQ(bytes, "text\n");
  fs::remove_all(dir);
}

TEST(HostileFiles, AFailedWriteOrAClosedStreamIsAnError) {
  std::string error;
  EXPECT_FALSE(WriteFileChecked("/dev/full", "data", error));
  EXPECT_EQ(error, "cannot write /dev/full: No space left on device");
  EXPECT_FALSE(WriteFileChecked("", "data", error));
  EXPECT_EQ(error, "cannot write '': an empty path");
  EXPECT_FALSE(WriteFileChecked("/dev/null/x", "data", error));
  EXPECT_NE(error.find("cannot write /dev/null/x: "), std::string::npos);
  // A descriptor that is closed (`<&-`) cannot be read.
  const int fd = ::open("/dev/null", O_RDONLY);
  ASSERT_GE(fd, 0);
  ::close(fd);
  std::string bytes;
  EXPECT_FALSE(ReadDescriptorBounded(fd, 1024, bytes, error));
  EXPECT_EQ(error, "Bad file descriptor");
}

TEST(HostileJson, AKeyGivenTwiceInOneObjectIsFound) {
  EXPECT_FALSE(FindDuplicateKey(R"({"type": "pause"})"));
  EXPECT_FALSE(FindDuplicateKey(R"({"a": {"t": 1}, "b": {"t": 2}, "c": [{"t": 1}, {"t": 2}]})"));
  EXPECT_FALSE(FindDuplicateKey(R"({"a": "\"a\": 1, \"a\""})"));  // keys inside strings
  const auto twice = FindDuplicateKey(R"({"type":"pause","type":"reset"})");
  ASSERT_TRUE(twice);
  EXPECT_EQ(twice->key, "type");
  EXPECT_EQ(twice->offset, 16u);
  const auto escaped = FindDuplicateKey(R"({"t": 1, "\u0074": 2})");
  ASSERT_TRUE(escaped);
  EXPECT_EQ(escaped->key, "t");
  const auto nested = FindDuplicateKey(R"([{"x": [1, {"k": 1, "k": 2}]}])");
  ASSERT_TRUE(nested);
  EXPECT_EQ(nested->key, "k");
  // Deep nesting is scanned without recursion.
  EXPECT_FALSE(FindDuplicateKey(std::string(200000, '[') + std::string(200000, ']')));
}

TEST(WorkBudget, StopsAtItsLimitWithAMessageNamingTheOption) {
  WorkBudget budget(1000, "the translation", "--max-work");
  {
    BudgetScope scope(&budget);
    ChargeWork(600);
    EXPECT_EQ(budget.used(), 600u);
    try {
      ChargeWork(600);
      FAIL() << "no BudgetExceeded";
    } catch (const BudgetExceeded& e) {
      EXPECT_STREQ(e.what(),
                   "the translation needs more than 1,000 steps of work (its budget; --max-work "
                   "raises it)");
    }
    EXPECT_TRUE(budget.exhausted());
  }
  EXPECT_EQ(CurrentBudget(), nullptr);
  ChargeWork(1000000);  // no budget: nothing counts
  EXPECT_EQ(WithSeparators(50000000), "50,000,000");
  EXPECT_EQ(WithSeparators(7), "7");
}

// What a thread made with a 256 KB stack sees (Python's threading.stack_size does this).
void* SmallStack(void* out) {
  auto* r = static_cast<std::pair<std::size_t, int>*>(out);
  r->first = StackLeft();
  r->second = NestingLimitForStack(1000);
  return nullptr;
}

TEST(Stack, ALimitFollowsTheStackTheThreadHas) {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  ASSERT_EQ(pthread_attr_setstacksize(&attr, 256 * 1024), 0);
  pthread_t t;
  std::pair<std::size_t, int> seen{0, 0};
  ASSERT_EQ(pthread_create(&t, &attr, SmallStack, &seen), 0);
  pthread_join(t, nullptr);
  pthread_attr_destroy(&attr);
  EXPECT_GT(seen.first, std::size_t{100} << 10);
  EXPECT_LE(seen.first, std::size_t{256} << 10);
  EXPECT_LT(seen.second, 1000);
  EXPECT_LE(static_cast<std::size_t>(seen.second) * kStackPerLevel, std::size_t{256} << 10);
  EXPECT_GE(NestingLimitForStack(1000), seen.second);
}

TEST(Diagnostic, ALongLineIsShownAroundTheCaret) {
  std::string line(300000, 'b');
  line[150000] = 'X';
  Diagnostic d;
  d.source = "<word>";
  d.location = {1, 150001};
  d.message = "here";
  const std::string out = Render(d, line);
  EXPECT_LT(out.size(), 400u);
  const std::size_t text = out.find('\n') + 1;
  const std::size_t marks = out.find('\n', text) + 1;
  const std::size_t x = out.find('X', text);
  const std::size_t caret = out.find('^', marks);
  ASSERT_NE(x, std::string::npos);
  ASSERT_NE(caret, std::string::npos);
  EXPECT_EQ(x - text, caret - marks);  // the caret under the X
  EXPECT_EQ(out.substr(text, 5), "  ...");
  // A short line is shown whole, as before.
  d.location = {1, 3};
  EXPECT_EQ(Render(d, "a bc"), "<word>:1:3: error: here\n  a bc\n    ^\n");
}

TEST(Diagnostic, ALineIndexAgreesWithLocationOf) {
  const std::string text = "a\nbc\n\ndef\r\ng";
  const LineIndex index(text);
  for (std::size_t i = 0; i <= text.size() + 2; ++i)
    EXPECT_EQ(index.At(i), LocationOf(text, i)) << i;
}

}  // namespace
}  // namespace rtlplan
