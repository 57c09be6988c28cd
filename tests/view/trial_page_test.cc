// The viewer page's content, without a browser: what the scene carries and that nothing in it can
// close the page's script early. tests/apps/view_browser_test.cc opens pages in Chromium.
#include "view/trial_page.h"

#include <filesystem>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "core/mesh.h"
#include "core/mesh_io.h"

namespace ihm::view {
namespace {

namespace fs = std::filesystem;

// A 4 cm cube as the object, a box palm as hand 0, two seconds at 100 Hz: setup, then execute
// with one contact; a violation from 1.2 to 1.5 s; C_i two faces, C_d two others.
struct Fixture {
  LogHeader header;
  std::vector<LogStep> steps;
  TrialOverlays overlays;
};

Fixture CubeLog() {
  Fixture f;
  const fs::path mesh = fs::temp_directory_path() / "ihm_view_cube.stl";
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i)
    cube.vertices.emplace_back(i & 1 ? 0.02 : -0.02, i & 2 ? 0.02 : -0.02, i & 4 ? 0.02 : -0.02);
  const int quads[6][4] = {{0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2},
                           {1, 3, 7, 5}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    cube.faces.push_back({q[0], q[1], q[2]});
    cube.faces.push_back({q[0], q[2], q[3]});
  }
  WriteStl(cube, mesh);
  f.header.task = "test/cube";
  f.header.dt_s = 0.01;
  LogBody object;
  object.name = "object";
  ShapePart part;
  part.kind = ShapePart::Kind::kMesh;
  part.mesh_file = mesh.string();
  object.shape = {part};
  LogBody palm;
  palm.name = "hand0/palm";
  palm.role = BodyRole::kHand;
  palm.hand = 0;
  ShapePart box;
  box.box_size_m = {0.03, 0.02, 0.05};
  palm.shape = {box};
  f.header.bodies = {object, palm};
  for (int i = 0; i <= 200; ++i) {
    LogStep s;
    s.t_s = i * 0.01;
    s.phase = i < 100 ? Phase::kSetup : Phase::kExecute;
    s.X_WB["object"] = Pose::FromTranslation({0.5, 0.0, 0.3 + 0.001 * i});
    if (i % 2 == 0) s.X_WB["hand0/palm"] = Pose::FromTranslation({0.5, 0.05, 0.3});
    if (i >= 100) s.contacts.push_back({"object", "hand0/palm", {0.5, 0.02, 0.3}, {0, -1, 0}, 5.0});
    f.steps.push_back(s);
  }
  f.overlays.initial_region_faces = {0, 1};
  f.overlays.desired_region_faces = {2, 3};
  f.overlays.violations.push_back({1.2, 1.5, "R-hold: the object slid </script> 4 mm"});
  f.overlays.X_OH_desired = Pose::FromTranslation({0, 0.04, 0});
  f.overlays.title = "test/cube";
  return f;
}

// The scene object the page declares, parsed back.
nlohmann::json SceneOf(const std::string& html) {
  const std::string start = "const ihmScene = ";
  const std::size_t a = html.find(start);
  EXPECT_NE(a, std::string::npos);
  const std::size_t b = html.find(";</script>", a);
  std::string json = html.substr(a + start.size(), b - a - start.size());
  json = std::regex_replace(json, std::regex(R"(<\\/)"), "</");
  return nlohmann::json::parse(json);
}

TEST(TrialPage, CarriesTheBodiesPosesContactsPhasesRegionsAndViolations) {
  const Fixture f = CubeLog();
  PageOptions options;
  options.fps = 20;
  const std::string html = TrialPageHtml(f.header, f.steps, f.overlays, options,
                                         {"/*three*/", "/*viewer*/"}, "cube.jsonl");
  const nlohmann::json scene = SceneOf(html);
  ASSERT_EQ(scene["times"].size(), 41u);  // 2 s at 20 frames a second, both ends
  EXPECT_EQ(scene["bodies"].size(), 2u);
  EXPECT_EQ(scene["object"], 0);
  // Every body has a pose each frame; the palm, logged every other step, holds its last one.
  for (const auto& body : scene["bodies"]) EXPECT_EQ(body["poses"].size(), 41u * 7) << body["name"];
  EXPECT_NEAR(scene["bodies"][0]["poses"][7 * 40 + 2].get<double>(), 0.5, 1e-9);  // z at 2 s
  // The cube's mesh: 12 triangles, a position per corner (36 × 3 float32, base64).
  ASSERT_EQ(scene["meshes"].size(), 1u);
  EXPECT_EQ(scene["meshes"][0]["position"].get<std::string>().size(), (36u * 3 * 4 + 2) / 3 * 4);
  EXPECT_EQ(scene["regions"]["initial"], nlohmann::json({0, 1}));
  EXPECT_EQ(scene["regions"]["desired"], nlohmann::json({2, 3}));
  EXPECT_EQ(scene["phases"].size(), 2u);
  EXPECT_EQ(scene["phases"][1][0], "execute");
  // No contact before 1 s; after it, one: its point and the 5 N on the object along −y.
  EXPECT_TRUE(scene["contacts"][10].empty());
  ASSERT_EQ(scene["contacts"][30].size(), 6u);
  EXPECT_NEAR(scene["contacts"][30][4].get<double>(), -5.0, 1e-9);
  EXPECT_EQ(scene["violations"][0][2], "R-hold: the object slid </script> 4 mm");
  EXPECT_EQ(scene["ghost"][1], 0.04);
  // Only the page's own three scripts end a script element.
  std::size_t closes = 0;
  for (auto at = html.find("</script>"); at != std::string::npos;
       at = html.find("</script>", at + 1))
    ++closes;
  EXPECT_EQ(closes, 3u);
}

TEST(TrialPage, AMissingMeshOrNoStepsIsBadInput) {
  Fixture f = CubeLog();
  f.header.bodies[0].shape[0].mesh_file = "nowhere.stl";
  EXPECT_THROW(TrialPageHtml(f.header, f.steps, f.overlays, {}, {}, "cube.jsonl"), InputError);
  const Fixture g = CubeLog();
  EXPECT_THROW(TrialPageHtml(g.header, {}, g.overlays, {}, {}, "cube.jsonl"), InputError);
}

}  // namespace
}  // namespace ihm::view
