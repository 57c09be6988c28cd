#pragma once
// What the rules see of one step (who touches the object, on what evidence), and the intervals
// they merge steps into: shared by the checker and its geometric cross-check.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/log.h"
#include "core/pose.h"

namespace ihm::rules::internal {

// One step as the rules see it: who touches the object, on what evidence, and the poses.
struct StepState {
  double t_s = 0.0;
  Phase phase = Phase::kSetup;
  std::optional<Pose> X_WO;
  std::map<int, Pose> X_WH;  // per hand: its first declared body with a pose
  std::map<int, std::vector<LogContact>> hand_contacts;  // normals oriented into the object
  std::set<std::string> supports;                        // fixtures and ground touching the object
  std::vector<LogContact> support_contacts;              // theirs, normals into the object
  std::map<std::string, int> touch_evidence;  // each body counted as touching: Evidence bits
  int apart_evidence = 0;  // what says the bodies not counted do not touch: Evidence bits
  bool external = false;   // an external force or intervention entry
};

// Counts `contact` (a = the object, normal into it) as a touch by `body` on `evidence`.
void CountTouch(const LogBody& body, const LogContact& contact, int evidence, StepState* s);

// Merges consecutive steps that share a condition into intervals.
class Intervals {
 public:
  // Call once per step in order; `active` says whether the condition holds at this step, and
  // `evidence` (Evidence bits) what says so.
  void Step(double t_s, bool active, const std::set<std::string>& bodies = {}, int evidence = 0) {
    if (active) {
      if (!open_) {
        open_ = true;
        start_ = t_s;
        bodies_.clear();
        evidence_ = 0;
      }
      end_ = t_s;
      bodies_.insert(bodies.begin(), bodies.end());
      evidence_ |= evidence;
    } else {
      Close();
    }
  }
  void Close() {
    if (open_) done_.push_back({start_, end_, {bodies_.begin(), bodies_.end()}, evidence_});
    open_ = false;
  }
  struct Span {
    double start, end;
    std::vector<std::string> bodies;
    int evidence;
  };
  const std::vector<Span>& spans() {
    Close();
    return done_;
  }

 private:
  bool open_ = false;
  double start_ = 0.0, end_ = 0.0;
  std::set<std::string> bodies_;
  int evidence_ = 0;
  std::vector<Span> done_;
};

}  // namespace ihm::rules::internal
