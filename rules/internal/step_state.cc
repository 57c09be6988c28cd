#include "rules/internal/step_state.h"

namespace ihm::rules::internal {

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
