#pragma once
// Headless Chromium for the tests of the pages ihmbench writes (Debian's chromium; WebGL through
// SwiftShader on the CPU). A page opened here runs its scripts for up to 8 s of virtual time.
#include <stdlib.h>  // mkdtemp

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace ihm::testing {

// The browser's command, or "" when none is installed (scripts/install-deps.sh installs it).
inline std::string Chromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    if (std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0)
      return name;
  }
  return {};
}

// Opens `page` (a URL fragment may follow) at 1000 × 750 from file://: the DOM once its scripts
// have run, or, with `png`, a screenshot written there. Files of the run go beside the page; its
// TMPDIR is a short folder of its own, as Chromium's singleton socket path must fit 108 bytes
// (a test's private TMPDIR in a deep checkout does not).
inline std::string OpenInChromium(const std::filesystem::path& page, const std::string& fragment,
                                  const std::filesystem::path& png = {}) {
  const std::filesystem::path dir = page.parent_path();
  const std::filesystem::path dom = dir / "chromium-dom.html";
  const std::string flags =
      " --headless=new --no-sandbox --disable-gpu --use-angle=swiftshader "
      "--enable-unsafe-swiftshader --window-size=1000,750 --virtual-time-budget=8000 "
      "--user-data-dir='" +
      (dir / "chromium-profile").string() + "' ";
  const std::string url = "'file://" + std::filesystem::absolute(page).string() + fragment + "'";
  const std::string what = png.empty() ? "--dump-dom " : "--screenshot='" + png.string() + "' ";
  char tmp[] = "/tmp/ihm-chromium-XXXXXX";
  EXPECT_NE(::mkdtemp(tmp), nullptr);
  const std::string command = "TMPDIR='" + std::string(tmp) + "' timeout 120 " + Chromium() +
                              flags + what + url + " >'" + dom.string() + "' 2>'" +
                              (dir / "chromium.err").string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command << "\n" << ReadAll(dir / "chromium.err");
  std::error_code ec;
  std::filesystem::remove_all(tmp, ec);
  return ReadAll(dom);
}

// What a viewer page (view/viewer.js) says once opened: drawn, and no error listed.
inline bool ViewerDrewWithoutError(const std::string& dom) {
  return dom.find("data-ready=\"1\"") != std::string::npos &&
         dom.find("<pre id=\"ihm-errors\" style=\"color:#b00;padding:0 10px\"></pre>") !=
             std::string::npos;
}

}  // namespace ihm::testing
