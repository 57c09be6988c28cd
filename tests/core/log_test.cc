#include "core/log.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "core/gzip.h"
#include "tests/support/expect_input_error.h"

namespace ihm {
namespace {

namespace fs = std::filesystem;
using testing::InputErrorOf;

const fs::path kExample =
    fs::path(IHM_SOURCE_ROOT) / "tests" / "data" / "formats" / "log.example.jsonl";

fs::path Temp(const std::string& name, const std::string& content) {
  const fs::path file = fs::temp_directory_path() / name;
  std::ofstream(file, std::ios::binary) << content;
  return file;
}

std::vector<std::string> Lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Log, ReadsTheNormativeExample) {
  LogReader reader(kExample);
  const LogHeader& h = reader.header();
  EXPECT_EQ(h.task, "paper/level3/009_gelatin_box-task2");
  EXPECT_DOUBLE_EQ(h.dt_s, 0.001);
  ASSERT_EQ(h.bodies.size(), 7u);
  EXPECT_EQ(h.FindBody("hand1/finger_left")->hand, 1);
  EXPECT_EQ(h.FindBody("table")->role, BodyRole::kFixture);
  LogStep step;
  ASSERT_TRUE(reader.Next(&step));
  EXPECT_EQ(step.phase, Phase::kSetup);
  EXPECT_EQ(step.contacts.size(), 2u);
  EXPECT_DOUBLE_EQ(step.contacts[0].normal_force_n, 5.1);
  ASSERT_TRUE(reader.Next(&step));
  EXPECT_EQ(step.phase, Phase::kHoldInitial);
  EXPECT_TRUE(step.X_WB.at("hand0/palm").translation().isApprox(Eigen::Vector3d(0.5, 0, 0.38)));
  EXPECT_FALSE(reader.Next(&step));
  EXPECT_FALSE(reader.truncated_last_line().has_value());
}

TEST(Log, WriterOutputReadsBackTheSame) {
  LogReader reader(kExample);
  const fs::path out = fs::temp_directory_path() / "ihm_log_roundtrip.jsonl";
  {
    LogWriter writer(out, reader.header());
    LogStep step;
    while (reader.Next(&step)) writer.Write(step);
    writer.Close();
  }
  LogReader again(out);
  EXPECT_EQ(LogHeaderToJsonLine(again.header()), LogHeaderToJsonLine(reader.header()));
  LogStep a, b;
  LogReader first(kExample);
  while (first.Next(&a)) {
    ASSERT_TRUE(again.Next(&b));
    EXPECT_EQ(LogStepToJsonLine(a), LogStepToJsonLine(b));
  }
  EXPECT_FALSE(again.Next(&b));
}

// A diverged world's non-finite values are left out of their step (its trial's record says it
// diverged): the line still reads back, with what was finite.
TEST(Log, ANonFiniteValueIsLeftOutOfItsStepAndTheLineReadsBack) {
  LogReader reader(kExample);
  LogStep step;
  ASSERT_TRUE(reader.Next(&step));
  const double nan = std::nan("");
  ASSERT_GE(step.X_WB.size(), 2u);
  ASSERT_FALSE(step.contacts.empty());
  const std::size_t bodies = step.X_WB.size(), contacts = step.contacts.size();
  step.X_WB.begin()->second = Pose::FromTranslation({nan, 0.0, 0.0});
  step.contacts[0].normal_force_n = std::numeric_limits<double>::infinity();
  if (!step.grippers.empty()) step.grippers[0].width_m = nan;
  const std::string line = LogStepToJsonLine(step);
  EXPECT_EQ(line.find("null"), std::string::npos) << line;
  LogReader diverged(std::make_unique<std::istringstream>(LogHeaderToJsonLine(reader.header()) +
                                                          "\n" + line + "\n"),
                     "diverged");
  LogStep back;
  ASSERT_TRUE(diverged.Next(&back));
  EXPECT_EQ(back.X_WB.size(), bodies - 1);
  EXPECT_EQ(back.contacts.size(), contacts - 1);
}

// Lines wait in the writer for a large write; many steps past that size, or a writer gone without
// Close (a trial cut short by an exception), leave every step in the file.
TEST(Log, EveryStepWrittenReachesTheFile) {
  LogReader reader(kExample);
  LogStep step;
  ASSERT_TRUE(reader.Next(&step));
  const fs::path out = fs::temp_directory_path() / "ihm_log_many.jsonl";
  for (const bool close : {true, false}) {
    {
      LogWriter writer(out, reader.header());
      for (int i = 0; i < 2000; ++i) writer.Write(step);  // about 1 MB: several writes
      if (close) writer.Close();
    }
    const std::vector<std::string> lines = Lines(out);
    ASSERT_EQ(lines.size(), 2001u) << (close ? "closed" : "not closed");
    EXPECT_EQ(lines.back(), LogStepToJsonLine(step));
  }
}

// A step's line is what dumping the JSON tree of the format would give, byte for byte: numbers
// as nlohmann writes them (shortest round trip, "1.0" for whole values, exponents), keys in the
// format's order, names escaped, extra fields last.
TEST(Log, AStepLineIsTheDumpOfItsJsonTree) {
  LogStep step;
  step.t_s = 5.3100000000000005;
  step.phase = Phase::kExecute;
  step.X_WB["hand0/palm"] =
      Pose(Eigen::Vector3d(0.5, -1e-7, 12345678.25), Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5));
  step.X_WB["object \"quoted\""] = Pose::FromTranslation({1.0, 0.0, -0.3});
  step.grippers.push_back({0, 0.0299999, 20.0});
  step.grippers.push_back({1, 0.085, 1e-300});
  step.grippers.push_back(
      {12, -0.0, 1e300});  // written as dump() writes them (a NaN would leave the entry out)
  step.contacts.push_back({"object", "hand0/finger_left", Eigen::Vector3d(0.1, 0.2, 0.3),
                           Eigen::Vector3d(0, 0, -1), 19.97});
  step.contacts.push_back({"na\u00efve\ttab", "back\\slash", Eigen::Vector3d(1e21, 3.0, -1e-5),
                           Eigen::Vector3d(0, 1, 0), 5e-324});
  step.extra["note"] = "from a robot";
  step.extra["count"] = 3;
  nlohmann::ordered_json tree = nlohmann::ordered_json::object();
  tree["t"] = step.t_s;
  tree["phase"] = "execute";
  nlohmann::ordered_json poses = nlohmann::ordered_json::object();
  for (const auto& [name, pose] : step.X_WB) {
    const auto q = pose.quat_wxyz();
    poses[name] = {
        {"position", {pose.translation().x(), pose.translation().y(), pose.translation().z()}},
        {"orientation_wxyz", {q[0], q[1], q[2], q[3]}}};
  }
  tree["poses"] = poses;
  tree["grippers"] = nlohmann::ordered_json::array();
  for (const auto& g : step.grippers)
    tree["grippers"].push_back({{"hand", g.hand}, {"width_m", g.width_m}, {"force_n", g.force_n}});
  tree["contacts"] = nlohmann::ordered_json::array();
  for (const auto& c : step.contacts) {
    tree["contacts"].push_back({{"a", c.a},
                                {"b", c.b},
                                {"point", {c.point_W.x(), c.point_W.y(), c.point_W.z()}},
                                {"normal", {c.normal_W.x(), c.normal_W.y(), c.normal_W.z()}},
                                {"normal_force_n", c.normal_force_n}});
  }
  tree["note"] = "from a robot";
  tree["count"] = 3;
  EXPECT_EQ(LogStepToJsonLine(step), tree.dump());
}

