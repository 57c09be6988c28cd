#include "core/paper_import.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/csv.h"
#include "core/mesh_io.h"
#include "core/mesh_query.h"
#include "tests/support/expect_input_error.h"

namespace ihm {
namespace {

namespace fs = std::filesystem;
using testing::InputErrorOf;

const fs::path kRoot = IHM_SOURCE_ROOT;
const std::vector<fs::path> kPaperCsv = {kRoot / "data" / "paper" / "hand_poses.csv",
                                         kRoot / "data" / "paper" / "level3_contacts.csv"};

PaperImportOptions ShippedOptions() {
  PaperImportOptions options;
  options.ycb_dir = kRoot / "data" / "ycb";
  options.out_dir = kRoot / "scenes" / "tasks" / "paper";
  return options;
}

// One import shared by the tests below (it registers four meshes).
const PaperImport& Shipped() {
  static const PaperImport result = ImportPaperTasks(kPaperCsv, ShippedOptions());
  return result;
}

const Task& TaskNamed(const std::string& name) {
  for (const Task& t : Shipped().tasks) {
    if (t.name == name) return t;
  }
  ADD_FAILURE() << "no task " << name;
  static const Task kNone;
  return kNone;
}

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PaperImport, Yields100LevelI4LevelIIAnd4LevelIIITasksWithUniqueNames) {
  int count[4] = {0, 0, 0, 0};
  std::set<std::string> names;
  for (const Task& t : Shipped().tasks) {
    ++count[t.level];
    names.insert(t.name);
  }
  EXPECT_EQ(count[1], 100);
  EXPECT_EQ(count[2], 4);
  EXPECT_EQ(count[3], 4);
  EXPECT_EQ(names.size(), 108u);
  // Two initial grasps with five desired poses each, per Level I object.
  EXPECT_EQ(TaskNamed("paper/level1/013_apple-i2-d5").level, 1);
  EXPECT_EQ(TaskNamed("paper/level1/043_phillips_screwdriver-i1-d1").object.id,
            "043_phillips_screwdriver");
}

// The shipped task files are exactly what the importer writes: nobody edited them by hand.
TEST(PaperImport, ShippedTaskFilesAreTheImportersOutput) {
  int compared = 0;
  for (const Task& t : Shipped().tasks) {
    const fs::path file = kRoot / "scenes" / "tasks" / "paper" / PaperTaskFileName(t.name);
    EXPECT_EQ(t.file, file);
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(ReadAll(file), TaskToJsonText(t)) << file;
    ++compared;
  }
  EXPECT_EQ(compared, 108);
}

// A Level II task is its Level III task's regions alone: the same object, H_i, contacts and
// regions, and no desired hand pose (paper Sec. II-A: the hand pose there is free).
TEST(PaperImport, LevelIITasksAreTheLevelIIIRegionsWithoutTheDesiredHandPose) {
  for (const Task& t : Shipped().tasks) {
    if (t.level != 2) continue;
    const std::string rest = t.name.substr(std::string("paper/level2/").size());
    const Task& level3 = TaskNamed("paper/level3/" + rest);
    EXPECT_FALSE(t.desired.X_OH.has_value()) << t.name;
    ASSERT_TRUE(t.initial.X_OH.has_value()) << t.name;  // the grasp a setup makes
    EXPECT_TRUE(t.initial.X_OH->IsApprox(*level3.initial.X_OH)) << t.name;
    EXPECT_EQ(t.desired.contacts_O, level3.desired.contacts_O) << t.name;
    ASSERT_TRUE(t.desired.contact_region.has_value()) << t.name;
    EXPECT_EQ(t.desired.contact_region->radius_m, level3.desired.contact_region->radius_m);
    EXPECT_TRUE(t.object.X_MO.IsApprox(level3.object.X_MO)) << t.name;
  }
}

// Stated tolerance: every Level III fingertip contact within 4 mm of the google_16k surface (the
// data is rounded to 1 mm; median vertex spacing 1.6–3.8 mm), the gelatin box within 1 mm.
TEST(PaperImport, LevelIIIContactsLieOnTheMeshSurface) {
  for (const Task& t : Shipped().tasks) {
    if (t.level != 3) continue;
    const TriangleMesh mesh = LoadMesh(t.mesh_path());
    const double tolerance = t.object.id == "009_gelatin_box" ? 1e-3 : 4e-3;
    for (const auto* grasp : {&t.initial, &t.desired}) {
      ASSERT_EQ(grasp->contacts_O.size(), 2u);
      for (const auto& p_O : grasp->contacts_O) {
        EXPECT_LT(ClosestSurfacePoint(mesh, t.object.X_MO * p_O).distance, tolerance) << t.name;
      }
    }
  }
}

TEST(PaperImport, LevelIIIFingertipsFaceEachOtherAcrossTheObject) {
  for (const Task& t : Shipped().tasks) {
    if (t.level != 3) continue;
    const TriangleMesh mesh = LoadMesh(t.mesh_path());
    for (const auto* grasp : {&t.initial, &t.desired}) {
      const Eigen::Vector3d c1 = t.object.X_MO * grasp->contacts_O[0];
      const Eigen::Vector3d c2 = t.object.X_MO * grasp->contacts_O[1];
      const Eigen::Vector3d u = (c2 - c1).normalized();
      const Eigen::Vector3d n1 = MeanNormalNear(mesh, ClosestSurfacePoint(mesh, c1).point, 0.003);
      const Eigen::Vector3d n2 = MeanNormalNear(mesh, ClosestSurfacePoint(mesh, c2).point, 0.003);
      EXPECT_GT(-n1.dot(u), 0.9) << t.name << ": tip 1 normal does not point away from tip 2";
      EXPECT_GT(n2.dot(u), 0.9) << t.name << ": tip 2 normal does not point away from tip 1";
      EXPECT_GT(WindingNumber(mesh, (c1 + c2) / 2), 0.5)
          << t.name << ": the object is not between the tips";
      // The hand frame's z axis lies along the line of the fingertips, within the spatula's 20°
      // tilt; its sign is not consistent in the data (the potted meat can runs contact 2 → 1).
      EXPECT_GT(std::abs((grasp->X_OH->rotation() * Eigen::Vector3d::UnitZ()).dot(u)), 0.93)
          << t.name;
      EXPECT_TRUE(
          grasp->X_OH->translation().isApprox((grasp->contacts_O[0] + grasp->contacts_O[1]) / 2));
    }
  }
}

TEST(PaperImport, LevelIIIRegionsAreDiscsAroundTheContacts) {
  const Task& t = TaskNamed("paper/level3/009_gelatin_box-task2");
  ASSERT_TRUE(t.desired.contact_region.has_value());
  EXPECT_EQ(t.desired.contact_region->kind, ContactRegion::Kind::kAroundContacts);
  EXPECT_DOUBLE_EQ(t.desired.contact_region->radius_m, 0.01);
  // The example file's frame for the same task (bounding-box centre) is within a few mm.
  EXPECT_LT((t.object.X_MO.translation() - Eigen::Vector3d(-0.02277, -0.00824, 0.01449)).norm(),
            0.006);
}

TEST(PaperImport, TheSpatulaSlipIsReportedAndTheContactsFileWins) {
  const Task& t = TaskNamed("paper/level3/033_spatula-task2");
  EXPECT_NEAR(t.initial.X_OH->translation().y(), -0.14, 1e-12);
  int slips = 0;
  for (const auto& f : Shipped().findings) {
    if (f.find("spatula Level III initial") != std::string::npos &&
        f.find("data slip") != std::string::npos)
      ++slips;
  }
  EXPECT_EQ(slips, 1);
}

TEST(PaperImport, RxRyRzReproducesTheLevelIIIQuaternionsAndRzRyRxDoesNot) {
  int agree = 0;
  for (const auto& f : Shipped().findings) {
    EXPECT_EQ(f.find("DISAGREES"), std::string::npos) << f;
    agree += f.find("Orientation agrees") != std::string::npos;
  }
  EXPECT_EQ(agree, 8);  // initial and desired of four tasks

  PaperImportOptions other = ShippedOptions();
  other.euler_level3 = EulerOrder::kRzRyRx;
  const PaperImport result = ImportPaperTasks(kPaperCsv, other);
  bool cracker_disagrees = false;
  for (const auto& f : result.findings) {
    cracker_disagrees |= f.find("cracker box Level III desired") != std::string::npos &&
                         f.find("DISAGREES") != std::string::npos;
  }
  EXPECT_TRUE(cracker_disagrees);
}

struct Span {
  double min = 1e9, max = 0, mean = 0;
};

Span OrientationSpan(const PaperImport& result) {
  Span s;
  int n = 0;
  for (const Task& t : result.tasks) {
    if (t.level != 1) continue;
    const double pct = 100 * QuatDistance(t.initial.X_OH->rotation(), t.desired.X_OH->rotation());
    s.min = std::min(s.min, pct);
    s.max = std::max(s.max, pct);
    s.mean += pct;
    ++n;
  }
  s.mean /= n;
  return s;
}

// The paper, Sec. IV-A: goal orientations 1.53 % to 30.7 % from the initial grasps, mean 11.96 %;
// positions 0.8 to 8.33 cm, mean 4.87 cm.
TEST(PaperImport, LevelIAnglesReproduceThePapersGoalFiguresUnderRzRyRx) {
  const Span s = OrientationSpan(Shipped());
  EXPECT_NEAR(s.min, 1.53, 0.005);
  EXPECT_NEAR(s.max, 30.7, 0.05);
  EXPECT_NEAR(s.mean, 11.96, 0.02);

  PaperImportOptions other = ShippedOptions();
  other.euler_level1 = EulerOrder::kRxRyRz;
  const Span wrong = OrientationSpan(ImportPaperTasks(kPaperCsv, other));
  EXPECT_GT(wrong.max, 35.0);

  double lo = 1e9, hi = 0, sum = 0;
  for (const Task& t : Shipped().tasks) {
    if (t.level != 1) continue;
    const double cm = 100 * (t.desired.X_OH->translation() - t.initial.X_OH->translation()).norm();
    lo = std::min(lo, cm);
    hi = std::max(hi, cm);
    sum += cm;
  }
  EXPECT_NEAR(lo, 0.8, 0.05);
  EXPECT_NEAR(hi, 8.33, 0.005);
  EXPECT_NEAR(sum / 100, 4.87, 0.005);
}

// A box whose contacts were written in a frame shifted by a known offset: registration recovers it.
TEST(RegisterContacts, RecoversAKnownTranslationOfABox) {
  const fs::path obj = fs::temp_directory_path() / "ihm_register_box.obj";
  // 4 × 6 × 2 cm box with corner at the origin (its own bounding-box centre is (2, 3, 1) cm).
  std::ofstream(obj)
      << "v 0 0 0\nv 0.04 0 0\nv 0.04 0.06 0\nv 0 0.06 0\nv 0 0 0.02\nv 0.04 0 0.02\n"
         "v 0.04 0.06 0.02\nv 0 0.06 0.02\n"
         "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
         "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  const TriangleMesh mesh = LoadMesh(obj);
  // Contacts in a frame at the box centre, offset by 1.5 mm in x and 0.8 mm in z.
  const Eigen::Vector3d offset(0.0015, 0.0, 0.0008);
  const std::vector<Eigen::Vector3d> p_O = {
      Eigen::Vector3d(-0.02, 0.01, 0.0) - offset, Eigen::Vector3d(0.02, 0.01, 0.0) - offset,
      Eigen::Vector3d(0.0, -0.005, -0.01) - offset, Eigen::Vector3d(0.0, -0.005, 0.01) - offset};
  const Registration reg = RegisterContacts(mesh, p_O);
  EXPECT_EQ(reg.candidate, "bounding-box centre");
  EXPECT_TRUE(reg.X_MO.translation().isApprox(Eigen::Vector3d(0.02, 0.03, 0.01) + offset, 1e-5))
      << reg.X_MO.translation().transpose();
  for (double d : reg.contact_distance_m) EXPECT_LT(d, 2e-6);
  for (double c : reg.facing_cos) EXPECT_GT(c, 0.999);
}

TEST(Csv, QuotedFieldsCommasEscapesAndCrlf) {
  const auto rows = ParseCsv("a,\"b,c\",\"say \"\"hi\"\"\"\r\n1,2,3\r\n\r\n", "t.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"a", "b,c", "say \"hi\""}));
  EXPECT_EQ(rows[1].line, 2);
  EXPECT_NE(InputErrorOf([] {
              ParseCsv("a,\"open\n", "t.csv");
            }).find("t.csv:1: unterminated quoted field"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              ParseNumberList("1,nan,3", 3, "w", "f");
            }).find("\"nan\" is not a finite number"),
            std::string::npos);
}

