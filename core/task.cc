#include "core/task.h"

#include <cmath>
#include <cstdio>

#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/internal/text_file.h"

namespace ihm {
namespace {

using internal::Json;
using internal::JsonNode;

ContactRegion ReadContactRegion(const JsonNode& node) {
  if (!node.json().is_object() || node.json().size() != 1) {
    node.Fail(
        "expected exactly one of {\"mesh\": path}, {\"faces\": [...]}, {\"around_contacts\": "
        "{...}}");
  }
  ContactRegion region;
  if (const auto mesh = node.Find("mesh")) {
    region.kind = ContactRegion::Kind::kMesh;
    region.mesh = mesh->NonEmptyString();
  } else if (const auto faces = node.Find("faces")) {
    region.kind = ContactRegion::Kind::kFaces;
    for (const auto& f : faces->Elements()) {
      const int index = f.Int();
      if (index < 0) f.Fail("face index must be >= 0, got " + std::to_string(index));
      region.faces.push_back(index);
    }
    if (region.faces.empty()) faces->Fail("must list at least one face");
  } else if (const auto around = node.Find("around_contacts")) {
    region.kind = ContactRegion::Kind::kAroundContacts;
    around->ExpectKeys({"radius_m"});
    region.radius_m = around->At("radius_m").PositiveNumber();
  } else {
    node.Fail("unknown contact region kind " + node.json().begin().key() +
              " (expected mesh, faces or around_contacts)");
  }
  return region;
}

GraspSpec ReadGrasp(const JsonNode& node, int level, const char* end_name) {
  GraspSpec grasp;
  node.ExpectKeys({"hand_pose", "contacts", "contact_region"});
  if (const auto pose = node.Find("hand_pose")) grasp.X_OH = pose->PoseValue();
  if (const auto contacts = node.Find("contacts")) {
    for (const auto& c : contacts->Elements()) grasp.contacts_O.push_back(c.Vec3());
  }
  if (const auto region = node.Find("contact_region")) {
    grasp.contact_region = ReadContactRegion(*region);
    if (grasp.contact_region->kind == ContactRegion::Kind::kAroundContacts &&
        grasp.contacts_O.empty()) {
      region->Fail(
          "around_contacts needs the grasp's \"contacts\" list, which is missing or empty");
    }
  }
  // Level I and III target the hand pose, Level II and III the contact region (paper Sec. II-A).
  const bool needs_pose = level == 1 || level == 3;
  const bool needs_region = level == 2 || level == 3;
  if (needs_pose && !grasp.X_OH) {
    node.Fail(std::string("a Level ") + (level == 1 ? "I" : "III") + " task needs " + end_name +
              ".hand_pose");
  }
  if (needs_region && !grasp.contact_region) {
    node.Fail(std::string("a Level ") + (level == 2 ? "II" : "III") + " task needs " + end_name +
              ".contact_region");
  }
  return grasp;
}

Json ContactRegionToJson(const ContactRegion& region) {
  switch (region.kind) {
    case ContactRegion::Kind::kMesh:
      return {{"mesh", region.mesh.generic_string()}};
    case ContactRegion::Kind::kFaces:
      return {{"faces", region.faces}};
    case ContactRegion::Kind::kAroundContacts:
      return {{"around_contacts", {{"radius_m", region.radius_m}}}};
  }
  return {};
}

Json GraspToJson(const GraspSpec& grasp) {
  Json out = Json::object();
  if (grasp.X_OH) out["hand_pose"] = internal::PoseToJson(*grasp.X_OH);
  if (!grasp.contacts_O.empty()) {
    Json contacts = Json::array();
    for (const auto& c : grasp.contacts_O) contacts.push_back(internal::Vec3ToJson(c));
    out["contacts"] = contacts;
  }
  if (grasp.contact_region) out["contact_region"] = ContactRegionToJson(*grasp.contact_region);
  return out;
}

std::string PlanarResidualText(const PlanarResidual& r) {
  char text[96];
  std::snprintf(text, sizeof text, "%.2f mm along the closing axis, turn axis tilted %.2f deg",
                r.offset_m * 1000, r.tilt_rad * 180.0 / M_PI);
  return text;
}

TaskAdaptation ReadAdaptation(const JsonNode& node) {
  node.ExpectKeys({"from", "gripper", "T", "source_hand_pose", "distance_m", "rotation_deg"});
  TaskAdaptation a;
  a.from = node.At("from").NonEmptyString();
  a.gripper = node.At("gripper").NonEmptyString();
  a.T = node.At("T").PoseValue();
  a.X_OH_source = node.At("source_hand_pose").PoseValue();
  a.distance_m = node.At("distance_m").NonNegativeNumber();
  a.rotation_deg = node.At("rotation_deg").NonNegativeNumber();
  return a;
}

}  // namespace

PlanarResidual PlanarResidualOf(const Pose& X_OH_i, const Pose& X_OH_d) {
  const Pose T_H = X_OH_i.inverse() * X_OH_d;  // the change in the initial hand frame
  PlanarResidual r;
  r.offset_m = T_H.translation().z();
  r.tilt_rad = SwingAngle(T_H.rotation());  // the part of the turn that is not about z
  return r;
}

Task PlanarVersion(const Task& task, double max_offset_m, double max_tilt_rad) {
  const std::string file = task.file.string();
  if (!task.initial.X_OH)
    throw InputError(file, "initial.hand_pose", "a planar task needs the initial hand pose");
  Task out = task;
  out.planar = true;
  // primitives/<object>/<change> becomes planar/<object>/<change>.
  if (task.name.rfind("planar/", 0) != 0) {
    const std::string rest =
        task.name.rfind("primitives/", 0) == 0 ? task.name.substr(11) : task.name;
    out.name = "planar/" + rest;
  }
  if (!task.desired.X_OH) return out;
  const PlanarResidual r = PlanarResidualOf(*task.initial.X_OH, *task.desired.X_OH);
  if (std::abs(r.offset_m) > max_offset_m || r.tilt_rad > max_tilt_rad) {
    throw InputError(file, "desired.hand_pose",
                     "the change leaves the initial pad plane: " + PlanarResidualText(r));
  }
  const Pose X_OH_d =
      *task.initial.X_OH * InPlanePart(task.initial.X_OH->inverse() * *task.desired.X_OH);
  // The desired contacts ride with the hand onto the plane.
  const Pose moved = X_OH_d * task.desired.X_OH->inverse();
  for (auto& c : out.desired.contacts_O) c = moved * c;
  out.desired.X_OH = X_OH_d;
  char note[160];
  std::snprintf(note, sizeof note,
                "Planar version (ihmbench tasks planar): H_d projected onto the pad plane of H_i, "
                "removing %s.",
                PlanarResidualText(r).c_str());
  out.notes = task.notes.empty() ? note : task.notes + " " + note;
  return out;
}

std::filesystem::path Task::ResolvePath(const std::filesystem::path& relative) const {
  if (relative.is_absolute()) return relative;
  return (file.parent_path() / relative).lexically_normal();
}

Task ParseTask(const std::string& text, const std::filesystem::path& file) {
  const std::string name = file.string();
  const Json doc = internal::ParseJson(text, name);
  internal::CheckFormat(doc, "ihmbench.task", 1, name);
  const JsonNode root(doc, name);
  root.ExpectKeys({"format", "name", "level", "source", "notes", "object", "initial", "desired",
                   "planar", "adaptation"});

  Task task;
  task.file = file;
  task.name = root.At("name").NonEmptyString();
  const JsonNode level = root.At("level");
  task.level = level.Int();
  if (task.level < 1 || task.level > 3) {
    level.Fail("unknown level " + std::to_string(task.level) + " (expected 1, 2 or 3)");
  }
  if (const auto source = root.Find("source")) task.source = source->String();
  if (const auto notes = root.Find("notes")) task.notes = notes->String();

  const JsonNode object = root.At("object");
  object.ExpectKeys({"id", "mesh", "mass_kg", "friction", "X_MO"});
  task.object.id = object.At("id").NonEmptyString();
  task.object.mesh = object.At("mesh").NonEmptyString();
  task.object.mass_kg = object.At("mass_kg").PositiveNumber();
  task.object.friction = object.At("friction").NonNegativeNumber();
  if (const auto X_MO = object.Find("X_MO")) task.object.X_MO = X_MO->PoseValue();

  task.initial = ReadGrasp(root.At("initial"), task.level, "initial");
  task.desired = ReadGrasp(root.At("desired"), task.level, "desired");
  if (const auto planar = root.Find("planar")) {
    task.planar = planar->Bool();
    if (task.planar && !task.initial.X_OH)
      planar->Fail("a planar task needs initial.hand_pose: its pad plane is the task's plane");
    if (task.planar && task.desired.X_OH) {
      const PlanarResidual r = PlanarResidualOf(*task.initial.X_OH, *task.desired.X_OH);
      if (std::abs(r.offset_m) > kPlanarOffsetTolerance_m ||
          r.tilt_rad > kPlanarTiltTolerance_rad) {
        planar->Fail(
            "the change from the initial to the desired hand pose leaves the initial pad plane (" +
            PlanarResidualText(r) + "); `ihmbench tasks planar` derives a planar version");
      }
    }
  }
  if (const auto adaptation = root.Find("adaptation"))
    task.adaptation = ReadAdaptation(*adaptation);
  return task;
}

Task ReadTask(const std::filesystem::path& file) {
  return ParseTask(internal::ReadTextFile(file, "task"), file);
}

std::string TaskToJsonText(const Task& task) {
  Json doc = Json::object();
  doc["format"] = kTaskFormat;
  doc["name"] = task.name;
  doc["level"] = task.level;
  if (!task.source.empty()) doc["source"] = task.source;
  Json object = {{"id", task.object.id},
                 {"mesh", task.object.mesh.generic_string()},
                 {"mass_kg", task.object.mass_kg},
                 {"friction", task.object.friction}};
  object["X_MO"] = internal::PoseToJson(task.object.X_MO);
  doc["object"] = object;
  doc["initial"] = GraspToJson(task.initial);
  doc["desired"] = GraspToJson(task.desired);
  if (task.planar) doc["planar"] = true;
  if (!task.notes.empty()) doc["notes"] = task.notes;
  if (const auto& a = task.adaptation) {
    doc["adaptation"] = {{"from", a->from},
                         {"gripper", a->gripper},
                         {"T", internal::PoseToJson(a->T)},
                         {"source_hand_pose", internal::PoseToJson(a->X_OH_source)},
                         {"distance_m", a->distance_m},
                         {"rotation_deg", a->rotation_deg}};
  }
  return doc.dump(2) + "\n";
}

void WriteTask(const Task& task, const std::filesystem::path& file) {
  internal::WriteTextFile(file, TaskToJsonText(task));
}

}  // namespace ihm
