#include "core/check.h"

#include <cstdio>
#include <cstdlib>

namespace ihm::internal {

void DemandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "ihmbench: internal check failed: %s at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace ihm::internal
