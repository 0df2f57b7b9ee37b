#pragma once
// The contract every fuzz target checks (docs/bad-input.md, "Fuzzing"), shared by the loaders' targets and the
// whole-pipeline target: the code under test returns, or throws InputError with a non-empty message of one line.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace bestpick::fuzz {

/// Prints what broke the contract and aborts, which libFuzzer reports as a crash and saves the input.
[[noreturn]] void Violation(const std::string& target, const std::string& what);

/// Saves the input as this process's scratch file `input<extension>` and returns its path. The folder is
/// $BESTPICK_FUZZ_SCRATCH (or /dev/shm, else the temp folder) / bestpick-fuzz-<pid>, removed at exit.
std::string SaveScratchInput(const std::string& target, const std::string& extension, const std::uint8_t* data,
                             std::size_t size);

/// Runs `work` under the contract: an InputError must have a message of one line; any other exception is a
/// violation. BESTPICK_FUZZ_VERBOSE=1 prints each input's outcome.
void CheckContract(const std::string& target, const std::function<void()>& work);

/// Silences the library's log (thousands of inputs would drown the fuzzer's own output) and makes the scratch
/// folder.
void InitializeContract();

}  // namespace bestpick::fuzz