TEST(Log, ATornLastLineEndsTheStreamAndIsReported) {
  const auto lines = Lines(kExample);
  const std::string torn =
      lines[0] + "\n" + lines[1] + "\n" + lines[2].substr(0, lines[2].size() / 2);
  LogReader reader(Temp("ihm_log_torn.jsonl", torn));
  LogStep step;
  EXPECT_TRUE(reader.Next(&step));
  EXPECT_FALSE(reader.Next(&step));
  ASSERT_TRUE(reader.truncated_last_line().has_value());
  EXPECT_EQ(*reader.truncated_last_line(), 3);
}

TEST(Log, ABadLineInTheMiddleIsAnErrorWithItsLineNumber) {
  const auto lines = Lines(kExample);
  const std::string text = lines[0] + "\n" + lines[1].substr(0, 20) + "\n" + lines[2] + "\n";
  LogReader reader(Temp("ihm_log_bad_middle.jsonl", text));
  LogStep step;
  const std::string message = InputErrorOf([&] { reader.Next(&step); });
  EXPECT_NE(message.find("ihm_log_bad_middle.jsonl:2: not valid JSON"), std::string::npos)
      << message;
}

struct Case {
  const char* name;
  std::string header;
  std::string step;
  const char* expected;
};

std::string ExampleHeader() { return Lines(kExample)[0]; }
std::string ExampleStep() { return Lines(kExample)[1]; }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

