#include "bestpick/core/file_io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "bestpick/core/error.hpp"

namespace bestpick {

namespace fs = std::filesystem;

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading: " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read failed");
  return buffer.str();
}

std::string TemporaryPathBeside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  // The extension stays last so that writers which choose a format by extension still work.
  std::string name = "." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                     std::to_string(counter++) + target.extension().string();
  return (target.parent_path() / name).string();
}

void CommitTemporaryFile(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw InputError(path + ": cannot write: " + ec.message());
  }
}

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string temporary = TemporaryPathBeside(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(temporary, ec);
      throw InputError(path + ": write failed");
    }
  }
  CommitTemporaryFile(temporary, path);
}

}  // namespace bestpick
