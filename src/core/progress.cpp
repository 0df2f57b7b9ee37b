#include "bestpick/core/progress.hpp"

#include <mutex>

#include "bestpick/core/log.hpp"

namespace bestpick {
namespace {

std::mutex& HandlerMutex() {
  static std::mutex mutex;
  return mutex;
}

ProgressHandler& Handler() {
  static ProgressHandler handler;
  return handler;
}

constexpr auto kReportInterval = std::chrono::milliseconds(50);

}  // namespace

void SetProgressHandler(ProgressHandler handler) {
  std::lock_guard<std::mutex> lock(HandlerMutex());
  Handler() = std::move(handler);
}

ProgressReporter::ProgressReporter(std::string stage, std::int64_t total)
    : stage_(std::move(stage)),
      total_(total < 0 ? 0 : total),
      owner_(std::this_thread::get_id()),
      last_report_(std::chrono::steady_clock::now()),
      uncaught_at_start_(std::uncaught_exceptions()) {
  Report(0);
}

ProgressReporter::~ProgressReporter() {
  if (std::uncaught_exceptions() > uncaught_at_start_) return;  // cut short: the step is not done
  Finish();
}

void ProgressReporter::Advance(std::int64_t amount) {
  const std::int64_t now_done = done_.fetch_add(amount, std::memory_order_relaxed) + amount;
  if (std::this_thread::get_id() != owner_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_report_ < kReportInterval) return;
  last_report_ = now;
  Report(now_done < total_ ? now_done : total_);
}

void ProgressReporter::Finish() {
  if (finished_ || std::this_thread::get_id() != owner_) return;
  finished_ = true;
  Report(total_);
}

void ProgressReporter::Report(std::int64_t done) {
  std::lock_guard<std::mutex> lock(HandlerMutex());
  if (!Handler()) return;
  // A failing handler (a closed terminal, an interrupted Python callback) must not abort the computation.
  try {
    Handler()(stage_, done, total_);
  } catch (const std::exception& e) {
    Handler() = nullptr;
    LogWarning(std::string("progress handler failed and was removed: ") + e.what());
  }
}

}  // namespace bestpick
