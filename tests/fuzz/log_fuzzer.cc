// libFuzzer target for the log reader and the rule checker, its geometric cross-check included:
// any input either checks or is rejected with InputError; nothing else may escape, crash or hang.
// An input that starts like a gzip stream is read as a kept sweep log (logs/<id>.jsonl.gz), through
// the decompressor and its size limit.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "core/log.h"
#include "rules/rule_checker.h"

namespace {

std::unique_ptr<ihm::LogReader> OpenLog(const std::string& bytes) {
  if (bytes.size() < 2 || static_cast<unsigned char>(bytes[0]) != 0x1f ||
      static_cast<unsigned char>(bytes[1]) != 0x8b) {
    return std::make_unique<ihm::LogReader>(std::make_unique<std::istringstream>(bytes),
                                            "fuzz.jsonl");
  }
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("ihm_log_fuzz_" + std::to_string(::getpid()) + ".jsonl.gz");
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  return std::make_unique<ihm::LogReader>(file);
}

// The geometric cross-check on the input's own boxes and cylinders; a log naming a mesh is
// checked without it, as a fuzzed path would make the fuzzer read whatever file it names.
std::unique_ptr<ihm::rules::LogGeometry> PrimitiveGeometry(const ihm::LogHeader& header) {
  for (const auto& body : header.bodies) {
    for (const auto& part : body.shape) {
      if (part.kind == ihm::ShapePart::Kind::kMesh) return nullptr;
    }
  }
  std::string why;
  return ihm::rules::LoadLogGeometry(header, "fuzz.jsonl", &why);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::unique_ptr<ihm::LogReader> reader =
        OpenLog(std::string(reinterpret_cast<const char*>(data), size));
    std::vector<ihm::LogStep> steps;
    ihm::LogStep step;
    while (reader->Next(&step)) steps.push_back(step);
    const auto geometry = PrimitiveGeometry(reader->header());
    const ihm::rules::Verdict verdict =
        ihm::rules::CheckSteps(reader->header(), steps, {}, geometry.get());
    (void)verdict.outcome();
  } catch (const ihm::InputError&) {
    // Bad input is expected; anything else is a bug and reaches libFuzzer.
  }
  return 0;
}
