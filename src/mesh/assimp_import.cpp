#include "mesh/assimp_import_internal.hpp"

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "bestpick/core/error.hpp"
#include "mesh/mesh_readers_internal.hpp"

namespace bestpick::mesh::internal {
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

// The child's answer on the pipe: a status byte, then the message or the counts and the arrays.
constexpr char kImported = 'M', kRefused = 'E';
constexpr const char* kNoMemory = "it needs more memory than a mesh within the size limits";

bool WriteAll(int fd, const void* data, size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// Runs in the child: import, send, and leave without running any of the parent's exit handlers.
[[noreturn]] void ImportAndSend(const std::string& path, int fd) {
  // The parent's handlers (a sanitizer's or a fuzzer's, which would report the child's crash or time-out as their
  // own) give way to the default: the child just dies, and the parent reads its status.
  for (const int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM, SIGTRAP}) std::signal(signal, SIG_DFL);
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);  // assimp's (or a sanitizer's) words are not the user's message
  ::alarm(kAssimpSeconds);
  if (!kSanitized) {  // a sanitizer's shadow memory exceeds any address-space limit
    const rlimit memory{kAssimpMemoryBytes, kAssimpMemoryBytes};
    ::setrlimit(RLIMIT_AS, &memory);
  }
  std::string answer;
  try {
    // Keep assimp's hands off the geometry: no vertex joining (we weld on positions only), no validation that could
    // drop faces silently. Triangulate polygons and flatten the node hierarchy.
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices);
    if (scene == nullptr) {
      const std::string why = importer.GetErrorString();
      answer = kRefused + (why == "std::bad_alloc" ? std::string(kNoMemory) : why);
    } else {
      std::uint64_t num_vertices = 0, num_triangles = 0;
      for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        num_vertices += scene->mMeshes[m]->mNumVertices;
        for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
          num_triangles += scene->mMeshes[m]->mFaces[f].mNumIndices == 3;  // points and lines carry no surface
      }
      answer.reserve(1 + 16 + 24 * num_vertices + 12 * num_triangles);
      answer += kImported;
      answer.append(reinterpret_cast<const char*>(&num_vertices), 8);
      answer.append(reinterpret_cast<const char*>(&num_triangles), 8);
      for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& in = *scene->mMeshes[m];
        for (unsigned i = 0; i < in.mNumVertices; ++i) {
          const double xyz[3] = {in.mVertices[i].x, in.mVertices[i].y, in.mVertices[i].z};
          answer.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
        }
      }
      std::uint64_t base = 0;
      for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& in = *scene->mMeshes[m];
        for (unsigned f = 0; f < in.mNumFaces; ++f) {
          const aiFace& face = in.mFaces[f];
          if (face.mNumIndices != 3) continue;
          std::int64_t corners[3];
          for (int c = 0; c < 3; ++c) corners[c] = static_cast<std::int64_t>(base + face.mIndices[c]);
          const std::int32_t narrow[3] = {static_cast<std::int32_t>(corners[0]), static_cast<std::int32_t>(corners[1]),
                                          static_cast<std::int32_t>(corners[2])};
          answer.append(reinterpret_cast<const char*>(narrow), sizeof narrow);
        }
        base += in.mNumVertices;
      }
    }
  } catch (const std::bad_alloc&) {
    answer = kRefused + std::string(kNoMemory);
  } catch (const std::exception& e) {
    answer = kRefused + std::string(e.what());
  }
  const bool sent = WriteAll(fd, answer.data(), answer.size());
  ::_exit(sent ? 0 : 3);
}

std::string Describe(int status) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    if (signal == SIGALRM) return "it did not finish within " + std::to_string(kAssimpSeconds) + " s";
    return std::string("it crashed (") + ::strsignal(signal) + ")";
  }
  return "it failed (exit code " + std::to_string(WEXITSTATUS(status)) + ")";
}

}  // namespace

RawMesh ImportWithAssimp(const std::string& path) {
  const std::string refused = path + ": not a readable mesh: assimp could not read it: ";
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(path + ": cannot start the mesh importer: " + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(path + ": cannot start the mesh importer: " + std::strerror(errno));
  }
  if (child == 0) {
    ::close(fds[0]);
    ImportAndSend(path, fds[1]);
  }
  ::close(fds[1]);
  std::string answer;
  char buffer[1 << 16];
  bool too_large = false;
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    // 24 bytes a vertex and 12 a triangle, at most kMaxMeshTriangles of each.
    if (answer.size() + static_cast<size_t>(n) > 17 + 36 * static_cast<size_t>(kMaxMeshTriangles)) {
      too_large = true;
      ::kill(child, SIGKILL);
      break;
    }
    answer.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (too_large) throw InputError(path + ": not a readable mesh: more than the limit of 50 million triangles");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || answer.empty()) throw InputError(refused + Describe(status));
  if (answer[0] == kRefused) throw InputError(refused + answer.substr(1));
  std::uint64_t num_vertices = 0, num_triangles = 0;
  if (answer[0] != kImported || answer.size() < 17) throw InputError(refused + "its answer was cut short");
  std::memcpy(&num_vertices, answer.data() + 1, 8);
  std::memcpy(&num_triangles, answer.data() + 9, 8);
  if (num_vertices > static_cast<std::uint64_t>(kMaxMeshTriangles) ||
      num_triangles > static_cast<std::uint64_t>(kMaxMeshTriangles))
    throw InputError(path + ": not a readable mesh: more than the limit of 50 million triangles");
  if (answer.size() != 17 + 24 * num_vertices + 12 * num_triangles)
    throw InputError(refused + "its answer was cut short");
  RawMesh raw;
  raw.vertices.resize(3 * num_vertices);
  raw.triangles.resize(3 * num_triangles);
  std::memcpy(raw.vertices.data(), answer.data() + 17, 24 * num_vertices);
  std::memcpy(raw.triangles.data(), answer.data() + 17 + 24 * num_vertices, 12 * num_triangles);
  for (const std::int32_t corner : raw.triangles)
    if (corner < 0 || static_cast<std::uint64_t>(corner) >= num_vertices)
      throw InputError(refused + "a face refers to a vertex that does not exist");
  return raw;
}

}  // namespace bestpick::mesh::internal
