#include "bestpick/core/file_io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fcntl.h>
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
  // POSIX calls rather than a stream, so that a failure keeps its errno: the message names `path`, the file asked
  // for, and the system's reason ("No space left on device"), never the temporary name.
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
  int error = 0;
  for (std::size_t written = 0; written < bytes.size() && error == 0;) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n > 0) {
      written += static_cast<std::size_t>(n);
    } else if (n == 0) {
      error = EIO;
    } else if (errno != EINTR) {
      error = errno;
    }
  }
  // close() reports what a file system defers to it (NFS, a quota).
  if (::close(fd) != 0 && error == 0 && errno != EINTR) error = errno;
  if (error != 0) {
    std::error_code ec;
    fs::remove(temporary, ec);
    throw InputError(path + ": write failed: " + std::strerror(error));
  }
  CommitTemporaryFile(temporary, path);
}

}  // namespace bestpick
