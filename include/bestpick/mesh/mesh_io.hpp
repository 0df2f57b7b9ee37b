#pragma once
/// \file
/// Loading meshes through assimp (STL binary and ASCII, OBJ, PLY, OFF and the other formats assimp reads) and
/// saving them as PLY, STL or OBJ.

#include <string>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// Options of LoadMesh().
struct MeshLoadOptions {
  double scale = 1.0;  ///< metres per file unit, finite and > 0 (see UnitScale())
  bool weld = true;    ///< merge vertices with equal coordinates (STL stores every triangle's corners apart)
};

/// Reads every triangle of every mesh in the file (node transforms applied; polygons triangulated; points and lines
/// dropped). Coordinates pass through assimp's single precision.
/// \throws InputError naming the path: missing or empty file, no importer or a parse error (assimp's message),
///         no triangles, a non-finite coordinate, a bad scale
TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options = {});

/// LoadMesh() with a unit name: "m", "cm", "mm" or "inch" (UnitScale()); an unknown unit is an InputError naming
/// the path.
TriangleMesh LoadMesh(const std::string& path, const std::string& unit, bool weld = true);

/// Writes the mesh in the format its extension names: `.ply` (binary little-endian, float64 coordinates), `.stl`
/// (binary, float32 as the format fixes) or `.obj` (text, 17 significant digits). Written to a temporary file and
/// renamed, so a failed save leaves no partial file.
/// \throws InputError on an unknown extension or an unwritable path
void SaveMesh(const TriangleMesh& mesh, const std::string& path);

}  // namespace bestpick::mesh
