#pragma once
// Private helpers shared by the two contact models (the line Ψ_g and the finger pads).

#include <vector>

#include "bestpick/grasp/cross_section.hpp"

namespace bestpick::grasp::internal {

/// Appends `c` unless a contact on the same side at the same point (within 1e-9 m) with the same normal is there.
void AddUniqueContact(std::vector<Contact>& contacts, const Contact& c);

}  // namespace bestpick::grasp::internal
