#pragma once
// The wire-frame methods behind ComputeWireframe() (auto_wireframe.hpp), one per kind of shape. Private.

#include <optional>
#include <string>
#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/mesh/wireframe.hpp"
#include "mesh/medial_graph_internal.hpp"

namespace bestpick::mesh::internal {

/// The mean curvature flow curve skeleton (CGAL) of a closed, oriented, manifold mesh, each shell remeshed to about
/// `remesh_triangles` triangles (0: as it is) and contracted on its own, as a medial graph in the part frame.
/// \throws InputError when the flow fails
MedialGraph CurveSkeletonGraph(const TriangleMesh& mesh, int max_iterations, int remesh_triangles);

/// The axis of a rotational solid: origin (the centre of mass), unit axis, u, v completing a right-handed frame
/// (u fixed by the axis alone), the outline's largest radius and the axial extent [m], and how much the outline's
/// radius varies around the axis (share of the largest, over 36 sectors).
struct RotationalFrame {
  Eigen::Vector3d origin, axis, u, v;
  double radius = 0, height = 0, variation = 1;
};

/// The frame of a solid that is rotational about a principal axis of inertia (the two other moments within 5 %,
/// the outline's radius varying by at most `tolerance` around it), or nothing.
std::optional<RotationalFrame> FindRotationalFrame(const TriangleMesh& solid, double tolerance);

/// The ring method: the radial profile of the solid (material along the axis at 240 radii, the median of 12
/// meridian half-planes) cut into bands where its thickness steps by more than 25 % (a hub, a web, a rim); around
/// the middle of each band at least Δd wide, a ring of chords in the plane of the middle of its material (each
/// chord within a quarter of the band's width of the circle, at least 6 and each at least 2 Δd long when the
/// radius allows); and 3 diameters through the axis over the innermost band. `notes` gets the bands found.
std::vector<Segment> RingWireframe(const TriangleMesh& solid, const RotationalFrame& frame, double step,
                                   std::vector<std::string>* notes);

}  // namespace bestpick::mesh::internal
