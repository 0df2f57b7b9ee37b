#pragma once
/// \file
/// Progress reports of long steps (grasp generation, rendering, ...). The core counts work done; one global
/// handler (the CLI's progress bar) is told about it, from the thread that started the step only.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <future>
#include <string>
#include <thread>
#include <utility>

#include "bestpick/core/parallel.hpp"

namespace bestpick {

/// Called with the step's name, the work done so far and the total (same unit). The last call of a step that
/// ends has done == total; a step cut short by an exception just stops reporting (it is not done). Never called
/// concurrently.
using ProgressHandler = std::function<void(const std::string& stage, std::int64_t done, std::int64_t total)>;

/// Replaces the handler; an empty one (the default) turns reports off.
void SetProgressHandler(ProgressHandler handler);

/// Counts the work of one step. Advance() may be called from any thread (an atomic add); the handler is called
/// only on the thread that made the reporter, at most every 50 ms, and once at the end (Finish, or destruction
/// other than by an exception's unwinding).
class ProgressReporter {
 public:
  ProgressReporter(std::string stage, std::int64_t total);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  void Advance(std::int64_t amount = 1);
  /// Reports done == total now (idempotent).
  void Finish();

  std::int64_t done() const { return done_.load(std::memory_order_relaxed); }
  std::int64_t total() const { return total_; }

 private:
  void Report(std::int64_t done);

  std::string stage_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  std::thread::id owner_;
  std::chrono::steady_clock::time_point last_report_;
  int uncaught_at_start_;  // std::uncaught_exceptions() when made: more at destruction means unwinding
  bool finished_ = false;
};

/// Runs `step` on a thread of its own while the calling thread keeps `progress` reporting every 50 ms without
/// advancing it, so that a progress bar's clock runs: for a long call into a library that reports nothing (CGAL's
/// self-intersection test, FCL's tree). `step` must report no progress itself (its reporter would belong to the
/// other thread). Returns what `step` returns and throws what it throws.
/// The step's parallel loops use the caller's number of threads (SetNumThreads() is per thread).
template <typename Step>
auto RunWhileReporting(ProgressReporter& progress, Step&& step) -> decltype(step()) {
  auto result = std::async(std::launch::async, [&step, threads = GetNumThreads()] {
    SetNumThreads(threads);
    return step();
  });
  while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) progress.Advance(0);
  return result.get();
}

}  // namespace bestpick
