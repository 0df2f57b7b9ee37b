#pragma once
// Meshes in the formats our strict readers do not read (mesh_readers_internal.hpp) go to assimp, which is not
// hardened: a damaged COLLADA file makes it dereference null or ask for gigabytes. So it runs in a child process
// (core/child_process_internal.hpp) with a time and a memory limit, and sends the triangles back over a pipe: if it
// crashes, hangs or runs out of memory, only the child dies and the caller gets an InputError.

#include <string>

#include "mesh/mesh_readers_internal.hpp"

namespace bestpick::mesh::internal {

/// The child's limits: 60 s (a build may cap it, as the fuzz targets do) and 4 GiB of address space.
inline constexpr unsigned kAssimpSeconds = 60;
inline constexpr unsigned long kAssimpMemoryBytes = 4ul << 30;

/// The triangles of a mesh file assimp reads (polygons triangulated, the node hierarchy flattened; points and
/// lines dropped), coordinates as assimp stores them (single precision).
/// \throws InputError "<path>: not a readable mesh: ..." when assimp refuses the file, crashes, takes longer than
///   kAssimpSeconds, needs more memory, or gives more than the triangle limit
RawMesh ImportWithAssimp(const std::string& path);

}  // namespace bestpick::mesh::internal
