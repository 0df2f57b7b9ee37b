#pragma once
/// \file
/// The plate method of the wire-frame (private to the library; docs/any-part.md, "Wire-frames chosen from the
/// shape"): for a part with one extent much smaller than the other two (sheet metal, where the mean curvature flow
/// collapses to a star), the medial axis of the part's outline in its mid-plane, as the same kind of point graph as
/// the curve skeleton, so that the skeleton's pruning and Douglas–Peucker simplification turn it into straight
/// segments.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "bestpick/mesh/triangle_mesh.hpp"
#include "mesh/medial_graph_internal.hpp"

namespace bestpick::mesh::internal {

/// The mid-plane of a plate-like part: the points origin + s·u + t·v, with u, v, normal orthonormal and
/// normal = u × v; `thickness`, `length` and `width` are the part's extents [m] along normal, u and v.
struct PlateFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double thickness = 0;
  double width = 0;
  double length = 0;
};

// Tolerances of PlateMedialAxis(), relative to the diagonal of the mesh's bounding box.

/// Section end points closer than this are one point.
inline constexpr double kPlateWeldTolerance = 1e-6;
/// Outline vertices within this of the simplified outline are dropped (Douglas–Peucker): repeated and collinear
/// vertices (subdivided side walls, round-off of a float32 mesh), and the excess of finely tessellated arcs (an 8 mm
/// hole keeps about 16 vertices on a 180 mm part, however many it had: 90 µm of 180 mm is far below the grasp
/// sampling's step). The straight skeleton's cost grows quadratically with the outline's reflex vertices (the
/// holes'), so this bounds the time.
inline constexpr double kPlateOutlineTolerance = 5e-4;
/// Each outline vertex is moved by at most this before the straight skeleton, by a pseudo-random amount that is a
/// function of its coordinates (so deterministic). CAD outlines are symmetric (regular polygons for holes, parallel
/// edges), and CGAL resolves the simultaneous events that symmetry makes in exact arithmetic, 3 to 8 times slower;
/// the perturbation makes them distinct. Nodes it splits apart are merged again (kPlateNodeTolerance).
inline constexpr double kPlatePerturbation = 1e-9;
/// Skeleton nodes closer than this are merged.
inline constexpr double kPlateNodeTolerance = 1e-6;

/// The plate frame of a part from the principal axes of its surface, or nothing when the part is not a plate.
///
/// The axes are the eigenvectors of the covariance of the surface with uniform area density (exact integrals over
/// the triangles, so a triangle soup or an open mesh works as well as a closed one, and the tessellation does not
/// bias them). The extents of the mesh's vertices along the three axes are measured; the axis of the smallest extent
/// is the normal, the largest is u, v = normal × u. The origin is the centre of the extents along all three axes, so
/// it lies on the mid-plane (half-way between the two faces of the sheet). Each axis is signed so that its component
/// of largest magnitude is positive (the first such component on a tie), so that the frame is deterministic.
/// For a prism (a 2-D region extruded) the normal is exactly the extrusion direction: the two caps are congruent and
/// the side walls symmetric about the mid-plane, so the covariance has no cross term with the normal.
///
/// \param max_thickness_ratio the part is a plate when its smallest extent is at most this × its middle extent;
///   finite, > 0
/// \return nothing when the smallest extent is more than max_thickness_ratio × the middle one (a cube, a bar), or
///   when the middle extent is zero (all of the mesh on a line)
/// \throws InputError when the mesh has no faces or no area, or max_thickness_ratio is out of range
std::optional<PlateFrame> FindPlateFrame(const TriangleMesh& mesh, double max_thickness_ratio = 0.2);

/// The medial graph of a plate's outline in the mid-plane of `frame`.
///
/// 1. Section: each triangle is cut by the mid-plane (a vertex on the plane counts as above it, so a section through
///    a vertex or an edge is still a set of closed chains); the point on an edge depends on the edge's end points
///    alone (taken in lexicographic order), so the two triangles of an edge give the identical point.
/// 2. Chaining: section end points within kPlateWeldTolerance are welded (a grid hash, processed in lexicographic
///    order); within each shell (the faces connected through vertices of equal coordinates) repeated pieces are
///    dropped and the pieces chained into closed loops, a loop being cut off each time a walk returns to a point it
///    has visited (so loops never repeat a point). Chains that do not close (an open mesh, e.g. a missing side
///    wall) are closed by straight bridges between their ends, the closest two free ends first, with a warning
///    naming the longest bridge (a missing wall of a plate is usually a straight piece of the outline).
/// 3. Cleaning: each loop is simplified by Douglas–Peucker with kPlateOutlineTolerance (this drops repeated and
///    collinear vertices, e.g. of subdivided side walls, and thins finely tessellated arcs); loops of fewer than
///    three vertices or without area are dropped.
/// 4. Regions: when there is one shell, or the shells' outlines have disjoint bounding boxes, and no two loop edges
///    meet, each loop is an outer boundary or a hole by the parity of the number of loops around it (several
///    disjoint regions and islands in holes allowed). Otherwise (overlapping shells, e.g. a bracket modelled as
///    boxes that were never united, or loops that touch) the region of each shell is the symmetric difference of its
///    loops (the same parity rule, valid when loops cross) and the part's region is their union, by CGAL's exact 2-D
///    Boolean operations (logged at info level); the result is cleaned again.
/// 5. Skeleton: the interior straight skeleton of each polygon with holes (CGAL; the vertices perturbed by at most
///    kPlatePerturbation, see there), restricted to its inner bisectors (edges between two skeleton nodes, none
///    touching a contour vertex), mapped back to 3-D on the mid-plane; the radius of a node is its offset time.
///    Nodes within kPlateNodeTolerance are merged (the straight skeleton of a symmetric outline has several nodes
///    at one point), self-loops and repeated edges dropped, and the graph ordered canonically (points
///    lexicographically). A polygon left without an edge (a square, a disk: all its bisectors meet in one point)
///    contributes its deepest node alone, without neighbours.
///
/// The straight skeleton is not the exact medial axis: it is made of straight pieces only. Near a reflex corner
/// (where the stem of a T meets the bar, around a hole) the medial axis has parabolic arcs (points as far from the
/// corner as from an edge) where the skeleton has straight bisectors, and the skeleton's offset time there is the
/// distance to the lines of the edges that meet, which can be less than the distance to the outline itself. On the
/// straight arms of a sheet-metal part both agree (the centre line, at half the arm's width), which is what grasp
/// sampling needs.
///
/// \param frame a mid-plane with finite, orthonormal (to 1e-6), right-handed u, v, normal (as FindPlateFrame()
///   returns)
/// \throws InputError when the frame is not orthonormal, when the mesh is empty, when the mid-plane cuts no face of
///   the mesh or its section encloses no area, when a loop crosses itself where loops must be united (a
///   self-intersecting mesh), or when CGAL fails on the outline (its message)
MedialGraph PlateMedialAxis(const TriangleMesh& mesh, const PlateFrame& frame);

}  // namespace bestpick::mesh::internal
