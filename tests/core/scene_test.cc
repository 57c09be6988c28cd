#include "core/scene.h"

#include <gtest/gtest.h>

#include "tests/support/expect_input_error.h"

namespace ihm {
namespace {

using testing::InputErrorOf;

constexpr const char* kTableEdge = R"({
  "format": "ihmbench.scene/1",
  "name": "table_edge",
  "engine": "bullet",
  "physics": {"dt_s": 0.001, "solver_iterations": 50, "gravity_m_s2": [0, 0, -9.81]},
  "grippers": [{"name": "hand0", "preset": "yumi_smart_gripper", "max_force_n": 20,
                "mount_pose": {"position": [0.5, 0, 0.4], "orientation_wxyz": [1, 0, 0, 0]}}],
  "fixtures": [{"name": "table", "type": "table_edge", "size_m": [0.6, 0.8, 0.02],
                "pose": {"position": [0.5, 0, 0.2], "orientation_wxyz": [1, 0, 0, 0]}, "friction": 0.6}],
  "cameras": [{"name": "main", "position": [1, -1, 0.8], "target": [0.5, 0, 0.3], "fov_y_deg": 40,
               "width_px": 640, "height_px": 480}]
})";

TEST(Scene, ReadsAndRoundTrips) {
  const Scene scene = ParseScene(kTableEdge, "scenes/table_edge.json");
  EXPECT_EQ(scene.name, "table_edge");
  EXPECT_EQ(scene.engine, Engine::kBullet);
  EXPECT_DOUBLE_EQ(scene.physics.dt_s, 0.001);
  ASSERT_EQ(scene.grippers.size(), 1u);
  EXPECT_EQ(scene.grippers[0].preset, "yumi_smart_gripper");
  EXPECT_EQ(*scene.grippers[0].max_force_n, 20.0);
  EXPECT_FALSE(scene.grippers[0].max_width_m.has_value());
  ASSERT_EQ(scene.fixtures.size(), 1u);
  EXPECT_EQ(scene.fixtures[0].type, "table_edge");
  EXPECT_DOUBLE_EQ(scene.fixtures[0].friction, 0.6);
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_EQ(scene.cameras[0].width_px, 640);

  const std::string text = SceneToJsonText(scene);
  const Scene again = ParseScene(text, "again.json");
  EXPECT_EQ(SceneToJsonText(again), text);
  EXPECT_TRUE(again.grippers[0].X_WMount.IsApprox(scene.grippers[0].X_WMount));
}

TEST(Scene, DefaultsFillWhatAFileOmits) {
  const Scene scene = ParseScene(
      R"({"format": "ihmbench.scene/1", "name": "open_air", "engine": "box2d"})", "s.json");
  EXPECT_EQ(scene.engine, Engine::kBox2d);
  EXPECT_DOUBLE_EQ(scene.physics.dt_s, 0.001);
  EXPECT_EQ(scene.physics.solver_iterations, 30);
  EXPECT_DOUBLE_EQ(scene.physics.contact_erp, 0.2);
  EXPECT_DOUBLE_EQ(scene.physics.friction_anchor_erp, 0.8);
  EXPECT_TRUE(scene.grippers.empty());
}

TEST(Scene, ErrorReductionsAreReadAndWritten) {
  const Scene scene = ParseScene(R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                                     "physics": {"contact_erp": 0.4, "friction_anchor_erp": 0.2}})",
                                 "s.json");
  EXPECT_DOUBLE_EQ(scene.physics.contact_erp, 0.4);
  EXPECT_DOUBLE_EQ(scene.physics.friction_anchor_erp, 0.2);
  const Scene again = ParseScene(SceneToJsonText(scene), "again.json");
  EXPECT_DOUBLE_EQ(again.physics.contact_erp, 0.4);
  EXPECT_DOUBLE_EQ(again.physics.friction_anchor_erp, 0.2);
}

struct Case {
  const char* text;
  const char* expected;
};

class SceneMalformed : public ::testing::TestWithParam<Case> {};

