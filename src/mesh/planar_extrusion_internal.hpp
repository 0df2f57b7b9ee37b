#pragma once
// Private building blocks of the 2.5-D solids (shapes.cpp, conrod.cpp): points on a circle, subdivided segments,
// a constrained Delaunay triangulation of nested loops, and the extrusion of a triangulated plane into terraces.
// CGAL stays in planar_extrusion.cpp; this header is Eigen only.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh::internal {

/// The point at angle 2π·k/n on the unit circle (any integer k, n >= 1). Exact at the quarter turns and
/// mirror-symmetric in y (point −k is point k mirrored), so that polygons with n a multiple of 4 have exact extremes.
Eigen::Vector2d UnitCirclePoint(long k, int n);

/// Appends to `out` the points that divide a → b into ceil(|b − a| / max_length) equal pieces, without a and b
/// (nothing when max_length <= 0 or the segment is already short enough).
void AppendSegmentInterior(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double max_length,
                           std::vector<Eigen::Vector2d>* out);

/// A triangulated plane: the loops' points in order, then the free points.
struct PlanarTriangulation {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::array<int, 3>> triangles;  ///< finite faces, indices into points, counter-clockwise
  /// Per triangle: the innermost loop that contains it (its index in the `loops` argument), −1 outside all.
  std::vector<int> innermost_loop;
};

/// Constrained Delaunay triangulation of closed `loops` (each at least 3 points; consecutive points, and the last
/// and the first, joined by a constraint) and unconstrained `free_points`. Points are inserted loop by loop, each
/// loop's points one after the other (each located from the previous one) before its constraints, then the free
/// points: the triangulation of cocircular points depends on that order (conrod.cpp's output is fixed by it).
/// Precondition: the loops are simple and properly nested (no two touch or cross), so that "innermost loop" is
/// well defined; the caller has checked that in its own terms.
/// \throws InputError when two points coincide or two constraints cross all the same (points closer than the
///         coordinates' rounding, or loops that the caller's checks let cross; `what` names the caller's object in
///         the message)
PlanarTriangulation TriangulateLoops(const std::vector<std::vector<Eigen::Vector2d>>& loops,
                                     const std::vector<Eigen::Vector2d>& free_points, const char* what);

/// A triangle of the plane that becomes a prism from z_levels[bottom] to z_levels[top] (bottom < top).
struct TerraceFace {
  std::array<int, 3> corners;  ///< point indices, counter-clockwise seen from +z
  int bottom = 0, top = 1;
};

/// The solid that the prisms of `faces` make together: a top cap triangle per face at its top level, a bottom cap
/// triangle at its bottom level, and vertical walls (two triangles per edge and level step) wherever a face rises
/// above its neighbour across an edge or has none. Faces are the top caps, then the bottom caps, then the walls,
/// each group sorted by its vertices' keys (level · points.size() + point, each triangle rotated to start at its
/// smallest key); vertices are the used keys in increasing order. The order thus depends only on the input, not on
/// the order of `faces`. The result is closed and outward when the faces tile a region without overlap and
/// neighbouring terraces' level ranges nest or are equal.
TriangleMesh ExtrudeTerraces(const std::vector<Eigen::Vector2d>& points, const std::vector<TerraceFace>& faces,
                             const std::vector<double>& z_levels);

}  // namespace bestpick::mesh::internal
