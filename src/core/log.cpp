#include "bestpick/core/log.hpp"

#include <atomic>
#include <iostream>
#include <mutex>

namespace bestpick {
namespace {

const char* LevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kError: return "error";
  }
  return "log";
}

std::mutex& HandlerMutex() {
  static std::mutex mutex;
  return mutex;
}

LogHandler& Handler() {
  static LogHandler handler;
  return handler;
}

std::atomic<int>& Threshold() {
  static std::atomic<int> threshold{static_cast<int>(LogLevel::kWarning)};
  return threshold;
}

}  // namespace

void SetLogHandler(LogHandler handler) {
  std::lock_guard<std::mutex> lock(HandlerMutex());
  Handler() = std::move(handler);
}

void SetLogThreshold(LogLevel level) { Threshold() = static_cast<int>(level); }

LogLevel GetLogThreshold() { return static_cast<LogLevel>(Threshold().load()); }

void Log(LogLevel level, const std::string& message) {
  if (static_cast<int>(level) < Threshold()) return;
  std::lock_guard<std::mutex> lock(HandlerMutex());
  if (Handler()) {
    Handler()(level, message);
  } else {
    std::cerr << "bestpick: " << LevelName(level) << ": " << message << std::endl;
  }
}

}  // namespace bestpick