TEST(Log, MalformedHeadersAndStepsAreRejected) {
  const std::vector<Case> cases = {
      {"version", Replace(ExampleHeader(), "ihmbench.log/1", "ihmbench.log/3"), ExampleStep(),
       ":1: field 'format': unsupported version \"3\""},
      {"role", Replace(ExampleHeader(), "\"role\": \"ground\"", "\"role\": \"sky\""), ExampleStep(),
       "field 'bodies[6].role': unknown role \"sky\""},
      {"two objects",
       Replace(ExampleHeader(), "\"name\": \"table\", \"role\": \"fixture\"",
               "\"name\": \"table\", \"role\": \"object\""),
       ExampleStep(), "exactly one body must have role \"object\", found 2"},
      {"hand index",
       Replace(ExampleHeader(), "\"role\": \"hand\", \"hand\": 1", "\"role\": \"hand\""),
       ExampleStep(), "field 'bodies[4].hand': missing"},
      {"undeclared contact body", ExampleHeader(),
       Replace(ExampleStep(), "\"b\": \"hand0/finger_left\"", "\"b\": \"ghost\""),
       ":2: field 'contacts[0].b': body \"ghost\" is not declared in the header"},
      {"undeclared pose", ExampleHeader(),
       Replace(ExampleStep(), "\"hand0/palm\":", "\"hand9/palm\":"),
       "field 'poses.hand9/palm': body \"hand9/palm\" is not declared"},
      {"phase", ExampleHeader(), Replace(ExampleStep(), "\"setup\"", "\"warmup\""),
       "field 'phase': unknown phase \"warmup\""},
      {"negative force", ExampleHeader(),
       Replace(ExampleStep(), "\"normal_force_n\": 5.1", "\"normal_force_n\": -5.1"),
       "field 'contacts[0].normal_force_n': must be >= 0"},
      {"undeclared hand", ExampleHeader(),
       Replace(ExampleStep(), "\"grippers\": [{\"hand\": 0", "\"grippers\": [{\"hand\": 5"),
       "field 'grippers[0].hand': no body of hand 5 is declared"},
      {"shape kind",
       Replace(ExampleHeader(), "\"role\": \"fixture\"",
               "\"role\": \"fixture\", \"shape\": [{\"box_m\": [1, 1, 1], \"mesh\": \"t.obj\"}]"),
       ExampleStep(),
       "field 'bodies[5].shape[0]': a shape part needs exactly one of box_m, cylinder_m or mesh"},
      {"shape size",
       Replace(ExampleHeader(), "\"role\": \"fixture\"",
               "\"role\": \"fixture\", \"shape\": [{\"box_m\": [1, 0, 1]}]"),
       ExampleStep(), "field 'bodies[5].shape[0].box_m': box extents must all be > 0"},
      {"cylinder",
       Replace(ExampleHeader(), "\"role\": \"fixture\"",
               "\"role\": \"fixture\", \"shape\": [{\"cylinder_m\": [0.02]}]"),
       ExampleStep(), "field 'bodies[5].shape[0].cylinder_m': expected [diameter, length]"},
      {"quaternion", ExampleHeader(),
       Replace(ExampleStep(), "\"orientation_wxyz\": [1, 0, 0, 0]",
               "\"orientation_wxyz\": [0, 0, 0, 0]"),
       "field 'poses.object.orientation_wxyz': not a unit quaternion (norm 0"},
  };
  for (const Case& c : cases) {
    const fs::path file = Temp("ihm_log_case.jsonl", c.header + "\n" + c.step + "\n");
    const std::string message = InputErrorOf([&] {
      LogReader reader(file);
      LogStep step;
      while (reader.Next(&step)) {
      }
    });
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
  }
}

