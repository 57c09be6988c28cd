// ihmbench view: a log replayed in the browser (view/trial_page.h). What the log cannot say is
// found as `ihmbench render` finds it (apps/log_overlays.h).
#include <cstdio>
#include <fstream>
#include <iterator>

#include "apps/commands.h"
#include "apps/log_overlays.h"
#include "apps/paths.h"
#include "core/input_error.h"
#include "view/trial_page.h"

namespace ihm::apps {
namespace {

std::string ReadScript(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(file.string(), "",
                     "the viewer's script is missing (a checkout without third_party/ or view/?)");
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int RunView(const ViewCommandOptions& options) {
  const std::filesystem::path out = options.out_file;
  if (out.extension() != ".html")
    throw InputError("--out", "", "expected an .html file, got \"" + options.out_file + "\"");
  if (options.fps < 1 || options.fps > 120)
    throw InputError("--fps", "", "expected 1 to 120, got " + std::to_string(options.fps));
  CheckOutputFile(out, "--out");
  const auto [header, steps] = ReadWholeLog(options.log_file, "viewing");
  const LogOverlays found = OverlaysForLog(header, steps, options.log_file, options.task);
  view::PageOptions page;
  page.fps = options.fps;
  page.object_mesh = found.object_mesh;
  page.X_OM = found.X_OM;
  page.fallback_hand = YumiFallbackHand();
  const view::PageScripts scripts = {
      ReadScript(DataRoot() / "third_party" / "three" / "three.min.js"),
      ReadScript(DataRoot() / "view" / "viewer.js")};
  const std::string html =
      view::TrialPageHtml(header, steps, found.overlays, page, scripts, options.log_file);
  const std::filesystem::path partial = out.string() + ".tmp";
  {
    std::ofstream file(partial, std::ios::binary | std::ios::trunc);
    file << html;
    if (!file) throw InputError(partial.string(), "", "cannot be written");
  }
  std::filesystem::rename(partial, out);
  std::printf("wrote %s: %zu steps of %s at %d frames a second, %.1f MB; open it in a browser\n",
              out.c_str(), steps.size(), header.task.c_str(), options.fps,
              static_cast<double>(html.size()) / 1e6);
  return 0;
}

}  // namespace ihm::apps
