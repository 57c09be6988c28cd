#include "strategies/internal/param_reader.h"

#include <cmath>

#include "core/input_error.h"

namespace ihm::strategies::internal {

ParamReader::ParamReader(const nlohmann::ordered_json& params, std::string where)
    : params_(params), where_(std::move(where)) {
  if (!params_.is_null() && !params_.is_object())
    throw InputError(where_, "params", "must be a JSON object, not " + params_.dump());
}

const nlohmann::ordered_json* ParamReader::Given(const char* key) {
  values_[key] = nullptr;  // known, whether given or not
  if (!params_.is_object()) return nullptr;
  const auto it = params_.find(key);
  return it == params_.end() ? nullptr : &*it;
}

double ParamReader::Positive(const char* key, double fallback) {
  const nlohmann::ordered_json* v = Given(key);
  if (v != nullptr &&
      !(v->is_number() && std::isfinite(v->get<double>()) && v->get<double>() > 0.0)) {
    throw InputError(where_, std::string("params.") + key,
                     "must be a positive number (" + v->dump() + ")");
  }
  const double value = v != nullptr ? v->get<double>() : fallback;
  values_[key] = value;
  return value;
}

double ParamReader::NonNegative(const char* key, double fallback) {
  const nlohmann::ordered_json* v = Given(key);
  if (v != nullptr &&
      !(v->is_number() && std::isfinite(v->get<double>()) && v->get<double>() >= 0.0)) {
    throw InputError(where_, std::string("params.") + key,
                     "must be a number, zero or more (" + v->dump() + ")");
  }
  const double value = v != nullptr ? v->get<double>() : fallback;
  values_[key] = value;
  return value;
}

std::optional<double> ParamReader::OptionalPositive(const char* key) {
  if (Given(key) == nullptr) return std::nullopt;
  return Positive(key, 0.0);
}

bool ParamReader::Bool(const char* key, bool fallback) {
  const nlohmann::ordered_json* v = Given(key);
  if (v != nullptr && !v->is_boolean())
    throw InputError(where_, std::string("params.") + key,
                     "must be true or false (" + v->dump() + ")");
  const bool value = v != nullptr ? v->get<bool>() : fallback;
  values_[key] = value;
  return value;
}

std::string ParamReader::Choice(const char* key, const std::string& fallback,
                                std::initializer_list<const char*> choices) {
  const nlohmann::ordered_json* v = Given(key);
  std::string value = fallback;
  if (v != nullptr) {
    bool known = false;
    std::string list;
    for (const char* choice : choices) {
      known = known || (v->is_string() && v->get<std::string>() == choice);
      list += (list.empty() ? "\"" : " or \"") + std::string(choice) + "\"";
    }
    if (!known)
      throw InputError(where_, std::string("params.") + key,
                       "must be " + list + ", not " + v->dump());
    value = v->get<std::string>();
  }
  values_[key] = value;
  return value;
}

std::optional<std::string> ParamReader::OptionalString(const char* key) {
  const nlohmann::ordered_json* v = Given(key);
  if (v == nullptr) return std::nullopt;
  if (!v->is_string())
    throw InputError(where_, std::string("params.") + key, "must be a string, not " + v->dump());
  values_[key] = *v;
  return v->get<std::string>();
}

void ParamReader::Finish() const {
  if (!params_.is_object()) return;
  for (const auto& item : params_.items()) {
    if (values_.contains(item.key())) continue;
    std::string known;
    for (const auto& v : values_.items()) known += (known.empty() ? "" : ", ") + v.key();
    throw InputError(
        where_, "params." + item.key(),
        "unknown parameter (" +
            (known.empty() ? std::string("this strategy takes none") : "expected " + known) + ")");
  }
}

}  // namespace ihm::strategies::internal
