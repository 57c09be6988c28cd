#pragma once
// Strict reading of the files a person writes (scenes, tasks, suites, strategy parameters): a key
// the reader does not know is a typo until proven otherwise, so it is refused, never ignored.
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace ihm {

// Throws InputError(file, "<path>.<key>", "unknown field (expected a, b or c)") for the first key
// of `object` not in `known`; does nothing when `object` is not a JSON object.
void RejectUnknownKeys(const nlohmann::ordered_json& object,
                       std::initializer_list<std::string_view> known, const std::string& file,
                       const std::string& path);

}  // namespace ihm
