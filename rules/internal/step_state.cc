#include "rules/internal/step_state.h"

#include <sstream>

namespace ihm::rules::internal {

std::string Fmt(double x, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

// Counts `contact` (a = the object, normal into it) as a touch by `body` on `evidence`.
void CountTouch(const LogBody& body, const LogContact& contact, int evidence, StepState* s) {
  s->touch_evidence[body.name] |= evidence;
  if (body.role == BodyRole::kHand) {
    s->hand_contacts[body.hand].push_back(contact);
  } else {
    s->supports.insert(body.name);
    s->support_contacts.push_back(contact);
  }
}

}  // namespace ihm::rules::internal
