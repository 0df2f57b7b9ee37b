#include "bestpick/core/error.hpp"

namespace bestpick::internal {

void ThrowInputError(const char* /*condition*/, const char* /*function*/, const std::string& detail) {
  // The detail is written for the user, who never sees the code's names (a C++ function or condition means
  // nothing on the command line); the caller adds the file or field it came from.
  throw InputError(detail);
}

void ThrowInternalError(const char* condition, const char* file, int line, const std::string& detail) {
  throw Error("internal error at " + std::string(file) + ":" + std::to_string(line) + ": " + detail +
              " [failed: " + condition + "]");
}

}  // namespace bestpick::internal
