#pragma once
// Rule sets: the protocol's parameters the checker judges a log by (rules/rule_config.h). The
// default, "paper-2020", is the paper's (5 s holds; the thresholds as defaulted). Another is an
// ihmbench.rules/1 file (docs/rules.md): a "name" and any thresholds it changes, e.g. a lab's
// {"format": "ihmbench.rules/1", "name": "lab-3s", "hold_s": 3}.
#include <string>

#include "rules/rule_config.h"

namespace ihm::rules {

// "paper-2020", or a rule-set file. Throws InputError naming the file, field and value.
RuleConfig ReadRuleSet(const std::string& name_or_file);

}  // namespace ihm::rules
