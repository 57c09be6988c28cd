// libFuzzer target for the log reader and the rule checker: any input either checks or is
// rejected with InputError; nothing else may escape, crash or hang.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "core/input_error.h"
#include "core/log.h"
#include "rules/rule_checker.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = std::make_unique<std::istringstream>(std::string(reinterpret_cast<const char*>(data), size));
  try {
    ihm::LogReader reader(std::move(in), "fuzz.jsonl");
    const ihm::rules::Verdict verdict = ihm::rules::CheckReader(reader);
    (void)verdict.outcome();
  } catch (const ihm::InputError&) {
    // Bad input is expected; anything else is a bug and reaches libFuzzer.
  }
  return 0;
}