TEST(PaperImport, MalformedRowsAreNamedByFileLineAndColumn) {
  const fs::path dir = fs::temp_directory_path() / "ihm_paper_bad";
  fs::create_directories(dir);
  const std::string header = "Object,Initial palm pose,Desired palm pose\n";
  const std::string contacts_header =
      "Object,Task,Initial contact1,Initial contact2,Initial orientation,Desired contact1,Desired "
      "contact2,Desired orientation\n";
  struct Case {
    std::string text;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {header + "teapot,\"0,0,0,0,0,0\",\"0,0,0,0,0,0\"\n",
       ":2: field 'Object': unknown object \"teapot\""},
      {header + "apple,\"0,0,0,0,0\",\"0,0,0,0,0,0\"\n",
       ":2: field 'Initial palm pose': expected 6 comma-separated numbers, got 5"},
      {header + "apple,\"0,0,x,0,0,0\",\"0,0,0,0,0,0\"\n",
       "field 'Initial palm pose': \"x\" is not a finite number"},
      {header + "apple,\"0,0,0,0,0,0\"\n", ":2: expected 3 columns, got 2"},
      {contacts_header +
           "gelatin box,2,\"0,0,0\",\"0,0,1\",\"0,0,0,2\",\"0,0,0\",\"0,0,1\",\"0,0,0,1\"\n",
       "field 'Initial orientation': not a unit quaternion qx,qy,qz,qw"},
      {"name,value\nx,1\n", ":1: not a bih_dataset CSV"},
  };
  for (const Case& c : cases) {
    const fs::path file = dir / "bad.csv";
    std::ofstream(file) << c.text;
    const std::string message = InputErrorOf([&] { ImportPaperTasks({file}, ShippedOptions()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_NE(message.find("bad.csv"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace ihm
