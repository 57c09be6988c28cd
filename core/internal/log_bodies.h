#pragma once
// The "bodies" list of a log header, read by the log reader and by the recording importer alike.
#include <vector>

#include "core/internal/json_node.h"
#include "core/log.h"

namespace ihm::internal {

// Names unique and non-empty, roles known, hands indexed, shapes and fixed poses checked, exactly
// one object; a bad entry throws InputError naming its field.
std::vector<LogBody> ParseLogBodies(const JsonNode& list);

}  // namespace ihm::internal
