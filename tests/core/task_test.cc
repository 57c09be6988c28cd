#include "core/task.h"

#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "core/task_assets.h"
#include "tests/support/expect_input_error.h"

namespace ihm {
namespace {

namespace fs = std::filesystem;
using testing::InputErrorOf;

const fs::path kRoot = IHM_SOURCE_ROOT;
const fs::path kExample = kRoot / "tests" / "data" / "formats" / "task.example.json";

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Task, ReadsTheNormativeExample) {
  const Task task = ReadTask(kExample);
  EXPECT_EQ(task.name, "paper/level3/009_gelatin_box-task2");
  EXPECT_EQ(task.level, 3);
  EXPECT_EQ(task.object.id, "009_gelatin_box");
  EXPECT_DOUBLE_EQ(task.object.mass_kg, 0.097);
  EXPECT_TRUE(
      task.object.X_MO.translation().isApprox(Eigen::Vector3d(-0.02277, -0.00824, 0.01449)));
  ASSERT_TRUE(task.desired.X_OH.has_value());
  // orientation_wxyz [0.643, 0, 0, 0.766]: w first, normalised on reading.
  const auto q = task.desired.X_OH->quat_wxyz();
  EXPECT_NEAR(q[0], 0.643 / std::hypot(0.643, 0.766), 1e-12);
  EXPECT_NEAR(q[3], 0.766 / std::hypot(0.643, 0.766), 1e-12);
  ASSERT_EQ(task.initial.contacts_O.size(), 2u);
  EXPECT_EQ(task.desired.contact_region->kind, ContactRegion::Kind::kAroundContacts);
  EXPECT_DOUBLE_EQ(task.desired.contact_region->radius_m, 0.01);
  EXPECT_EQ(
      task.mesh_path(),
      (kExample.parent_path() / "../../data/ycb/009_gelatin_box/textured.obj").lexically_normal());
}

TEST(Task, RoundTripsThroughItsWriter) {
  const Task first = ReadTask(kExample);
  const std::string text = TaskToJsonText(first);
  const Task second = ParseTask(text, kExample);
  EXPECT_EQ(TaskToJsonText(second), text);
  EXPECT_EQ(second.name, first.name);
  EXPECT_TRUE(second.desired.X_OH->IsApprox(*first.desired.X_OH, 1e-15));
  // Same nesting and field order as the example.
  EXPECT_LT(text.find("\"format\""), text.find("\"name\""));
  EXPECT_LT(text.find("\"object\""), text.find("\"initial\""));
  EXPECT_NE(text.find("\"orientation_wxyz\""), std::string::npos);
}

// An adapted task keeps its provenance, T to the last bit; a key it does not know is refused.
TEST(Task, AnAdaptationRoundTripsAndIsReadStrictly) {
  Task task = ReadTask(kExample);
  TaskAdaptation a;
  a.from = "paper/level1/013_apple-i1-d1";
  a.gripper = "franka_hand";
  a.T = Pose(Eigen::Vector3d(0.01, -0.02, 0.0301),
             Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())));
  a.X_OH_source = Pose::FromTranslation({0.05, 0.04, 0.05});
  a.distance_m = 0.0123;
  a.rotation_deg = 41.5;
  task.adaptation = a;
  const std::string text = TaskToJsonText(task);
  const Task back = ParseTask(text, kExample);
  ASSERT_TRUE(back.adaptation);
  EXPECT_EQ(back.adaptation->from, a.from);
  EXPECT_EQ(back.adaptation->gripper, a.gripper);
  EXPECT_EQ(back.adaptation->T.translation(), a.T.translation());
  EXPECT_TRUE(back.adaptation->T.IsApprox(a.T, 1e-15));
  EXPECT_EQ(back.adaptation->distance_m, a.distance_m);
  EXPECT_EQ(TaskToJsonText(back), text);
  std::string typo = text;
  typo.replace(typo.find("\"rotation_deg\""), 14, "\"rotation_dg\"");
  const std::string error = testing::InputErrorOf([&] { ParseTask(typo, kExample); });
  EXPECT_NE(error.find("adaptation"), std::string::npos) << error;
  EXPECT_NE(error.find("rotation_dg"), std::string::npos) << error;
}

TEST(Task, FaceAndMeshRegionsRoundTrip) {
  std::string text = ReadAll(kExample);
  text = std::regex_replace(
      text,
      std::regex(R"("contact_region": \{\s*"around_contacts": \{\s*"radius_m": 0.01\s*\}\s*\})"),
      R"("contact_region": {"faces": [1, 2, 3]})", std::regex_constants::format_first_only);
  Task task = ParseTask(text, kExample);
  ASSERT_EQ(task.initial.contact_region->kind, ContactRegion::Kind::kFaces);
  EXPECT_EQ(task.initial.contact_region->faces, (std::vector<int>{1, 2, 3}));
  task.desired.contact_region =
      ContactRegion{ContactRegion::Kind::kMesh, "regions/cd.stl", {}, 0.0};
  const Task again = ParseTask(TaskToJsonText(task), kExample);
  EXPECT_EQ(again.desired.contact_region->kind, ContactRegion::Kind::kMesh);
  EXPECT_EQ(again.desired.contact_region->mesh, fs::path("regions/cd.stl"));
}

