// libFuzzer target for the readers of the files people write and of trial records: any text
// either parses or is rejected with InputError, and what parses writes back and parses again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/input_error.h"
#include "core/scene.h"
#include "core/task.h"
#include "core/trial.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ihm::Task task = ihm::ParseTask(text, "fuzz/task.json");
    ihm::ParseTask(ihm::TaskToJsonText(task), "fuzz/task.json");
  } catch (const ihm::InputError&) {
  }
  try {
    const ihm::Scene scene = ihm::ParseScene(text, "fuzz/scene.json");
    ihm::ParseScene(ihm::SceneToJsonText(scene), "fuzz/scene.json");
  } catch (const ihm::InputError&) {
  }
  try {
    const ihm::TrialRecord trial = ihm::ParseTrialLine(text, "fuzz.jsonl:1");
    ihm::ParseTrialLine(ihm::TrialToJsonLine(trial), "fuzz.jsonl:1");
  } catch (const ihm::InputError&) {
  }
  return 0;
}
