#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/task.h"

namespace ihm::apps {

// Every task under the given files or folders, by name. Two files with one name are an error.
std::map<std::string, Task> LoadTaskIndex(const std::vector<std::string>& paths);

// A task file, or the name of a task under the shipped scenes/tasks (a `--task` argument).
Task ReadTaskFileOrName(const std::string& file_or_name, const std::string& where);
// The task a trial names; throws InputError naming `where` (file:line) when there is none.
const Task& FindTask(const std::map<std::string, Task>& tasks, const std::string& name,
                     const std::string& where);

}  // namespace ihm::apps
