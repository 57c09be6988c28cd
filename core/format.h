#pragma once
// Numbers in the sentences a user reads (reasons, causes, verdicts): a few significant digits, no
// trailing zeros — "90", "50.99", "0.0341" — never std::to_string's "90.000000".
#include <string>

namespace ihm {

// x with at most `significant` significant digits (as printf's %g: exponent form only below
// 1e-4 or from 10^significant on).
std::string FormatNumber(double x, int significant = 4);

}  // namespace ihm
