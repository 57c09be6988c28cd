#pragma once
// A shipped gripper preset by name, for tests.
#include "fixtures/gripper_model.h"

namespace ihm::testing {

inline fixtures::GripperModel GripperPreset(const char* preset) {
  GripperSpec spec;
  spec.preset = preset;
  return fixtures::GripperFromSpec(spec, "test", "grippers[0]");
}

}  // namespace ihm::testing
