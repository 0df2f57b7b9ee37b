#include "core/child_process_internal.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bestpick/core/error.hpp"

namespace bestpick::internal {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// The child's exit codes besides 0 (answer sent).
constexpr int kPipeClosed = 3, kEscapedException = 4;

unsigned Seconds(const ChildLimits& limits) {
  return kChildSecondsCap > 0 && kChildSecondsCap < limits.seconds ? kChildSecondsCap : limits.seconds;
}

bool WriteAll(int fd, const char* bytes, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void RunAndSend(const std::function<std::string()>& work, const ChildLimits& limits, int fd) {
  // The parent's handlers (a sanitizer's or a fuzzer's, which would report the child's crash or time-out as their
  // own) give way to the default: the child just dies, and the parent reads its status.
  for (const int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM, SIGTRAP}) std::signal(signal, SIG_DFL);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);  // the library's (or a sanitizer's) words are not the user's message
  ::alarm(Seconds(limits));
  if (!kSanitized) {
    const rlimit memory{limits.memory_bytes, limits.memory_bytes};
    ::setrlimit(RLIMIT_AS, &memory);
  }
  std::string answer;
  try {
    answer = work();
  } catch (...) {
    ::_exit(kEscapedException);
  }
  ::_exit(WriteAll(fd, answer.data(), answer.size()) ? 0 : kPipeClosed);
}

std::string Describe(int status, unsigned seconds) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    if (signal == SIGALRM) return "it did not finish within " + std::to_string(seconds) + " s";
    return std::string("it crashed (") + ::strsignal(signal) + ")";
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == kEscapedException) return "it failed (an unexpected exception)";
  return "it failed (exit code " + std::to_string(WEXITSTATUS(status)) + ")";
}

}  // namespace

ChildOutcome RunInChild(const std::function<std::string()>& work, const ChildLimits& limits,
                        const std::string& context) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(context + ": cannot start a child process: " + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(context + ": cannot start a child process: " + std::strerror(error));
  }
  if (child == 0) {
    ::close(fds[0]);
    RunAndSend(work, limits, fds[1]);
  }
  ::close(fds[1]);
  ChildOutcome outcome;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (outcome.answer.size() + static_cast<std::size_t>(n) > limits.max_answer_bytes) {
      outcome.too_large = true;
      ::kill(child, SIGKILL);
      break;
    }
    outcome.answer.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (outcome.too_large) {
    outcome.answer.clear();
    outcome.failure = "its answer was larger than " + std::to_string(limits.max_answer_bytes) + " bytes";
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    outcome.answered = true;
  } else {
    outcome.answer.clear();
    outcome.failure = Describe(status, Seconds(limits));
  }
  return outcome;
}

}  // namespace bestpick::internal
