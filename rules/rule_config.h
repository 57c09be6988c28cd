#pragma once
// Thresholds of the rule checker (DESIGN.md §2, the paper's Sec. II-E), one struct with its
// defaults: the rule set "paper-2020". Each is a parameter because real recordings and
// simulators differ in noise; another rule set is an explicit file (rules/rule_set.h), named in
// every verdict. The protocol's parameters come from the rule set, never from the log.
#include <string>

namespace ihm::rules {

struct RuleConfig {
  std::string name = "paper-2020";
  // R-hold: the initial and final holds last this long (s): the paper's Sec. II-E. A log's own
  // hold_s does not shorten them.
  double hold_s = 5.0;
  // A contact counts when its normal force exceeds this (N): below it a logged pair is a graze
  // or solver noise.
  double contact_force_n = 0.01;
  // R-hold: over each 5 s hold the hand pose relative to the object may drift this much from its
  // pose at the hold's start (m, rad). 2 mm and 2° are above a good tracker's noise and far below
  // a slipping grasp.
  double hold_position_tolerance_m = 0.002;
  double hold_orientation_tolerance_rad = 0.0349;
  // A hold may be this much shorter than hold_s (s), for a recording's rounding.
  double hold_duration_slack_s = 0.002;
  // R-intervene: between two recorded steps the object moves as its last velocity predicts, up
  // to what a contact or gravity can change: a velocity change of at most this much (m/s, rad/s).
  // A step that misses the prediction by more (and by more than the minimum jump) is a teleport
  // no modelled contact explains. Free fall and tosses stay far inside.
  double max_speed_change_m_s = 4.0;
  double max_angular_speed_change_rad_s = 100.0;
  double min_jump_m = 0.005;
  double min_jump_rad = 0.1;
  // R-regrasp: a stretch resting on a support with no hand holding the object counts from this
  // long (s). A wedged object springing free between the pads leaves one pad for 20 ms in the
  // strategy suite; no gripper opens and closes again round an object that fast.
  double regrasp_min_s = 0.05;
  // R-second-hand: two bodies of one hand whose contact normals on the object point against
  // each other (cos below this) squeeze it, i.e. hold it.
  double squeeze_normal_cos = -0.5;
  // The geometric cross-check, where the header gives the bodies' shapes (docs/rules.md). The
  // strategy suite's logged contacts lie within 1.1 mm of touching on the scanned meshes, and
  // bodies the engine saw apart overlap them by at most 0.5 mm (the collision hulls are not the
  // scans): every tolerance below keeps a margin of four or more over those figures.
  // Bodies this close touch, in a log that records no contacts; two bodies of one hand this
  // close on opposite sides pinch the object, in any log (m).
  double geometry_touch_m = 0.001;
  // A logged contact between bodies farther apart than this contradicts the log's poses (m).
  double geometry_apart_m = 0.005;
  // An overlap deeper than this where the log lists no contact is a touch it left out (m).
  double geometry_overlap_m = 0.002;
  // Solids overlapping deeper than this contradict the log: rigid bodies cannot (m).
  double geometry_penetration_m = 0.005;
};

}  // namespace ihm::rules
