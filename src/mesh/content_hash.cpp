#include "bestpick/mesh/content_hash.hpp"

#include <cstdint>

#include "bestpick/core/content_hash.hpp"

namespace bestpick::mesh {

std::string ComputeContentHash(const TriangleMesh& mesh) {
  std::string bytes(reinterpret_cast<const char*>(mesh.vertices().data()), mesh.vertices().size() * sizeof(double));
  bytes.append(reinterpret_cast<const char*>(mesh.faces().data()), mesh.faces().size() * sizeof(std::int32_t));
  return ContentHashOfBytes(bytes);
}

}  // namespace bestpick::mesh
