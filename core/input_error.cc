#include "core/input_error.h"

namespace ihm {
namespace {

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

std::string Compose(const std::string& file, const std::string& field, const std::string& problem) {
  std::string message = file.empty() ? std::string("<input>") : file;
  message += ": ";
  if (!field.empty()) message += "field '" + field + "': ";
  message += problem;
  return OneLine(message);
}

}  // namespace

InputError::InputError(const std::string& file, const std::string& field,
                       const std::string& problem)
    : std::runtime_error(Compose(file, field, problem)), file_(file), field_(field) {}

}  // namespace ihm
