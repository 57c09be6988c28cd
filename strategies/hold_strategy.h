#pragma once
#include "strategies/strategy.h"

namespace ihm::strategies {

// Does nothing: the execution phase is empty and the final hold follows the initial one. For
// testing the world, the procedure and the rules.
class HoldStrategy final : public Strategy {
 public:
  std::string name() const override { return "hold"; }
  bool Act(const Observation&, CommandSink&) override { return false; }
};

}  // namespace ihm::strategies
