#pragma once
// What kind of change a task asks of the hand, for the strategies × task kinds table of a report:
// read from the task's relative change T = H_i⁻¹ · H_d (the desired hand pose in the initial
// hand's frame), so hand-written tasks are classified like the shipped ones.
#include <string>

#include "core/task.h"

namespace ihm::scoring {

struct TaskKind {
  std::string label;  // "pivot 30°", "slide", "flip 180°", "regrasp", "paper Level III"
  int order = 0;  // for sorting the columns: paper tasks, pivots by angle, slides, flips, the rest
};

// "paper Level <k>" for the paper's tasks (named paper/...); "to a region" for any other Level II
// task (its hand pose at the goal is free); else, from T:
// - a turn of θ about the grasp axis (within 5°, the grasp moving under 5 mm): "pivot <θ>°";
// - a translation of at least 2 mm with under 2° of turn: "slide";
// - a turn of 45° or more about another axis: "flip <θ>°"; anything else, or no hand poses:
// "regrasp". θ is rounded to whole degrees.
TaskKind KindOf(const Task& task);

}  // namespace ihm::scoring
