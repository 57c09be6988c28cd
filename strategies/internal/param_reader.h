#pragma once
// A strategy's "params", read declaratively: each read names a parameter, its default and its
// range; Finish() refuses any key no read named (a typo is not a parameter), and values() is
// every parameter with the value in force, which the strategy keeps for `ihmbench strategies`.
#include <initializer_list>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace ihm::strategies::internal {

class ParamReader {
 public:
  // Throws InputError naming `where` and "params" unless `params` is an object (or null: none).
  ParamReader(const nlohmann::ordered_json& params, std::string where);

  // params[key]; `fallback` when absent. Each throws InputError naming where and params.key for a
  // value of the wrong type or out of its range.
  double Positive(const char* key, double fallback);
  double NonNegative(const char* key, double fallback);
  // A positive number when given; nullopt (shown as null: "chosen by the strategy") otherwise.
  std::optional<double> OptionalPositive(const char* key);
  bool Bool(const char* key, bool fallback);
  std::string Choice(const char* key, const std::string& fallback,
                     std::initializer_list<const char*> choices);
  // A string when given; nullopt (null) otherwise.
  std::optional<std::string> OptionalString(const char* key);

  // Refuses the first key of params that no read named, listing the parameters there are.
  void Finish() const;
  const nlohmann::ordered_json& values() const { return values_; }

 private:
  const nlohmann::ordered_json* Given(
      const char* key);  // nullptr when absent; notes the key as known

  const nlohmann::ordered_json& params_;
  std::string where_;
  nlohmann::ordered_json values_ = nlohmann::ordered_json::object();
};

}  // namespace ihm::strategies::internal
