#pragma once
/// \file
/// Logging: the C++ core reports warnings (a repaired mesh, an open mesh's area centroid) through one handler that
/// the application (the CLI, the Python bindings) may replace.

#include <functional>
#include <string>

namespace bestpick {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

/// Receives every message at or above the threshold. It may be called from any thread, one call at a time.
using LogHandler = std::function<void(LogLevel level, const std::string& message)>;

/// Replaces the handler; an empty handler restores the default (warnings and errors to stderr).
void SetLogHandler(LogHandler handler);

/// Messages below `level` are dropped before reaching the handler (default: kWarning).
void SetLogThreshold(LogLevel level);
LogLevel GetLogThreshold();

/// Sends one message to the handler (thread-safe).
void Log(LogLevel level, const std::string& message);

inline void LogWarning(const std::string& message) { Log(LogLevel::kWarning, message); }
inline void LogInfo(const std::string& message) { Log(LogLevel::kInfo, message); }

}  // namespace bestpick
