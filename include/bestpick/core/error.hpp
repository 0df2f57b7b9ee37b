#pragma once
/// \file
/// The error types of bestpick (docs/bad-input.md) and the argument-check macros.

#include <stdexcept>
#include <string>

namespace bestpick {

/// Base of every error bestpick throws. A plain `Error` is an internal failure (a bug): the CLI exits with 1.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a file, field or argument that is not what was expected. The message names it and says what was
/// expected. The Python bindings raise it as `bestpick.InputError` (a `ValueError`); the CLI exits with 2.
class InputError : public Error {
 public:
  using Error::Error;
};

namespace internal {
[[noreturn]] void ThrowInputError(const char* condition, const char* function, const std::string& detail);
[[noreturn]] void ThrowInternalError(const char* condition, const char* file, int line, const std::string& detail);
}  // namespace internal

}  // namespace bestpick

/// Throws InputError with `detail` (what was expected and what was given) unless `cond` holds.
#define BESTPICK_CHECK_ARG(cond, detail)                                           \
  do {                                                                             \
    if (!(cond)) ::bestpick::internal::ThrowInputError(#cond, __func__, (detail)); \
  } while (0)

/// Always-on internal invariant: throws Error (a bug, not bad input) unless `cond` holds.
#define BESTPICK_DEMAND(cond, detail)                                                           \
  do {                                                                                          \
    if (!(cond)) ::bestpick::internal::ThrowInternalError(#cond, __FILE__, __LINE__, (detail)); \
  } while (0)
