#pragma once
/// \file
/// A gripper's content hash ("fnv1a64:…", core/content_hash.hpp): the hash a grasp set records for its gripper
/// (quality::ContentHash forwards here). It is taken over the gripper's parameters, written in one fixed canonical
/// text (that of version 1 of the gripper file), so a later change of the file format changes no grasp set's hash.

#include <string>

#include "bestpick/gripper/gripper.hpp"

namespace bestpick::gripper {

std::string ComputeContentHash(const Gripper& gripper);

}  // namespace bestpick::gripper
