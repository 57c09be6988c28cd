#pragma once
// The paper's four Level III tasks (its Table III), as the benchmarks read them.
#include <filesystem>
#include <string>

#include "core/task.h"

namespace ihm::bench {

inline const char* const kLevel3Tasks[] = {
    "level3-009_gelatin_box-task2", "level3-003_cracker_box-task1", "level3-033_spatula-task2",
    "level3-010_potted_meat_can-task4"};

// Task `index` (0–3) of kLevel3Tasks, from the source tree's scenes/tasks/paper.
inline Task Level3Task(int index) {
  return ReadTask(std::filesystem::path(IHM_SOURCE_ROOT) / "scenes" / "tasks" / "paper" /
                  (std::string(kLevel3Tasks[index]) + ".json"));
}

}  // namespace ihm::bench
