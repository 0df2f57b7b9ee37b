#include "bestpick/core/content_hash.hpp"

#include <cstdint>
#include <cstdio>

namespace bestpick {

std::string ContentHashOfBytes(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;  // the FNV-1a offset basis and prime of 64 bits
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char text[40];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace bestpick
