// Keeps the dependency direction of DESIGN.md §6 mechanical: every #include of a project header
// or of an engine / GL / CGAL / OMPL / CLI11 header is checked against what its folder may use.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

// Project folders each folder may include from (besides itself).
const std::map<std::string, std::set<std::string>> kAllowedProject = {
    {"core", {}},
    {"scoring", {"core"}},
    {"rules", {"core"}},
    {"planning", {"core", "fixtures"}},  // gripper dimensions for grasp sampling
    {"fixtures", {"core"}},
    {"sim", {"core", "fixtures"}},
    {"strategies", {"core", "sim", "planning", "fixtures"}},
    {"render", {"core"}},
    {"view", {"core"}},
    {"trial", {"core", "scoring", "rules", "planning", "fixtures", "sim", "strategies"}},
    {"sweep", {"core", "scoring", "rules", "sim", "strategies", "trial"}},
    {"apps",
     {"core", "scoring", "rules", "planning", "fixtures", "sim", "strategies", "render", "view",
      "trial", "sweep", "apps"}},
};

// Third-party header families and the only places that may include them.
struct External {
  std::regex pattern;
  std::vector<std::string> allowed_prefixes;  // folder prefixes relative to the repo root
  const char* what;
};

const std::vector<External>& Externals() {
  static const std::vector<External> kExternals = {
      {std::regex(
           R"(^(btBulletDynamicsCommon|btBulletCollisionCommon)\.h$|^(BulletCollision|BulletDynamics|LinearMath|BulletSoftBody)/)"),
       {"sim/bullet/"},
       "Bullet"},
      {std::regex(R"(^box2d/)"), {"sim/box2d/"}, "Box2D"},
      {std::regex(R"(^(EGL|GL|GLES\d?|KHR)/)"), {"render/"}, "EGL/GL"},
      {std::regex(R"(^libav(codec|format|util)/|^libswscale/)"), {"render/"}, "FFmpeg"},
      {std::regex(R"(^CGAL/)"), {"scoring/", "planning/"}, "CGAL"},
      {std::regex(R"(^ompl/)"), {"strategies/"}, "OMPL"},
      {std::regex(R"(^CLI/)"), {"apps/main.cc"}, "CLI11"},
      {std::regex(R"(^assimp/)"), {"core/", "render/"}, "assimp"},
      {std::regex(R"(^png\.h$)"), {"render/"}, "libpng"},
      {std::regex(R"(^zlib\.h$)"), {"core/gzip.cc"}, "zlib"},
  };
  return kExternals;
}

struct Include {
  std::string header;
  int line;
};

std::vector<Include> IncludesOf(const fs::path& file) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<Include> out;
  std::ifstream in(file);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::smatch m;
    if (std::regex_search(line, m, kInclude)) out.push_back({m[1].str(), number});
  }
  return out;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::vector<std::string> Violations(const fs::path& root, int* files_checked) {
  std::vector<std::string> violations;
  for (const auto& [folder, allowed] : kAllowedProject) {
    const fs::path dir = root / folder;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cc") continue;
      ++*files_checked;
      const std::string relative = fs::relative(entry.path(), root).generic_string();
      for (const auto& inc : IncludesOf(entry.path())) {
        const std::string where =
            relative + ":" + std::to_string(inc.line) + " includes " + inc.header;
        const auto slash = inc.header.find('/');
        const std::string top = slash == std::string::npos ? "" : inc.header.substr(0, slash);
        if (kAllowedProject.count(top) && top != folder && !allowed.count(top)) {
          violations.push_back(where + " (" + folder + "/ may not depend on " + top + "/)");
        }
        // Strategies and the trial see the world interface only, never an engine adapter.
        if ((folder == "strategies" || folder == "trial") &&
            (StartsWith(inc.header, "sim/bullet/") || StartsWith(inc.header, "sim/box2d/"))) {
          violations.push_back(where + " (" + folder + "/ sees sim/ interfaces only)");
        }
        for (const auto& family : Externals()) {
          if (!std::regex_search(inc.header, family.pattern)) continue;
          bool ok = false;
          for (const auto& prefix : family.allowed_prefixes)
            ok = ok || StartsWith(relative, prefix);
          if (!ok) violations.push_back(where + " (" + family.what + " headers belong elsewhere)");
        }
      }
    }
  }
  return violations;
}

TEST(IncludeDirection, EveryFolderIncludesOnlyWhatDesignAllows) {
  int files_checked = 0;
  const auto violations = Violations(IHM_SOURCE_ROOT, &files_checked);
  EXPECT_GT(files_checked, 10);
  for (const auto& v : violations) ADD_FAILURE() << v;
}

// The checker must catch planted leaks; a test that cannot fail would guard nothing.
TEST(IncludeDirection, CatchesPlantedLeaks) {
  const fs::path root = fs::temp_directory_path() / "ihm_layering_probe";
  fs::remove_all(root);
  fs::create_directories(root / "core");
  fs::create_directories(root / "strategies");
  std::ofstream(root / "core" / "leak.cc")
      << "#include \"sim/world.h\"\n#include <btBulletDynamicsCommon.h>\n";
  std::ofstream(root / "strategies" / "leak.h")
      << "#include \"sim/bullet/bullet_world.h\"\n#include \"core/pose.h\"\n";
  int files_checked = 0;
  const auto violations = Violations(root, &files_checked);
  EXPECT_EQ(files_checked, 2);
  ASSERT_EQ(violations.size(), 3u);  // core→sim, Bullet in core, strategies→sim/bullet
  fs::remove_all(root);
}

}  // namespace
