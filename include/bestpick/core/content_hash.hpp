#pragma once
/// \file
/// The short content hash grasp sets record to tie themselves to a part and a gripper: "fnv1a64:" and 16 hex digits
/// of the 64-bit FNV-1a hash of some bytes. Not cryptographic: it catches the wrong file, not a forged one.

#include <string>

namespace bestpick {

std::string ContentHashOfBytes(const std::string& bytes);

}  // namespace bestpick
