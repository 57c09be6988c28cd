#include "core/scene.h"

#include <algorithm>
#include <iterator>
#include <set>

#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/internal/text_file.h"

namespace ihm {
namespace {

using internal::Json;
using internal::JsonNode;

void CheckUniqueName(const JsonNode& node, const std::string& name, std::set<std::string>& seen) {
  if (!seen.insert(name).second) node.Fail("duplicate name \"" + name + "\"");
}

// The arm's overridable figures, by their field names.
struct ArmFigure {
  const char* key;
  std::optional<double> ArmSpec::*member;
};
constexpr ArmFigure kArmFigures[] = {
    {"speed_m_s", &ArmSpec::speed_m_s},
    {"accel_m_s2", &ArmSpec::accel_m_s2},
    {"jerk_m_s3", &ArmSpec::jerk_m_s3},
    {"angular_speed_rad_s", &ArmSpec::angular_speed_rad_s},
    {"angular_accel_rad_s2", &ArmSpec::angular_accel_rad_s2},
    {"angular_jerk_rad_s3", &ArmSpec::angular_jerk_rad_s3},
    {"payload_kg", &ArmSpec::payload_kg},
    {"reach_m", &ArmSpec::reach_m},
};

// A gripper's "arm": a preset's name, or {"preset": ..., overrides of its figures, "base_pose"}.
ArmSpec ParseArm(const JsonNode& node) {
  ArmSpec arm;
  if (node.json().is_string()) {
    arm.preset = node.NonEmptyString();
    return arm;
  }
  if (!node.json().is_object())
    node.Fail("must be an arm preset's name or an object, not " + node.json().dump());
  std::string expected = "preset";
  for (const ArmFigure& f : kArmFigures) expected += std::string(", ") + f.key;
  for (const auto& item : node.json().items()) {
    const std::string& key = item.key();
    const bool known = key == "preset" || key == "base_pose" ||
                       std::any_of(std::begin(kArmFigures), std::end(kArmFigures),
                                   [&](const ArmFigure& f) { return key == f.key; });
    if (!known) node.At(key).Fail("unknown arm field (expected " + expected + " or base_pose)");
  }
  if (const auto preset = node.Find("preset")) arm.preset = preset->NonEmptyString();
  for (const ArmFigure& f : kArmFigures) {
    if (const auto v = node.Find(f.key)) arm.*f.member = v->PositiveNumber();
  }
  if (const auto base = node.Find("base_pose")) arm.X_WBase = base->PoseValue();
  return arm;
}

internal::Json ArmToJson(const ArmSpec& arm) {
  internal::Json j = internal::Json::object();
  if (!arm.preset.empty()) j["preset"] = arm.preset;
  for (const ArmFigure& f : kArmFigures) {
    if (arm.*f.member) j[f.key] = *(arm.*f.member);
  }
  if (arm.X_WBase) j["base_pose"] = internal::PoseToJson(*arm.X_WBase);
  return j;
}

}  // namespace

const char* HardwareLimitsName(HardwareLimits limits) {
  return limits == HardwareLimits::kHardware ? "hardware" : "none";
}

const char* EngineName(Engine engine) { return engine == Engine::kBullet ? "bullet" : "box2d"; }

std::optional<Engine> EngineFromName(const std::string& name) {
  if (name == "bullet") return Engine::kBullet;
  if (name == "box2d") return Engine::kBox2d;
  return std::nullopt;
}

Engine ParseEngineName(const std::string& name, const std::string& file, const std::string& field) {
  const std::optional<Engine> engine = EngineFromName(name);
  if (!engine)
    throw InputError(file, field, "unknown engine \"" + name + "\" (expected bullet or box2d)");
  return *engine;
}

Scene ParseScene(const std::string& text, const std::filesystem::path& file) {
  const std::string file_name = file.string();
  const Json doc = internal::ParseJson(text, file_name);
  internal::CheckFormat(doc, "ihmbench.scene", 1, file_name);
  const JsonNode root(doc, file_name);
  root.ExpectKeys({"format", "name", "engine", "limits", "physics", "object_pose", "grippers",
                   "fixtures", "cameras"});

  Scene scene;
  scene.file = file;
  scene.name = root.At("name").NonEmptyString();
  const JsonNode engine = root.At("engine");
  const std::optional<Engine> engine_kind = EngineFromName(engine.String());
  if (!engine_kind)
    engine.Fail("unknown engine \"" + engine.String() + "\" (expected bullet or box2d)");
  scene.engine = *engine_kind;
  if (const auto limits = root.Find("limits")) {
    const std::string name = limits->String();
    if (name == "hardware") {
      scene.limits = HardwareLimits::kHardware;
    } else if (name == "none") {
      scene.limits = HardwareLimits::kNone;
    } else {
      limits->Fail(
          "unknown limits \"" + name +
          "\" (expected hardware, the robots' published limits, or none, an idealised robot)");
    }
  }

  if (const auto physics = root.Find("physics")) {
    physics->ExpectKeys({"dt_s", "solver_iterations", "gravity_m_s2", "contact_margin_m",
                         "spinning_friction_m", "contact_erp", "friction_anchor_erp",
                         "max_penetration_m", "max_speed_m_s", "max_spin_rad_s",
                         "max_energy_jump_j", "sleep_at_rest_s", "planar_outline"});
    if (const auto dt = physics->Find("dt_s")) {
      scene.physics.dt_s = dt->PositiveNumber();
      if (scene.physics.dt_s < kMinDt_s || scene.physics.dt_s > kMaxDt_s) {
        dt->Fail("must be from 0.0001 to 0.01 s (10 kHz to the logs' 100 Hz), got " +
                 dt->json().dump());
      }
    }
    if (const auto it = physics->Find("solver_iterations")) {
      scene.physics.solver_iterations = it->Int();
      if (scene.physics.solver_iterations < 1 ||
          scene.physics.solver_iterations > kMaxSolverIterations) {
        it->Fail("must be 1.." + std::to_string(kMaxSolverIterations) + ", got " +
                 it->json().dump());
      }
    }
    if (const auto g = physics->Find("gravity_m_s2")) scene.physics.gravity_W = g->Vec3();
    PhysicsSettings& p = scene.physics;
    if (const auto m = physics->Find("contact_margin_m")) p.contact_margin_m = m->PositiveNumber();
    if (const auto s = physics->Find("spinning_friction_m"))
      p.spinning_friction_m = s->NonNegativeNumber();
    if (const auto e = physics->Find("contact_erp")) p.contact_erp = e->ShareNumber();
    if (const auto e = physics->Find("friction_anchor_erp"))
      p.friction_anchor_erp = e->ShareNumber();
    if (const auto d = physics->Find("max_penetration_m"))
      p.max_penetration_m = d->PositiveNumber();
    if (const auto v = physics->Find("max_speed_m_s")) p.max_speed_m_s = v->PositiveNumber();
    if (const auto w = physics->Find("max_spin_rad_s")) p.max_spin_rad_s = w->PositiveNumber();
    if (const auto e = physics->Find("max_energy_jump_j"))
      p.max_energy_jump_j = e->PositiveNumber();
    if (const auto r = physics->Find("sleep_at_rest_s")) p.sleep_at_rest_s = r->NonNegativeNumber();
    if (const auto o = physics->Find("planar_outline")) {
      const std::string outline = o->String();
      if (outline == "shadow") {
        p.planar_outline = PhysicsSettings::PlanarOutline::kShadow;
      } else if (outline == "section") {
        p.planar_outline = PhysicsSettings::PlanarOutline::kSection;
      } else {
        o->Fail("unknown planar outline \"" + outline + "\" (expected shadow or section)");
      }
    }
  }

  if (const auto object_pose = root.Find("object_pose"))
    scene.X_WO_setup = object_pose->PoseValue();

  std::set<std::string> names;
  if (const auto grippers = root.Find("grippers")) {
    for (const auto& g : grippers->Elements()) {
      GripperSpec spec;
      g.ExpectKeys({"name", "preset", "max_width_m", "max_force_n", "min_force_n",
                    "finger_speed_m_s", "finger_accel_m_s2", "mass_kg", "pad_size_m",
                    "pad_friction", "wrist_max_force_n", "wrist_max_torque_nm", "mount_pose",
                    "arm"});
      spec.name = g.At("name").NonEmptyString();
      CheckUniqueName(g.At("name"), spec.name, names);
      spec.preset = g.At("preset").NonEmptyString();
      if (const auto w = g.Find("max_width_m")) spec.max_width_m = w->PositiveNumber();
      if (const auto f = g.Find("max_force_n")) spec.max_force_n = f->PositiveNumber();
      if (const auto f = g.Find("min_force_n")) spec.min_force_n = f->NonNegativeNumber();
      if (const auto v = g.Find("finger_speed_m_s")) spec.finger_speed_m_s = v->PositiveNumber();
      if (const auto a = g.Find("finger_accel_m_s2")) spec.finger_accel_m_s2 = a->PositiveNumber();
      if (const auto m = g.Find("mass_kg")) spec.mass_kg = m->NonNegativeNumber();
      if (const auto pad = g.Find("pad_size_m")) {
        spec.pad_size_m = pad->Vec3();
        if (spec.pad_size_m->minCoeff() <= 0.0) pad->Fail("every extent must be > 0");
      }
      if (const auto mu = g.Find("pad_friction")) spec.pad_friction = mu->NonNegativeNumber();
      if (const auto f = g.Find("wrist_max_force_n")) spec.wrist_max_force_n = f->PositiveNumber();
      if (const auto t = g.Find("wrist_max_torque_nm"))
        spec.wrist_max_torque_nm = t->PositiveNumber();
      if (const auto mount = g.Find("mount_pose")) spec.X_WMount = mount->PoseValue();
      if (const auto arm = g.Find("arm")) spec.arm = ParseArm(*arm);
      scene.grippers.push_back(spec);
    }
  }

  if (const auto fixtures = root.Find("fixtures")) {
    for (const auto& f : fixtures->Elements()) {
      FixtureSpec spec;
      f.ExpectKeys({"name", "type", "size_m", "pose", "friction"});
      spec.name = f.At("name").NonEmptyString();
      CheckUniqueName(f.At("name"), spec.name, names);
      // Logs name bodies "object", "hand0/palm", ...: a fixture must not pass for one of them.
      if (spec.name == "object" || spec.name.find('/') != std::string::npos) {
        f.At("name").Fail(
            "\"" + spec.name +
            "\" is reserved for the object and the hands' links (no \"object\", no \"/\")");
      }
      const JsonNode type = f.At("type");
      spec.type = type.String();
      if (std::find_if(kFixtureTypes.begin(), kFixtureTypes.end(),
                       [&](const char* t) { return spec.type == t; }) == kFixtureTypes.end()) {
        type.Fail("unknown fixture type \"" + spec.type +
                  "\" (expected floor, table, wall, table_edge, peg, corner or ledge)");
      }
      const JsonNode size = f.At("size_m");
      spec.size_m = size.Vec3();
      if (spec.size_m.minCoeff() <= 0.0) size.Fail("every extent must be > 0");
      if (const auto pose = f.Find("pose")) spec.X_WF = pose->PoseValue();
      if (const auto mu = f.Find("friction")) spec.friction = mu->NonNegativeNumber();
      scene.fixtures.push_back(spec);
    }
  }

  if (const auto cameras = root.Find("cameras")) {
    for (const auto& c : cameras->Elements()) {
      CameraSpec spec;
      c.ExpectKeys({"name", "position", "target", "up", "fov_y_deg", "width_px", "height_px"});
      spec.name = c.At("name").NonEmptyString();
      if (const auto p = c.Find("position")) spec.position_W = p->Vec3();
      if (const auto t = c.Find("target")) spec.target_W = t->Vec3();
      if (const auto u = c.Find("up")) spec.up_W = u->Vec3();
      if ((spec.target_W - spec.position_W).norm() == 0.0) c.Fail("position and target coincide");
      if (const auto fov = c.Find("fov_y_deg")) {
        spec.fov_y_deg = fov->PositiveNumber();
        if (spec.fov_y_deg >= 180.0) fov->Fail("must be < 180");
      }
      if (const auto w = c.Find("width_px")) spec.width_px = w->Int();
      if (const auto h = c.Find("height_px")) spec.height_px = h->Int();
      if (spec.width_px < 1 || spec.height_px < 1 || spec.width_px > 8192 ||
          spec.height_px > 8192) {
        c.Fail("image size must be 1..8192 pixels per side");
      }
      scene.cameras.push_back(spec);
    }
  }
  return scene;
}

Scene ReadScene(const std::filesystem::path& file) {
  return ParseScene(internal::ReadTextFile(file, "scene"), file);
}

std::string SceneToJsonText(const Scene& scene) {
  using internal::PoseToJson;
  using internal::Vec3ToJson;
  Json doc = Json::object();
  doc["format"] = kSceneFormat;
  doc["name"] = scene.name;
  doc["engine"] = EngineName(scene.engine);
  doc["limits"] = HardwareLimitsName(scene.limits);
  doc["object_pose"] = PoseToJson(scene.X_WO_setup);
  doc["physics"] = {{"dt_s", scene.physics.dt_s},
                    {"solver_iterations", scene.physics.solver_iterations},
                    {"gravity_m_s2", Vec3ToJson(scene.physics.gravity_W)},
                    {"contact_margin_m", scene.physics.contact_margin_m},
                    {"spinning_friction_m", scene.physics.spinning_friction_m},
                    {"contact_erp", scene.physics.contact_erp},
                    {"friction_anchor_erp", scene.physics.friction_anchor_erp},
                    {"max_penetration_m", scene.physics.max_penetration_m},
                    {"max_speed_m_s", scene.physics.max_speed_m_s},
                    {"max_spin_rad_s", scene.physics.max_spin_rad_s},
                    {"max_energy_jump_j", scene.physics.max_energy_jump_j},
                    {"sleep_at_rest_s", scene.physics.sleep_at_rest_s}};
  if (scene.engine == Engine::kBox2d) {
    doc["physics"]["planar_outline"] =
        scene.physics.planar_outline == PhysicsSettings::PlanarOutline::kShadow ? "shadow"
                                                                                : "section";
  }
  Json grippers = Json::array();
  for (const auto& g : scene.grippers) {
    Json j = {{"name", g.name}, {"preset", g.preset}};
    if (g.max_width_m) j["max_width_m"] = *g.max_width_m;
    if (g.max_force_n) j["max_force_n"] = *g.max_force_n;
    if (g.min_force_n) j["min_force_n"] = *g.min_force_n;
    if (g.finger_speed_m_s) j["finger_speed_m_s"] = *g.finger_speed_m_s;
    if (g.finger_accel_m_s2) j["finger_accel_m_s2"] = *g.finger_accel_m_s2;
    if (g.mass_kg) j["mass_kg"] = *g.mass_kg;
    if (g.pad_size_m) j["pad_size_m"] = Vec3ToJson(*g.pad_size_m);
    if (g.pad_friction) j["pad_friction"] = *g.pad_friction;
    if (g.wrist_max_force_n) j["wrist_max_force_n"] = *g.wrist_max_force_n;
    if (g.wrist_max_torque_nm) j["wrist_max_torque_nm"] = *g.wrist_max_torque_nm;
    j["mount_pose"] = PoseToJson(g.X_WMount);
    if (const Json arm = ArmToJson(g.arm); !arm.empty()) j["arm"] = arm;
    grippers.push_back(j);
  }
  doc["grippers"] = grippers;
  Json fixtures = Json::array();
  for (const auto& f : scene.fixtures) {
    fixtures.push_back({{"name", f.name},
                        {"type", f.type},
                        {"size_m", Vec3ToJson(f.size_m)},
                        {"pose", PoseToJson(f.X_WF)},
                        {"friction", f.friction}});
  }
  doc["fixtures"] = fixtures;
  Json cameras = Json::array();
  for (const auto& c : scene.cameras) {
    cameras.push_back({{"name", c.name},
                       {"position", Vec3ToJson(c.position_W)},
                       {"target", Vec3ToJson(c.target_W)},
                       {"up", Vec3ToJson(c.up_W)},
                       {"fov_y_deg", c.fov_y_deg},
                       {"width_px", c.width_px},
                       {"height_px", c.height_px}});
  }
  doc["cameras"] = cameras;
  return doc.dump(2) + "\n";
}

void WriteScene(const Scene& scene, const std::filesystem::path& file) {
  internal::WriteTextFile(file, SceneToJsonText(scene));
}

}  // namespace ihm
