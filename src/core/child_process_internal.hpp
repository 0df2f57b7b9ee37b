#pragma once
// Third-party parsers that are not hardened (assimp's importers, OpenCV's FileStorage) run in a child process: if
// one crashes, hangs or runs out of memory on a damaged file, only the child dies and the caller turns that into an
// InputError. The child sends its answer back as bytes over a pipe; what the bytes mean is the caller's protocol.

#include <cstddef>
#include <functional>
#include <string>

namespace bestpick::internal {

/// A build may cap every child's time (the fuzz targets do: 5 s, below libFuzzer's 10 s time-out).
#ifdef BESTPICK_CHILD_SECONDS_CAP
inline constexpr unsigned kChildSecondsCap = BESTPICK_CHILD_SECONDS_CAP;
#else
inline constexpr unsigned kChildSecondsCap = 0;  // none
#endif

/// What a child may use. memory_bytes is an address-space limit, not applied in sanitizer builds (a sanitizer's
/// shadow memory exceeds any such limit); max_answer_bytes stops a child that sends more than any valid answer.
struct ChildLimits {
  unsigned seconds = 60;
  unsigned long memory_bytes = 4ul << 30;
  std::size_t max_answer_bytes = std::size_t{1} << 20;
};

/// The outcome seen from the parent: the child's answer, or why there is none.
struct ChildOutcome {
  bool answered = false;   ///< the child ran `work` to the end and sent all of its answer
  bool too_large = false;  ///< the answer went past max_answer_bytes (the child was killed)
  std::string answer;
  std::string failure;  ///< when not answered: "it crashed (Segmentation fault)", "it did not finish within 60 s", ...
};

/// Runs `work` in a forked child with the limits, its stderr sent to /dev/null and the parent's signal handlers
/// (a sanitizer's or a fuzzer's) reset to the defaults, and returns what it sent. An exception that escapes `work`
/// counts as a failure. The child leaves with _exit, running none of the parent's exit handlers.
/// \throws Error when the child cannot be started (no pipe or fork); `context` begins that message
ChildOutcome RunInChild(const std::function<std::string()>& work, const ChildLimits& limits,
                        const std::string& context);

}  // namespace bestpick::internal
