#pragma once
/// \file
/// Closed solids built from planar outlines: extrusions of a region with holes (sheet metal, discs, gears),
/// solids of revolution (rings, pulleys, shafts), and several shells in one mesh (multi-body CAD exports).

#include <vector>

#include <Eigen/Core>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// A closed polygon: its points in order, the last joined back to the first (not repeated) [m].
using Polygon2 = std::vector<Eigen::Vector2d>;

/// A planar region: one outer loop and its holes. Each loop is a simple polygon (at least 3 points, no edge meets
/// another except its two neighbours at their shared points, non-zero area) in either orientation; no two loops
/// touch; every hole lies inside the outer loop and outside the other holes.
struct Region2 {
  Polygon2 outer;
  std::vector<Polygon2> holes;
};

/// The closed solid of `region` (in the xy-plane) extruded from z = z0 to z = z1.
///
/// With max_edge > 0, every boundary edge longer than max_edge is first split into equal pieces no longer than it,
/// and the caps get interior points on a triangular lattice of spacing max_edge (centred on the outer loop's bounding
/// box, keeping only points at least 0.6 · max_edge from the boundary), so that cap triangles are about max_edge
/// across instead of slivers spanning the region. With max_edge = 0 the caps are triangulated from the given points
/// alone. Caps are a constrained Delaunay triangulation; walls are two triangles per boundary edge.
///
/// The result is closed, outward-oriented, manifold and free of degenerate faces, with the same x, y coordinates on
/// both caps. Coordinates are used as given (no rounding). Vertices: the bottom cap's points, then the top cap's,
/// each in the order outer loop, holes, lattice. Faces: top cap, bottom cap, walls, each sorted by vertex index.
/// The output is deterministic: the same input gives bit-identical vertices and faces.
/// \param region  loops in metres, see Region2
/// \param z0, z1  bottom and top [m], finite, z0 < z1
/// \param max_edge  longest boundary edge and lattice spacing [m], finite, >= 0 (0: no subdivision, no lattice)
/// \throws InputError naming the loop, the points and their coordinates: a loop of fewer than 3 points, a non-finite
///   coordinate, two consecutive equal points (or a last point that repeats the first), a loop that crosses, touches
///   or doubles back on itself, a loop of no area, two loops that cross or touch, a hole outside the outer loop or
///   inside another hole; non-finite or unordered z0, z1; a negative or non-finite max_edge, or one so small that
///   the mesh would have more than 2,000,000 points
TriangleMesh ExtrudeRegion(const Region2& region, double z0, double z1, double max_edge = 0);

/// The closed solid of revolution of `profile` about the z axis.
///
/// The profile is a simple polygon (as a Region2 loop, either orientation) in the half-plane (r, h) with r >= 0:
/// point (r, h) sweeps the circle of radius r at height z = h. Each profile point with r > 0 becomes `segments`
/// vertices at the angles 2π·k/segments, k = 0 … segments − 1 (k = 0 on +x, counter-clockwise seen from +z; exact at
/// the quarter turns when segments is a multiple of 4); a point with r = 0 lies on the axis and becomes a single
/// vertex, so that no face is degenerate. Each profile edge becomes a band of quads (two triangles each), or a fan of
/// triangles when one end is on the axis, or nothing when both are. Vertices and faces follow the profile's order
/// (reversed first if it is clockwise). Closed, outward-oriented, manifold, deterministic.
/// \param profile  (r, h) points [m]
/// \param segments  polygon segments of a full turn, in [3, 65536]
/// \throws InputError: fewer than 3 points, a non-finite coordinate, r < 0, a profile that is not simple (see
///   Region2) or has no area, a point on the axis whose two edges both leave it (the solid would pinch to a point
///   there), segments out of range
TriangleMesh RevolveProfile(const Polygon2& profile, int segments);

/// The meshes side by side as separate shells of one mesh: vertices and faces concatenated in order, indices
/// offset, vertices not merged (shells that touch or overlap stay separate, as in many CAD exports).
/// \throws InputError when the total number of vertices does not fit the int32 indices
TriangleMesh CombineShells(const std::vector<TriangleMesh>& shells);

/// The regular `segments`-gon inscribed in the circle of `radius` about `center` [m]: vertex k at angle
/// 2π·k/segments (vertex 0 on the +x side), counter-clockwise; exact at the quarter turns when segments is a multiple
/// of 4. Its area is segments/2 · radius² · sin(2π/segments), a little less than the circle's.
/// \throws InputError unless center is finite, radius finite and > 0, segments in [3, 65536]
Polygon2 CirclePolygon(const Eigen::Vector2d& center, double radius, int segments);

}  // namespace bestpick::mesh
