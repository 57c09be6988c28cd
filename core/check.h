#pragma once
// IHM_DEMAND(condition): an always-on invariant check. On failure it prints the condition with
// file and line to stderr and aborts; unlike assert() it stays in release builds. Use it for
// programming errors only: bad input throws ihm::InputError instead.

namespace ihm::internal {
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line);
}  // namespace ihm::internal

#define IHM_DEMAND(condition)                                        \
  do {                                                               \
    if (!(condition)) {                                              \
      ::ihm::internal::DemandFailed(#condition, __FILE__, __LINE__); \
    }                                                                \
  } while (false)
