// Golden outputs of the CLI: what a user reads, byte for byte. A change to a strategy's defaults
// changes results, so it must show here as a deliberate edit of the golden file.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace {

namespace fs = std::filesystem;

using ihm::testing::ReadAll;
using ihm::testing::Result;
using ihm::testing::RunIhmbench;

const fs::path kGolden = fs::path(IHM_SOURCE_ROOT) / "tests" / "data" / "golden";

// Regenerate with: ihmbench strategies > tests/data/golden/strategies.txt
TEST(GoldenCli, StrategiesListsEveryParameterWithItsDefault) {
  const Result r = RunIhmbench("strategies");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, ReadAll(kGolden / "strategies.txt"));
  EXPECT_TRUE(r.err.empty()) << r.err;
}

}  // namespace
