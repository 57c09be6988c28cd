#pragma once
// Test helpers: run a callable that must throw ihm::InputError and return its message.
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace ihm::testing {

template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  return "NO ERROR";
}

}  // namespace ihm::testing
