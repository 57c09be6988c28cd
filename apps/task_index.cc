#include "apps/task_index.h"

#include "apps/paths.h"
#include "core/input_error.h"

namespace ihm::apps {

std::map<std::string, Task> LoadTaskIndex(const std::vector<std::string>& paths) {
  std::map<std::string, Task> tasks;
  for (const auto& file : ExpandJsonPaths(paths)) {
    Task task = ReadTask(file);
    const std::string name = task.name;
    const auto [it, inserted] = tasks.emplace(name, std::move(task));
    if (!inserted) {
      throw InputError(file.string(), "name",
                       "\"" + name + "\" is also the name of " + it->second.file.string());
    }
  }
  return tasks;
}

Task ReadTaskFileOrName(const std::string& file_or_name, const std::string& where) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(file_or_name, ec)) return ReadTask(file_or_name);
  return FindTask(LoadTaskIndex({(DataRoot() / "scenes" / "tasks").string()}), file_or_name, where);
}

const Task& FindTask(const std::map<std::string, Task>& tasks, const std::string& name,
                     const std::string& where) {
  const auto it = tasks.find(name);
  if (it == tasks.end()) {
    throw InputError(
        where, "task",
        "no task named \"" + name + "\" among " + std::to_string(tasks.size()) + " tasks");
  }
  return it->second;
}

}  // namespace ihm::apps
