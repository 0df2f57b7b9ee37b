#include "mesh/assimp_import_internal.hpp"

#include <cstdint>
#include <cstring>
#include <string>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "bestpick/core/error.hpp"
#include "core/child_process_internal.hpp"
#include "mesh/mesh_readers_internal.hpp"

namespace bestpick::mesh::internal {
namespace {

// The child's answer on the pipe: a status byte, then the message or the counts and the arrays.
constexpr char kImported = 'M', kRefused = 'E';
constexpr const char* kNoMemory = "it needs more memory than a mesh within the size limits";

// Runs in the child: the triangles as bytes, or kRefused and assimp's reason.
std::string ImportToBytes(const std::string& path) {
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
  return answer;
}

}  // namespace

RawMesh ImportWithAssimp(const std::string& path) {
  const std::string refused = path + ": not a readable mesh: assimp could not read it: ";
  const std::string too_many = path + ": not a readable mesh: more than the limit of 50 million triangles";
  // 24 bytes a vertex and 12 a triangle, at most kMaxMeshTriangles of each.
  const bestpick::internal::ChildLimits limits{kAssimpSeconds, kAssimpMemoryBytes,
                                               17 + 36 * static_cast<size_t>(kMaxMeshTriangles)};
  const bestpick::internal::ChildOutcome outcome =
      bestpick::internal::RunInChild([&] { return ImportToBytes(path); }, limits, path);
  if (outcome.too_large) throw InputError(too_many);
  if (!outcome.answered || outcome.answer.empty()) throw InputError(refused + outcome.failure);
  const std::string& answer = outcome.answer;
  if (answer[0] == kRefused) throw InputError(refused + answer.substr(1));
  std::uint64_t num_vertices = 0, num_triangles = 0;
  if (answer[0] != kImported || answer.size() < 17) throw InputError(refused + "its answer was cut short");
  std::memcpy(&num_vertices, answer.data() + 1, 8);
  std::memcpy(&num_triangles, answer.data() + 9, 8);
  if (num_vertices > static_cast<std::uint64_t>(kMaxMeshTriangles) ||
      num_triangles > static_cast<std::uint64_t>(kMaxMeshTriangles))
    throw InputError(too_many);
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
