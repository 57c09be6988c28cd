#include "rules/rule_set.h"

#include "core/input_error.h"
#include "core/internal/json_node.h"
#include "core/internal/text_file.h"

namespace ihm::rules {

using internal::Json;
using internal::JsonNode;

RuleConfig ReadRuleSet(const std::string& name_or_file) {
  RuleConfig config;
  if (name_or_file == config.name) return config;
  const Json doc =
      internal::ParseJson(internal::ReadTextFile(name_or_file, "rule set"), name_or_file);
  internal::CheckFormat(doc, "ihmbench.rules", 1, name_or_file);
  const JsonNode root(doc, name_or_file);
  root.ExpectKeys({"format", "name", "hold_s", "contact_force_n", "hold_position_tolerance_m",
                   "hold_orientation_tolerance_rad", "hold_duration_slack_s",
                   "max_speed_change_m_s", "max_angular_speed_change_rad_s", "min_jump_m",
                   "min_jump_rad", "regrasp_min_s", "squeeze_normal_cos", "geometry_touch_m",
                   "geometry_apart_m", "geometry_overlap_m", "geometry_penetration_m"});
  config.name = root.At("name").NonEmptyString();
  if (config.name == RuleConfig{}.name)
    root.At("name").Fail("\"paper-2020\" is the built-in rule set; a file names its own");
  const auto positive = [&](const char* key, double* value) {
    if (const auto node = root.Find(key)) *value = node->PositiveNumber();
  };
  const auto non_negative = [&](const char* key, double* value) {
    if (const auto node = root.Find(key)) *value = node->NonNegativeNumber();
  };
  positive("hold_s", &config.hold_s);
  non_negative("contact_force_n", &config.contact_force_n);
  positive("hold_position_tolerance_m", &config.hold_position_tolerance_m);
  positive("hold_orientation_tolerance_rad", &config.hold_orientation_tolerance_rad);
  non_negative("hold_duration_slack_s", &config.hold_duration_slack_s);
  positive("max_speed_change_m_s", &config.max_speed_change_m_s);
  positive("max_angular_speed_change_rad_s", &config.max_angular_speed_change_rad_s);
  positive("min_jump_m", &config.min_jump_m);
  positive("min_jump_rad", &config.min_jump_rad);
  non_negative("regrasp_min_s", &config.regrasp_min_s);
  positive("geometry_touch_m", &config.geometry_touch_m);
  positive("geometry_apart_m", &config.geometry_apart_m);
  positive("geometry_overlap_m", &config.geometry_overlap_m);
  positive("geometry_penetration_m", &config.geometry_penetration_m);
  if (const auto node = root.Find("squeeze_normal_cos")) {
    config.squeeze_normal_cos = node->Number();
    if (config.squeeze_normal_cos < -1.0 || config.squeeze_normal_cos > 1.0)
      node->Fail("must lie in [-1, 1] (a cosine)");
  }
  return config;
}

}  // namespace ihm::rules
