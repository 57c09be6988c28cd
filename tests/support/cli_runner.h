#pragma once
// Runs the built ihmbench binary from the source tree, for the CLI's tests: its exit code, what it
// printed, and the one-line answer to bad input.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

namespace ihm::testing {

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadAll(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline Result RunIhmbench(const std::string& arguments) {
  // One folder per process: CTest runs the demo's entry beside the others.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ihm_cli_test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  const std::string command = "cd '" + std::filesystem::path(IHM_SOURCE_ROOT).string() + "' && '" +
                              (std::filesystem::path(IHM_BINARY_DIR) / "ihmbench").string() + "' " +
                              arguments + " >'" + out.string() + "' 2>'" + err.string() +
                              "' </dev/null";
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

// An empty folder of this name in the temporary directory (emptied if it was there).
inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// `text` with the first `from` replaced by `to`; a `from` that is not there fails the test.
inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

inline int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// A bad input as the CLI must answer it: exit 2 and one line on stderr, naming `expected` if given.
inline void ExpectBadInput(const std::string& arguments, const std::string& expected = "") {
  const Result bad = RunIhmbench(arguments);
  EXPECT_EQ(bad.exit_code, 2) << arguments << ": " << bad.err;
  EXPECT_EQ(CountLines(bad.err), 1) << arguments << ": " << bad.err;
  EXPECT_NE(bad.err.find(expected), std::string::npos) << arguments << ": " << bad.err;
}

}  // namespace ihm::testing