TEST(Log, BodyShapesAndFixedPosesRoundTrip) {
  LogHeader header;
  header.task = "t";
  header.engine = "bullet";
  header.dt_s = 0.01;
  LogBody object;
  object.name = "object";
  ShapePart mesh;
  mesh.kind = ShapePart::Kind::kMesh;
  mesh.mesh_file = "data/ycb/009_gelatin_box/textured.obj";
  mesh.X_BS = Pose::FromTranslation({0.01, 0.0, 0.0});
  object.shape = {mesh};
  LogBody peg;
  peg.name = "peg";
  peg.role = BodyRole::kFixture;
  ShapePart cylinder;
  cylinder.kind = ShapePart::Kind::kCylinder;
  cylinder.cylinder_diameter_m = 0.02;
  cylinder.cylinder_length_m = 0.1;
  ShapePart box;
  box.box_size_m = {0.1, 0.2, 0.3};
  peg.shape = {cylinder, box};
  peg.X_WB_fixed = Pose::FromTranslation({0.5, 0.1, 0.05});
  header.bodies = {object, peg};
  const fs::path file = Temp("ihm_log_shapes.jsonl", LogHeaderToJsonLine(header) + "\n");
  const LogReader reader(file);
  const LogHeader& back = reader.header();
  ASSERT_EQ(back.bodies.size(), 2u);
  ASSERT_EQ(back.bodies[0].shape.size(), 1u);
  EXPECT_EQ(back.bodies[0].shape[0].kind, ShapePart::Kind::kMesh);
  EXPECT_EQ(back.bodies[0].shape[0].mesh_file, mesh.mesh_file);
  EXPECT_TRUE(back.bodies[0].shape[0].X_BS.IsApprox(mesh.X_BS));
  EXPECT_FALSE(back.bodies[0].X_WB_fixed.has_value());
  ASSERT_EQ(back.bodies[1].shape.size(), 2u);
  EXPECT_EQ(back.bodies[1].shape[0].kind, ShapePart::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(back.bodies[1].shape[0].cylinder_diameter_m, 0.02);
  EXPECT_DOUBLE_EQ(back.bodies[1].shape[0].cylinder_length_m, 0.1);
  EXPECT_TRUE(back.bodies[1].shape[1].box_size_m.isApprox(box.box_size_m));
  ASSERT_TRUE(back.bodies[1].X_WB_fixed.has_value());
  EXPECT_TRUE(back.bodies[1].X_WB_fixed->IsApprox(*peg.X_WB_fixed));
  // The shapes are not "extra": writing the header again gives the same line.
  EXPECT_EQ(LogHeaderToJsonLine(back), LogHeaderToJsonLine(header));
}

TEST(Log, AGzipLogReadsAsThePlainOneAndACutOneEndsOnATornLine) {
  const fs::path plain = kExample;
  const fs::path gz = fs::temp_directory_path() / "ihm_log_example.jsonl.gz";
  GzipFile(plain, gz);
  LogReader a(plain), b(gz);
  EXPECT_EQ(LogHeaderToJsonLine(a.header()), LogHeaderToJsonLine(b.header()));
  LogStep sa, sb;
  int steps = 0;
  while (a.Next(&sa)) {
    ASSERT_TRUE(b.Next(&sb));
    EXPECT_EQ(LogStepToJsonLine(sa), LogStepToJsonLine(sb));
    ++steps;
  }
  EXPECT_FALSE(b.Next(&sb));
  EXPECT_EQ(steps, 2);
  // A gzip file cut in the middle (a sweep killed while compressing): what it holds, then torn.
  const std::string bytes = [&] {
    std::ifstream in(gz, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }();
  const fs::path cut = Temp("ihm_log_cut.jsonl.gz", bytes.substr(0, bytes.size() * 3 / 4));
  bool truncated = false;
  const std::string text = ReadGzipFile(cut, &truncated);
  EXPECT_TRUE(truncated);
  EXPECT_LT(text.size(), fs::file_size(plain));
  EXPECT_NE(InputErrorOf([&] { ReadGzipFile(plain); }).find("not a gzip file"), std::string::npos);
}

// A log written compressed as it goes (a sweep's kept log) is the plain one, byte for byte.
TEST(Log, AWriterThatCompressesWritesThePlainLogsBytes) {
  LogReader example(kExample);
  const fs::path plain = fs::temp_directory_path() / "ihm_log_written.jsonl";
  const fs::path gz = fs::temp_directory_path() / "ihm_log_written.jsonl.gz";
  {
    LogWriter a(plain, example.header());
    LogWriter b(gz, example.header(), LogCompression::kGzip);
    for (LogStep step; example.Next(&step);) {
      a.Write(step);
      b.Write(step);
    }
    a.Close();
    b.Close();
  }
  std::ifstream in(plain, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(ReadGzipFile(gz), bytes);
  EXPECT_LT(fs::file_size(gz), fs::file_size(plain));
}

TEST(Log, TimeGoingBackIsRejected) {
  const auto lines = Lines(kExample);
  const std::string text = lines[0] + "\n" + lines[2] + "\n" + lines[1] + "\n";
  LogReader reader(Temp("ihm_log_time.jsonl", text));
  LogStep step;
  ASSERT_TRUE(reader.Next(&step));
  const std::string message = InputErrorOf([&] { reader.Next(&step); });
  EXPECT_NE(message.find(":3: field 't': time goes back"), std::string::npos) << message;
}

}  // namespace
}  // namespace ihm
