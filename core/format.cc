#include "core/format.h"

#include <cstdio>

namespace ihm {

std::string FormatNumber(double x, int significant) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", significant, x);
  return text;
}

}  // namespace ihm
