#pragma once
// The 3-D convex hull of a point set through reentrant qhull, kept out of the public headers
// (docs/architecture.md, "The modules").

#include <array>
#include <vector>

#include <Eigen/Core>

namespace bestpick::mesh::internal {

/// One triangle of a convex hull. Its corners are indices into the input points, in no particular orientation
/// (qhull's triangulation of a merged facet may hold zero-area triangles, for which none is defined).
struct HullTriangle {
  std::array<int, 3> corners;
  /// Outward unit normal of the qhull facet it belongs to (shared by the triangles of a facet qhull merged).
  Eigen::Vector3d normal;
  double offset = 0;  ///< normal · x = offset on its plane
};

/// The triangulated convex hull (qhull options "Qt"; own context; qhull's messages go to /dev/null).
/// \throws InputError naming `what` when the points span no volume (fewer than 4, all coplanar or collinear)
std::vector<HullTriangle> ConvexHullTriangles(const std::vector<Eigen::Vector3d>& points, const char* what);

}  // namespace bestpick::mesh::internal
