#pragma once
// `ihmbench view`: a log replayed in the browser. One self-contained HTML page (it works from
// file://, offline): three.js and the viewer's script inline, the bodies' shapes (the object's
// textured mesh with its PNG), every body's pose at `fps` frames a second, the contacts with their
// forces, the phases, the task's regions and H_d, the violations. docs/render.md, "The viewer".
#include <filesystem>
#include <string>
#include <vector>

#include "core/log.h"
#include "core/pose.h"
#include "core/trial_overlays.h"

namespace ihm::view {

// The scripts a page carries: three.js (third_party/three/three.min.js) and view/viewer.js.
struct PageScripts {
  std::string three_js;
  std::string viewer_js;
};

struct PageOptions {
  int fps = 30;  // frames a second of the replay's pose track
  // Drawn in place of the logged object mesh when set (the task's, whose faces the regions
  // name), at X_OM: the mesh file's frame M in the object frame O.
  std::filesystem::path object_mesh;
  Pose X_OM;
  FallbackHand fallback_hand;  // a hand whose log gives only its palm's pose
};

// Throws InputError naming `log_name` and the field for a mesh that is not where the log says, and
// for a log without steps.
std::string TrialPageHtml(const LogHeader& header, const std::vector<LogStep>& steps,
                          const TrialOverlays& overlays, const PageOptions& options,
                          const PageScripts& scripts, const std::string& log_name);

}  // namespace ihm::view
