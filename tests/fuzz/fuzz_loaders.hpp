#pragma once
// The fuzz targets' shared part: every loader as a user calls it, and the contract each target checks.

#include <cstddef>
#include <cstdint>
#include <string>

namespace bestpick::fuzz {

/// Saves the input as this process's scratch file `input<extension>` and runs the named target's loader on it
/// (targets.txt lists the names). The contract of docs/bad-input.md ("Fuzzing"): the loader returns, or throws
/// InputError with a non-empty message of one line. Anything else (another exception, a multi-line message, a
/// returned mesh with an index out of range) prints what happened and aborts, which libFuzzer reports as a crash
/// and saves the input.
void CheckLoader(const std::string& target, const std::string& extension, const std::uint8_t* data, std::size_t size);

/// Silences the library's log and OpenCV's, and checks that `target` names a loader (aborts otherwise).
void Initialize(const std::string& target);

}  // namespace bestpick::fuzz
