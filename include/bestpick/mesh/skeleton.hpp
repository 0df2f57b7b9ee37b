#pragma once
/// \file
/// A wire-frame derived from the part mesh (docs/any-part.md, "Wire-frames chosen from the shape"; beyond the
/// paper): the mean curvature flow curve skeleton of the closed mesh (CGAL), simplified to a few straight segments.

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/mesh/wireframe.hpp"

namespace bestpick::mesh {

/// Options of ComputeSkeleton().
struct SkeletonOptions {
  int segments = 5;             ///< K, the number of straight segments wanted, >= 1 (see ComputeSkeleton() for when
                                ///< fewer come back)
  double spur_ratio = 1.5;      ///< a dead-end branch shorter than spur_ratio × the part's local radius where it joins
                                ///< the rest is noise of the flow and is removed; finite, >= 0 (0 keeps every branch)
  int max_iterations = 500;     ///< cap on the contraction iterations of the flow, >= 1
  int remesh_triangles = 1500;  ///< each shell is remeshed isotropically to about this many triangles before the
                                ///< flow, which needs well-shaped ones (0: the mesh as it is), >= 0
};

/// The curve skeleton of a closed part, as about `options.segments` straight segments [m] in the mesh's frame.
///
/// The mesh is normalised (bounding-box centre to the origin, diagonal to 1) so that the flow's parameters are
/// relative to the part's size, contracted by CGAL's mean curvature flow (medially centred), and the resulting
/// graph of points scaled back. The graph is cut into branches (paths between points of degree ≠ 2, and cycles, e.g.
/// around a bore). Dead-end branches shorter than `spur_ratio` × the local radius are removed; while more than K
/// branches remain, the shortest dead-end branch (or, when there is none, the shortest branch) is dropped. Each open
/// branch becomes one segment between its ends, each cycle a triangle on the points at 0, 1/3 and 2/3 of its arc
/// length from where it joins the rest; the remaining budget goes, one segment at a time, to the piece of a branch
/// that deviates most from its segment (Douglas–Peucker splitting at the farthest skeleton point).
///
/// The result has exactly K segments, except fewer when the skeleton has too few points to split further (every
/// piece is a single skeleton edge). When the cycles' triangles alone need more than K segments, the shortest cycles
/// are opened instead: the chords touching the junction go first (a ring joined by one branch keeps the chord
/// opposite the junction), and K is still met.
/// A mesh of several components (shells) is contracted component by component and their skeletons pooled.
/// Segments lie on chords of the skeleton, so inside the part or close to it (a chord across a curved branch or a
/// cycle can cut a corner, e.g. pass over a bore). The output is deterministic: the same mesh gives identical
/// segments, ordered longest piece first; an open branch runs from its lexicographically smaller end.
///
/// \param mesh a closed, consistently oriented, manifold mesh without degenerate faces (RepairMesh() fixes most
///   meshes that are not), any size; inward normals are accepted
/// \throws InputError when options are out of range, or the mesh is empty, open, not consistently oriented,
///   non-manifold or has degenerate or duplicate faces (the message says which and how many), when its skeleton
///   collapses to a point (a compact, blob-like part: give a wire-frame instead), or when CGAL fails on it (CGAL's
///   message)
Wireframe ComputeSkeleton(const TriangleMesh& mesh, const SkeletonOptions& options = {});

}  // namespace bestpick::mesh
