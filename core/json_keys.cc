#include "core/json_keys.h"

#include <algorithm>

#include "core/input_error.h"

namespace ihm {

void RejectUnknownKeys(const nlohmann::ordered_json& object,
                       std::initializer_list<std::string_view> known, const std::string& file,
                       const std::string& path) {
  if (!object.is_object()) return;
  for (const auto& item : object.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string expected;
    std::size_t i = 0;
    for (const std::string_view key : known) {
      expected += (i == 0 ? "" : i + 1 == known.size() ? " or " : ", ") + std::string(key);
      ++i;
    }
    const std::string field = path.empty() ? item.key() : path + "." + item.key();
    throw InputError(file, field,
                     known.size() == 0 ? "unknown field (none is taken here)"
                                       : "unknown field (expected " + expected + ")");
  }
}

}  // namespace ihm