struct Malformed {
  const char* what;
  std::string (*edit)(std::string);
  const char* expected;  // substring of the one-line message (field and value)
};

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

const Malformed kMalformed[] = {
    {"bad JSON", [](std::string t) { return t.substr(0, t.size() / 2); }, "not valid JSON"},
    {"wrong format version",
     [](std::string t) { return Replace(t, "ihmbench.task/1", "ihmbench.task/2"); },
     "field 'format': unsupported version \"2\""},
    {"not a task", [](std::string t) { return Replace(t, "ihmbench.task/1", "ihmbench.scene/1"); },
     "is not a ihmbench.task file"},
    {"missing format",
     [](std::string t) { return Replace(t, "\"format\": \"ihmbench.task/1\",", ""); },
     "field 'format': missing"},
    {"missing name",
     [](std::string t) {
       return Replace(t, "\"name\": \"paper/level3/009_gelatin_box-task2\",", "");
     },
     "field 'name': missing"},
    {"unknown level", [](std::string t) { return Replace(t, "\"level\": 3", "\"level\": 4"); },
     "field 'level': unknown level 4"},
    {"mistyped level",
     [](std::string t) { return Replace(t, "\"level\": 3", "\"level\": \"three\""); },
     "field 'level': expected an integer, got \"three\""},
    {"mistyped mass",
     [](std::string t) { return Replace(t, "\"mass_kg\": 0.097", "\"mass_kg\": \"heavy\""); },
     "field 'object.mass_kg': expected a number, got \"heavy\""},
    {"negative mass",
     [](std::string t) { return Replace(t, "\"mass_kg\": 0.097", "\"mass_kg\": -1"); },
     "field 'object.mass_kg': must be > 0, got -1"},
    {"infinite number",
     [](std::string t) { return Replace(t, "\"mass_kg\": 0.097", "\"mass_kg\": 1e999"); },
     "not valid JSON: number overflow parsing '1e999'"},
    {"NaN literal",
     [](std::string t) { return Replace(t, "\"mass_kg\": 0.097", "\"mass_kg\": NaN"); },
     "not valid JSON"},
    {"non-unit quaternion",
     [](std::string t) {
       return Replace(t, "0.643,\n        0.0,\n        0.0,\n        0.766",
                      "0.9,\n        0.0,\n        0.0,\n        0.766");
     },
     "field 'desired.hand_pose.orientation_wxyz': not a unit quaternion (norm 1.18"},
    {"short position",
     [](std::string t) {
       return Replace(t, "-0.02,\n        -0.03,\n        -0.00115\n", "-0.02,\n        -0.03\n");
     },
     "field 'initial.hand_pose.position': expected an array of 3 numbers"},
    {"a misspelt hand pose",
     [](std::string t) {
       return Replace(t, "\"desired\": {\n    \"hand_pose\"",
                      "\"desired\": {\n    \"hand_pose_typo\"");
     },
     "field 'desired.hand_pose_typo': unknown field (expected hand_pose, contacts or "
     "contact_region)"},
    {"unknown region kind",
     [](std::string t) { return Replace(t, "\"around_contacts\"", "\"around_points\""); },
     "field 'initial.contact_region': unknown contact region kind around_points"},
    {"zero radius",
     [](std::string t) { return Replace(t, "\"radius_m\": 0.01", "\"radius_m\": 0"); },
     "field 'initial.contact_region.around_contacts.radius_m': must be > 0"},
    {"top level array", [](std::string) { return std::string("[1, 2]"); },
     "expected a JSON object at top level"},
    {"planar not a boolean",
     [](std::string t) { return Replace(t, "\"level\": 3", "\"level\": 3, \"planar\": \"yes\""); },
     "field 'planar': expected true or false"},
    {"planar with a change out of the plane",
     [](std::string t) {
       // The example's turn is about the closing axis; about the approach axis it leaves the plane.
       t = Replace(t, "0.643,\n        0.0,\n        0.0,\n        0.766",
                   "0.643,\n        0.766,\n        0.0,\n        0.0");
       return Replace(t, "\"level\": 3", "\"level\": 3, \"planar\": true");
     },
     "field 'planar': the change from the initial to the desired hand pose leaves the initial pad "
     "plane"},
};

class TaskMalformed : public ::testing::TestWithParam<Malformed> {};

TEST_P(TaskMalformed, IsRejectedWithFileFieldAndValue) {
  const Malformed& m = GetParam();
  const std::string text = m.edit(ReadAll(kExample));
  const std::string message = InputErrorOf([&] { ParseTask(text, "broken/task.json"); });
  EXPECT_NE(message.find("broken/task.json: "), std::string::npos) << m.what << ": " << message;
  EXPECT_NE(message.find(m.expected), std::string::npos) << m.what << ": " << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << m.what;
}

