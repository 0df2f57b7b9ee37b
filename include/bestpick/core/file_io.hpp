#pragma once
/// \file
/// Whole-file reads and atomic writes: an output file is either complete or absent (docs/bad-input.md).

#include <string>

namespace bestpick {

/// The bytes of a file. \throws InputError naming the path when it is missing, a directory or unreadable.
std::string ReadFile(const std::string& path);

/// Writes `bytes` to a temporary file beside `path` and renames it into place.
/// \throws InputError naming `path` (never the temporary name) and the system's reason, e.g. "picks.json: write
///   failed: No space left on device", when it cannot be written; the temporary file is removed
void WriteFileAtomic(const std::string& path, const std::string& bytes);

/// A fresh temporary path beside `path` (same folder, same extension), for writers that need a file name.
std::string TemporaryPathBeside(const std::string& path);

/// Renames `temporary` to `path` (atomic on one file system); removes `temporary` and throws InputError on failure.
void CommitTemporaryFile(const std::string& temporary, const std::string& path);

}  // namespace bestpick
