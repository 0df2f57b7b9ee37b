#pragma once
/// \file
/// Topological checks of a triangle mesh: closed, consistently oriented, degenerate or duplicated faces.

#include <string>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// What AnalyzeTopology() found. Edges are undirected vertex pairs.
struct TopologyReport {
  int num_edges = 0;
  int boundary_edges = 0;      ///< edges with one incident face (open mesh)
  int non_manifold_edges = 0;  ///< edges with three or more incident faces
  int inconsistent_edges = 0;  ///< manifold edges whose two faces traverse it in the same direction
  int degenerate_faces = 0;    ///< a repeated vertex index or zero area
  int duplicate_faces = 0;     ///< faces on the same three vertices as an earlier face
  double signed_volume = 0;    ///< divergence-theorem volume; > 0 when a closed mesh's normals point outwards

  /// Every edge has exactly two faces.
  bool is_closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  /// Neighbouring faces agree on orientation.
  bool is_oriented() const { return inconsistent_edges == 0 && non_manifold_edges == 0; }
  /// Closed, oriented, outward and free of degenerate and duplicate faces: fit for volume and containment.
  bool is_solid() const {
    return is_closed() && is_oriented() && degenerate_faces == 0 && duplicate_faces == 0 && signed_volume > 0;
  }
  /// One line for the user, e.g. "closed, oriented, 0 degenerate faces".
  std::string Summary() const;
};

TopologyReport AnalyzeTopology(const TriangleMesh& mesh);

}  // namespace bestpick::mesh