INSTANTIATE_TEST_SUITE_P(AllCases, TaskMalformed, ::testing::ValuesIn(kMalformed));

const fs::path kPrimitives = kRoot / "scenes" / "tasks" / "primitives";

TEST(PlanarTask, ASlideProjectedOntoThePadPlane) {
  const Task slide = ReadTask(kPrimitives / "011_banana-slide-0.02.json");
  EXPECT_FALSE(slide.planar);
  const Task planar = PlanarVersion(slide, 0.002, 0.035);
  EXPECT_TRUE(planar.planar);
  EXPECT_EQ(planar.name, "planar/011_banana/slide-0.02");
  const PlanarResidual r = PlanarResidualOf(*planar.initial.X_OH, *planar.desired.X_OH);
  EXPECT_NEAR(r.offset_m, 0.0, 1e-12);
  EXPECT_NEAR(r.tilt_rad, 0.0, 1e-7);
  // The projection moves H_d by what the change had out of the plane, and the contacts with it.
  const Pose moved = *planar.desired.X_OH * slide.desired.X_OH->inverse();
  EXPECT_LT(moved.translation().norm(), 0.002);
  for (std::size_t i = 0; i < slide.desired.contacts_O.size(); ++i) {
    EXPECT_TRUE(
        (moved * slide.desired.contacts_O[i]).isApprox(planar.desired.contacts_O[i], 1e-12));
  }
  // It reads back as a planar task.
  const Task again = ParseTask(TaskToJsonText(planar), kPrimitives / "again.json");
  EXPECT_TRUE(again.planar);
  EXPECT_TRUE(again.desired.X_OH->IsApprox(*planar.desired.X_OH, 1e-12));
}

TEST(PlanarTask, AChangeOutOfThePlaneHasNoPlanarVersion) {
  const Task flip = ReadTask(kPrimitives / "009_gelatin_box-flip-180.json");
  const std::string message = InputErrorOf([&] { PlanarVersion(flip, 0.002, 0.035); });
  EXPECT_NE(message.find("field 'desired.hand_pose': the change leaves the initial pad plane"),
            std::string::npos)
      << message;
  // Within the bounds only: the banana's 4 cm slide leaves the plane by 2.2 mm.
  const Task slide = ReadTask(kPrimitives / "011_banana-slide-0.04.json");
  EXPECT_THROW(PlanarVersion(slide, 0.002, 0.035), InputError);
  EXPECT_TRUE(PlanarVersion(slide, 0.003, 0.035).planar);
}

TEST(PlanarTask, TheResidualOfATurnAboutAnotherAxis) {
  const Pose X_OH_i = Pose::FromTranslation({0.01, 0.0, 0.0});
  const double tilt = 0.1;
  const Pose T(Eigen::Vector3d(0.0, 0.0, 0.004),
               Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX())) *
                   Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())));
  const PlanarResidual r = PlanarResidualOf(X_OH_i, X_OH_i * T);
  EXPECT_NEAR(r.offset_m, 0.004, 1e-12);
  EXPECT_NEAR(r.tilt_rad, tilt, 1e-12);
}

TEST(TaskAssets, MissingAndEmptyMeshesAreNamedWithTheTaskField) {
  const fs::path dir = fs::temp_directory_path() / "ihm_task_assets_test";
  fs::create_directories(dir);
  std::string text = ReadAll(kExample);
  text = Replace(text, "../../data/ycb/009_gelatin_box/textured.obj", "nowhere/missing.obj");
  const fs::path missing = dir / "missing.json";
  std::ofstream(missing) << text;
  MeshCache cache;
  std::string message = InputErrorOf([&] { CheckTaskAssets(ReadTask(missing), cache); });
  EXPECT_NE(message.find("missing.json: field 'object.mesh': \"nowhere/missing.obj\""),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("no such mesh file"), std::string::npos) << message;

  std::ofstream(dir / "empty.obj") << "# no triangles\nv 0 0 0\n";
  const fs::path empty = dir / "empty.json";
  std::ofstream(empty) << Replace(text, "nowhere/missing.obj", "empty.obj");
  message = InputErrorOf([&] { CheckTaskAssets(ReadTask(empty), cache); });
  EXPECT_NE(message.find("empty.json: field 'object.mesh': \"empty.obj\""), std::string::npos)
      << message;
}

TEST(TaskAssets, FaceIndexBeyondTheMeshIsRejected) {
  Task task = ReadTask(kRoot / "scenes" / "tasks" / "paper" / "level3-009_gelatin_box-task2.json");
  task.desired.contact_region = ContactRegion{ContactRegion::Kind::kFaces, {}, {0, 16384}, 0.0};
  MeshCache cache;
  const std::string message = InputErrorOf([&] { CheckTaskAssets(task, cache); });
  EXPECT_NE(message.find("field 'desired.contact_region.faces[1]': face 16384 does not exist (the "
                         "mesh has 16384 triangles)"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace ihm
