#include "bestpick/core/error.hpp"

namespace bestpick::internal {

void ThrowInputError(const char* condition, const char* function, const std::string& detail) {
  // The detail is written for the user; the condition is kept for whoever reads a bug report.
  throw InputError(std::string(function) + ": " + detail + " [failed: " + condition + "]");
}

void ThrowInternalError(const char* condition, const char* file, int line, const std::string& detail) {
  throw Error("internal error at " + std::string(file) + ":" + std::to_string(line) + ": " + detail +
              " [failed: " + condition + "]");
}

}  // namespace bestpick::internal