TEST_P(SceneMalformed, IsRejectedWithFieldAndValue) {
  const std::string message = InputErrorOf([&] { ParseScene(GetParam().text, "bad.json"); });
  EXPECT_NE(message.find(GetParam().expected), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    AllCases, SceneMalformed,
    ::testing::Values(
        Case{R"({"format": "ihmbench.scene/9", "name": "x", "engine": "bullet"})",
             "field 'format': unsupported version \"9\""},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "mujoco"})",
             "field 'engine': unknown engine \"mujoco\""},
        Case{
            R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "physics": {"dt_s": 0}})",
            "field 'physics.dt_s': must be > 0, got 0"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "fixtures": [{"name": "f", "type": "trampoline", "size_m": [1, 1, 1]}]})",
             "field 'fixtures[0].type': unknown fixture type \"trampoline\""},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "fixtures": [{"name": "f", "type": "wall", "size_m": [1, -1, 1]}]})",
             "field 'fixtures[0].size_m': every extent must be > 0"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand"}, {"name": "h", "preset": "franka_hand"}]})",
             "field 'grippers[1].name': duplicate name \"h\""},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand",
                               "mount_pose": {"position": [0, 0, 0], "orientation_wxyz": [2, 0, 0, 0]}}]})",
             "field 'grippers[0].mount_pose.orientation_wxyz': not a unit quaternion"},
        Case{
            R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "physics": {"contact_margin_m": -0.001}})",
            "field 'physics.contact_margin_m': must be > 0, got -0.001"},
        Case{
            R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "physics": {"contact_erp": 1.5}})",
            "field 'physics.contact_erp': must be <= 1, got 1.5"},
        Case{
            R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "physics": {"contact_erp": 0}})",
            "field 'physics.contact_erp': must be > 0, got 0"},
        Case{
            R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "physics": {"friction_anchor_erp": 2}})",
            "field 'physics.friction_anchor_erp': must be <= 1, got 2"},
        Case{
            R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "physics": {"max_penetration_m": "deep"}})",
            "field 'physics.max_penetration_m'"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "wrist_max_force_n": 0}]})",
             "field 'grippers[0].wrist_max_force_n': must be > 0, got 0"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "pad_friction": -0.5}]})",
             "field 'grippers[0].pad_friction'"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "cameras": [{"name": "c", "width_px": 0}]})",
             "field 'cameras[0]': image size must be 1..8192"},
        Case{
            R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "limits": "ideal"})",
            "field 'limits': unknown limits \"ideal\""},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "arm": {"speed_m_s": -1}}]})",
             "field 'grippers[0].arm.speed_m_s': must be > 0, got -1"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "arm": {"jerk_m_s3": 0}}]})",
             "field 'grippers[0].arm.jerk_m_s3': must be > 0, got 0"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "arm": {"max_speed": 1}}]})",
             "field 'grippers[0].arm.max_speed': unknown arm field"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "arm": 3}]})",
             "field 'grippers[0].arm': must be an arm preset's name or an object, not 3"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "finger_speed_m_s": 0}]})",
             "field 'grippers[0].finger_speed_m_s': must be > 0, got 0"},
        Case{R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet",
                 "grippers": [{"name": "h", "preset": "franka_hand", "arm": {"reach_m": "far"}}]})",
             "field 'grippers[0].arm.reach_m'"}));

TEST(Scene, ReadsArmsAndLimitsAndWritesThemBack) {
  const Scene scene = ParseScene(
      R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet", "limits": "none",
      "grippers": [{"name": "a", "preset": "franka_hand", "finger_speed_m_s": 0.05, "min_force_n": 5},
                   {"name": "b", "preset": "yumi_smart_gripper", "arm": "franka_panda"},
                   {"name": "c", "preset": "robotiq_2f85", "arm": {"preset": "ur5e", "speed_m_s": 0.5,
                     "base_pose": {"position": [0, 0, 0.1], "orientation_wxyz": [1, 0, 0, 0]}}}]})",
      "arms.json");
  EXPECT_EQ(scene.limits, HardwareLimits::kNone);
  EXPECT_EQ(*scene.grippers[0].finger_speed_m_s, 0.05);
  EXPECT_EQ(*scene.grippers[0].min_force_n, 5.0);
  EXPECT_TRUE(scene.grippers[0].arm.preset.empty());
  EXPECT_EQ(scene.grippers[1].arm.preset, "franka_panda");
  EXPECT_EQ(*scene.grippers[2].arm.speed_m_s, 0.5);
  EXPECT_NEAR(scene.grippers[2].arm.X_WBase->translation().z(), 0.1, 1e-12);
  const Scene again = ParseScene(SceneToJsonText(scene), "again.json");
  EXPECT_EQ(again.limits, HardwareLimits::kNone);
  EXPECT_EQ(again.grippers[1].arm.preset, "franka_panda");
  EXPECT_EQ(*again.grippers[2].arm.speed_m_s, 0.5);
  EXPECT_TRUE(again.grippers[2].arm.X_WBase->IsApprox(*scene.grippers[2].arm.X_WBase));
  // Without "limits" a scene is on its hardware.
  EXPECT_EQ(
      ParseScene(R"({"format": "ihmbench.scene/1", "name": "x", "engine": "bullet"})", "x.json")
          .limits,
      HardwareLimits::kHardware);
}

}  // namespace
}  // namespace ihm
