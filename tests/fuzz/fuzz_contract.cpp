#include "fuzz_contract.hpp"

#include <cxxabi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <typeinfo>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"

namespace bestpick::fuzz {
namespace {

namespace fs = std::filesystem;

// In memory, since every input is written once; per process, since two targets run at a time.
const fs::path& ScratchFolder() {
  static const fs::path folder = [] {
    const char* base = std::getenv("BESTPICK_FUZZ_SCRATCH");
    fs::path root = base != nullptr ? fs::path(base) : fs::path("/dev/shm");
    std::error_code ec;
    if (!fs::is_directory(root, ec)) root = fs::temp_directory_path();
    fs::path dir = root / ("bestpick-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
  }();
  return folder;
}

void RemoveScratchFolder() {
  std::error_code ec;
  fs::remove_all(ScratchFolder(), ec);
}

bool Verbose() {
  static const bool verbose = std::getenv("BESTPICK_FUZZ_VERBOSE") != nullptr;
  return verbose;
}

std::string Demangled(const char* name) {
  int status = 0;
  char* text = abi::__cxa_demangle(name, nullptr, nullptr, &status);
  std::string out = status == 0 && text != nullptr ? text : name;
  std::free(text);
  return out;
}

}  // namespace

void Violation(const std::string& target, const std::string& what) {
  std::fprintf(stderr, "\n==bestpick-fuzz== %s: contract violated: %s\n", target.c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

std::string SaveScratchInput(const std::string& target, const std::string& extension, const std::uint8_t* data,
                             std::size_t size) {
  const std::string path = (ScratchFolder() / ("input" + extension)).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) Violation(target, "cannot write the scratch file " + path);
  return path;
}

void CheckContract(const std::string& target, const std::function<void()>& work) {
  try {
    work();
    if (Verbose()) std::fprintf(stderr, "==bestpick-fuzz== %s: accepted\n", target.c_str());
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (Verbose()) std::fprintf(stderr, "==bestpick-fuzz== %s: refused: %s\n", target.c_str(), e.what());
    if (message.empty()) Violation(target, "an InputError without a message");
    if (message.find('\n') != std::string::npos)
      Violation(target, "an InputError message of more than one line:\n" + message);
  } catch (const std::exception& e) {
    Violation(target, "a " + Demangled(typeid(e).name()) + " escaped, not an InputError: " + e.what());
  } catch (...) {
    Violation(target, "an exception that is not a std::exception escaped");
  }
}

void InitializeContract() {
  SetLogHandler([](LogLevel, const std::string&) {});
  ScratchFolder();
  std::atexit(RemoveScratchFolder);
}

}  // namespace bestpick::fuzz
