#pragma once
// Strict readers of PLY, STL, OBJ and OFF (private): every count and length is checked against the bytes left in
// the file before anything is allocated or read, so that a truncated, corrupt or hostile file is refused with a
// reason instead of crashing or hanging the process (assimp's PLY reader did both).

#include <cstdint>
#include <string>
#include <vector>

namespace bestpick::mesh::internal {

/// The largest mesh a file may hold: 50 million triangles (and as many vertices), about 2.5 GB of binary STL.
inline constexpr std::int64_t kMaxMeshTriangles = 50'000'000;
/// The largest mesh file read: 4 GiB.
inline constexpr std::int64_t kMaxMeshFileBytes = std::int64_t{4} << 30;

/// Vertices (x, y, z in the file's unit, rounded to single precision) and triangles (vertex indices, 0-based).
struct RawMesh {
  std::vector<double> vertices;
  std::vector<std::int32_t> triangles;
};

/// Whether ReadMeshFile() reads files with this extension (".ply", ".stl", ".obj", ".off"; lower case).
bool ReadsExtension(const std::string& extension);

/// The triangles of a PLY (ASCII, binary little- or big-endian), STL (binary or ASCII), OBJ or OFF file's bytes.
/// Polygons are split into fans; points, lines and other elements are skipped. Coordinates are rounded to single
/// precision, as the first version's reader did, so that content hashes of earlier grasp sets stay valid.
/// \throws InputError "<what>: not a readable mesh (<why>)" naming the element, line or byte where it stopped, or
///   "<what>: ... more than the limit of 50 million triangles"
RawMesh ReadMeshBytes(const std::string& bytes, const std::string& extension, const std::string& what);

}  // namespace bestpick::mesh::internal
