#pragma once
/// \file
/// Repair of imperfect meshes (docs/any-part.md, "Mesh preparation") through CGAL's Polygon Mesh Processing: only
/// what is safe.

#include <string>
#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// Options of RepairMesh().
struct RepairOptions {
  double weld_tolerance = 0.0;  ///< merge vertices this close [m] (0: equal coordinates only)
  int max_hole_edges = 32;      ///< fill holes bounded by at most this many edges (0: fill none)
};

/// What RepairMesh() did.
struct RepairReport {
  int welded_vertices = 0;          ///< vertices merged into another
  int removed_faces = 0;            ///< degenerate or duplicate faces removed
  int reoriented_faces = 0;         ///< faces flipped to agree with their neighbours
  int stitched_edges = 0;           ///< boundary edge pairs stitched together
  int filled_holes = 0;             ///< holes closed by triangulation
  int added_faces = 0;              ///< faces added by hole filling
  bool flipped_to_outward = false;  ///< every face reversed so that normals point outwards
  /// One line, e.g. "welded 12 vertices, removed 2 faces" or "nothing to repair".
  std::string Summary() const;
  bool changed() const;
};

/// Welds, removes degenerate and duplicate faces, orients the faces consistently, stitches coincident borders,
/// fills small holes and orients a closed result outwards. A mesh that needs none of it comes back unchanged (same
/// vertices and faces). What is left unrepaired (a large hole, a non-manifold edge) stays and shows in
/// AnalyzeTopology() afterwards.
/// \throws InputError when the mesh cannot be processed (CGAL's message)
TriangleMesh RepairMesh(const TriangleMesh& mesh, const RepairOptions& options = {}, RepairReport* report = nullptr);

}  // namespace bestpick::mesh
