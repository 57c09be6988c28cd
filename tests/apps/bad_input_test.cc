// The corpus of bad inputs (tests/data/bad_input/cases.txt): each gets its documented exit code,
// one line on stderr naming the problem, and never a hang, a crash or an "internal error".
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace {

namespace fs = std::filesystem;

using ihm::testing::CountLines;
using ihm::testing::ReadAll;

const fs::path kRoot = IHM_SOURCE_ROOT;
const fs::path kCorpus = kRoot / "tests" / "data" / "bad_input";

struct Case {
  int line = 0;
  int code = 0;
  std::string word;
  std::string arguments;
};

std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return {};
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

// The variables every case and set-up line sees (tests/data/bad_input/README.md).
std::string Environment(const fs::path& scratch) {
  return "export R='" + kRoot.string() + "' D='" + kCorpus.string() + "' W='" + scratch.string() +
         "' T=primitives/009_gelatin_box/pivot-30 S=scenes/open_air.json L='" +
         (kRoot / "tests/data/formats/log.example.jsonl").string() + "'; ";
}

struct Corpus {
  std::vector<std::string> setup;
  std::vector<Case> cases;
};

Corpus ReadCorpus() {
  Corpus corpus;
  std::ifstream in(kCorpus / "cases.txt");
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (Trim(text).empty() || Trim(text)[0] == '#') continue;
    if (text[0] == '!') {
      corpus.setup.push_back(text.substr(1));
      continue;
    }
    const auto bar1 = text.find('|'), bar2 = text.find('|', bar1 + 1);
    EXPECT_NE(bar2, std::string::npos)
        << "cases.txt:" << number << ": expected CODE | WORD | ARGUMENTS";
    if (bar2 == std::string::npos) continue;
    corpus.cases.push_back({number, std::atoi(text.substr(0, bar1).c_str()),
                            Trim(text.substr(bar1 + 1, bar2 - bar1 - 1)),
                            Trim(text.substr(bar2 + 1))});
  }
  return corpus;
}

// Runs one bash command line from the source root; its exit code, stdout and stderr.
ihm::testing::Result RunShell(const std::string& command, const fs::path& scratch) {
  const fs::path out = scratch / ".stdout", err = scratch / ".stderr",
                 script = scratch / ".case.sh";
  std::ofstream(script) << "cd '" << kRoot.string() << "' && " << Environment(scratch) << command
                        << "\n";
  const std::string shell =
      "bash '" + script.string() + "' >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(shell.c_str());
  ihm::testing::Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST(BadInput, EveryCaseOfTheCorpusGetsItsCodeAndOneLineNamingIt) {
  const Corpus corpus = ReadCorpus();
  ASSERT_GT(corpus.cases.size(), 100u);
  const fs::path scratch = fs::temp_directory_path() / "ihm_bad_input";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  for (const std::string& line : corpus.setup) {
    const ihm::testing::Result r = RunShell("cd \"$W\" && " + line, scratch);
    ASSERT_EQ(r.exit_code, 0) << "set-up `" << line << "`: " << r.err;
  }
  const std::string binary = (fs::path(IHM_BINARY_DIR) / "ihmbench").string();
  for (const Case& c : corpus.cases) {
    // 8 GB of address space and two minutes: a case that needs more is itself the bug. (Under
    // AddressSanitizer, whose shadow memory reserves terabytes of address space, time only.)
    const std::string limit = kAddressSanitizer ? "" : "ulimit -v 8000000; ";
    const ihm::testing::Result r =
        RunShell(limit + "timeout 120 '" + binary + "' " + c.arguments, scratch);
    const std::string where = "cases.txt:" + std::to_string(c.line) + ": ihmbench " + c.arguments;
    EXPECT_EQ(r.exit_code, c.code) << where << "\n" << r.err;
    const std::string said = c.code == 2 ? r.err : r.out + r.err;
    EXPECT_NE(said.find(c.word), std::string::npos)
        << where << ": the message does not say \"" << c.word << "\":\n"
        << said;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << where << "\n" << r.err;
    if (c.code == 2) {
      EXPECT_EQ(CountLines(r.err), 1) << where << "\n" << r.err;
    }
  }
}

// A folder holding someone else's trials.jsonl is not a sweep's: refused, and left as it was.
TEST(BadInput, ASweepLeavesAFolderItDidNotWriteUntouched) {
  const fs::path dir = fs::temp_directory_path() / "ihm_bad_input_foreign";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string records =
      "{\"format\": \"ihmbench.trial/1\", \"robot\": \"real\"}\n{\"torn\": ";
  std::ofstream(dir / "trials.jsonl") << records;
  for (const std::string& arguments :
       {"sweep tests/data/bad_input/suite_min.json --out '" + dir.string() + "'",
        "sweep --resume '" + dir.string() + "'"}) {
    const ihm::testing::Result r = ihm::testing::RunIhmbench(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments << ": " << r.err;
    EXPECT_EQ(ReadAll(dir / "trials.jsonl"), records) << arguments;
    EXPECT_FALSE(fs::exists(dir / "manifest.json")) << arguments;
  }
}

}  // namespace
