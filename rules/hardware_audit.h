#pragma once
// The hardware audit: what a log's motions asked of the robots, measured from its poses and pad
// widths alone, against the limits its header says were in force ("hardware", docs/hardware.md).
// It trusts no "limited" entry of the log: a simulated trial and a real robot's recording are
// audited alike, and a log without the figures is said to be unaudited, not passed.
#include <optional>
#include <string>
#include <vector>

#include "core/log.h"

namespace ihm::rules {

// The largest of each quantity a hand showed, at the log's rate (first and second differences of
// the palm pose H and the pads' distance).
struct HandPeaks {
  int hand = 0;
  double speed_m_s = 0.0, accel_m_s2 = 0.0, angular_speed_rad_s = 0.0, finger_speed_m_s = 0.0;
  std::optional<double> from_base_m;  // the farthest the hand frame got from its arm's base
};

// A quantity over its limit by more than the audit's tolerance.
struct HardwareExcess {
  int hand = 0;
  std::string limit;  // "speed", "accel", "angular_speed", "finger_speed", "reach"
  double measured = 0.0, allowed = 0.0;
  double t_s = 0.0;  // where it was largest
};

struct HardwareAudit {
  std::optional<std::string> unaudited;  // why the log could not be audited (no figures in force)
  bool ideal = false;                    // the header says "limits": "none": nothing to hold it to
  std::vector<HandPeaks> hands;
  std::vector<HardwareExcess> excesses;
};

// How far over its limit a measured quantity may be and still count as within it: the wrist's
// controller trails its limited target a little, contacts jolt the palm, and a released or caught
// object jolts its acceleration most (a 0.37 kg can let go in a Franka's throw: 22 % over 30 ms).
struct AuditTolerance {
  double speed = 0.05, accel = 0.25, angular_speed = 0.1, finger_speed = 0.05, reach = 0.02;
};

// Audits a log in memory from the initial hold on (not the setup, where a person places the
// object): speeds and pad rates over one logged interval (the pads' the way the drive moves
// them: closing while the grip is on, opening while it is off), accelerations over three (30 ms
// at 100 Hz).
HardwareAudit AuditHardware(const LogHeader& header, const std::vector<LogStep>& steps,
                            const AuditTolerance& tolerance = {});

}  // namespace ihm::rules
