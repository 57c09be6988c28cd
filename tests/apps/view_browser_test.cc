// `ihmbench view` in a real browser: headless Chromium (Debian's chromium, CPU rendering through
// SwiftShader) opens the pages from file://. A page must report no error (window errors and
// console.error land in #ihm-errors), mark itself drawn, and its screenshot must show the object,
// its red and blue regions, the phases on the timeline and a violation's mark.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "render/image.h"
#include "tests/support/browser.h"
#include "tests/support/cli_runner.h"

namespace ihm::testing {
namespace {

namespace fs = std::filesystem;

struct Counts {
  int phases = 0, violation = 0, object = 0;
};

Counts CountPixels(const fs::path& png) {
  const render::RgbImage image = render::ReadPng(png);
  Counts c;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const render::Rgb p = image.At(x, y);
      const bool scene = y < image.height - 130;  // above the controls and the timeline
      // The timeline's phase colours: hold_initial #6c9bd2, execute #e0a030.
      const auto near = [&](int r, int g, int b) {
        return std::abs(p.r - r) < 6 && std::abs(p.g - g) < 6 && std::abs(p.b - b) < 6;
      };
      c.phases += !scene && (near(0x6c, 0x9b, 0xd2) || near(0xe0, 0xa0, 0x30));
      c.violation += !scene && near(0xd0, 0x10, 0x10);
      // Anything in the scene's middle that is not the sky: the object and the hand.
      c.object +=
          scene && x > image.width / 4 && x < 3 * image.width / 4 && !near(0xdb, 0xe3, 0xed);
    }
  }
  return c;
}

TEST(ViewBrowser, ATrialsPageDrawsTheObjectItsRegionsAndTheTimeline) {
  ASSERT_FALSE(Chromium().empty()) << "no chromium: scripts/install-deps.sh installs it";
  const fs::path dir = FreshDir("ihm_view_browser");
  // A Level III trial: the paper's gelatin box held beside a table, C_i under the pads and C_d 5 cm
  // away on the box.
  const Result run = RunIhmbench(
      "run --task paper/level3/009_gelatin_box-task2 --scene scenes/table_edge.json --strategy "
      "hold --log '" +
      (dir / "trial.jsonl").string() + "' --out '" + (dir / "results.jsonl").string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Result view = RunIhmbench("view '" + (dir / "trial.jsonl").string() + "' --out '" +
                                  (dir / "trial.html").string() + "'");
  ASSERT_EQ(view.exit_code, 0) << view.err;
  EXPECT_LT(fs::file_size(dir / "trial.html"), 5u * 1000 * 1000);
  const std::string dom = OpenInChromium(dir / "trial.html", "#t=6");
  EXPECT_TRUE(ViewerDrewWithoutError(dom))
      << dom.substr(std::min(dom.find("ihm-errors"), dom.size()), 600);
  OpenInChromium(dir / "trial.html", "#t=6&ghost=0", dir / "shot.png");
  const Counts c = CountPixels(dir / "shot.png");
  EXPECT_GT(c.object, 2000) << "the object and hand";
  EXPECT_GT(c.phases, 2000) << "the timeline's phases";
  EXPECT_EQ(c.violation, 0) << "a clean trial has no violation mark";
  // The regions tint the object: against the same frame without them, pixels turn red (C_i) and
  // blue (C_d), and nothing else changes.
  OpenInChromium(dir / "trial.html", "#t=6&ghost=0&regions=0", dir / "plain.png");
  const render::RgbImage with = render::ReadPng(dir / "shot.png");
  const render::RgbImage without = render::ReadPng(dir / "plain.png");
  int redder = 0, bluer = 0;
  for (int y = 0; y < with.height; ++y) {
    for (int x = 0; x < with.width; ++x) {
      const render::Rgb a = with.At(x, y), b = without.At(x, y);
      redder += a.r - b.r > 40 && b.b - a.b > 10;
      bluer += a.b - b.b > 40 && b.r - a.r > 10;
    }
  }
  EXPECT_GT(redder, 30) << "C_i";
  EXPECT_GT(bluer, 100) << "C_d";
}

// A recorded pick-and-place breaks R-regrasp: its page marks the violation on the timeline.
TEST(ViewBrowser, ARecordingsViolationIsMarkedOnTheTimeline) {
  ASSERT_FALSE(Chromium().empty()) << "no chromium: scripts/install-deps.sh installs it";
  const fs::path dir = FreshDir("ihm_view_browser_violation");
  const Result imported =
      RunIhmbench("logs import data/examples/recordings/pick-and-place.json --out '" +
                  (dir / "log.jsonl").string() + "'");
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  const Result view = RunIhmbench("view '" + (dir / "log.jsonl").string() + "' --out '" +
                                  (dir / "page.html").string() + "'");
  ASSERT_EQ(view.exit_code, 0) << view.err;
  const std::string dom = OpenInChromium(dir / "page.html", "");
  EXPECT_TRUE(ViewerDrewWithoutError(dom))
      << dom.substr(std::min(dom.find("ihm-errors"), dom.size()), 600);
  EXPECT_NE(dom.find("R-regrasp"), std::string::npos);
  OpenInChromium(dir / "page.html", "", dir / "shot.png");
  EXPECT_GT(CountPixels(dir / "shot.png").violation, 20);
}

// A hand-written log with only the palm's pose and no shapes (tests/data/formats): the object
// drawn from the task's mesh, the hand from the fallback palm and fingers at the logged width,
// the R-hold findings listed.
TEST(ViewBrowser, APalmOnlyLogDrawsTheFallbackHand) {
  ASSERT_FALSE(Chromium().empty()) << "no chromium: scripts/install-deps.sh installs it";
  const fs::path dir = FreshDir("ihm_view_browser_palm");
  const Result view = RunIhmbench("view tests/data/formats/log.example.jsonl --out '" +
                                  (dir / "page.html").string() + "'");
  ASSERT_EQ(view.exit_code, 0) << view.err;
  const std::string dom = OpenInChromium(dir / "page.html", "");
  EXPECT_TRUE(ViewerDrewWithoutError(dom))
      << dom.substr(std::min(dom.find("ihm-errors"), dom.size()), 600);
  EXPECT_NE(dom.find("R-hold"), std::string::npos);
  OpenInChromium(dir / "page.html", "", dir / "shot.png");
  const render::RgbImage image = render::ReadPng(dir / "shot.png");
  int dark_grey = 0;  // the palm's colour, shaded
  for (int y = 0; y < image.height - 130; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const render::Rgb p = image.At(x, y);
      dark_grey += p.r < 100 && p.g < 100 && p.b < 110 && std::abs(p.r - p.g) < 15 &&
                   std::abs(p.g - p.b) < 20;
    }
  }
  EXPECT_GT(dark_grey, 1000);
}

TEST(ViewBrowser, BadInputIsOneLineAndExitTwo) {
  const fs::path dir = FreshDir("ihm_view_bad");
  const Result not_html = RunIhmbench("view tests/data/formats/log.example.jsonl --out '" +
                                      (dir / "x.mp4").string() + "'");
  EXPECT_EQ(not_html.exit_code, 2);
  EXPECT_NE(not_html.err.find("expected an .html file"), std::string::npos) << not_html.err;
  const Result fps = RunIhmbench("view tests/data/formats/log.example.jsonl --fps 0 --out '" +
                                 (dir / "x.html").string() + "'");
  EXPECT_EQ(fps.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "x.html"));
}

}  // namespace
}  // namespace ihm::testing
