#pragma once
/// \file
/// A bounding-volume hierarchy (AABB tree) over the triangles of a mesh, built once and queried many times from any
/// number of threads: triangles near a plane, point containment by ray parity, and closest-hit ray casts.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// The closest hit of a ray: origin + t · direction, in the triangle t's barycentric coordinates
/// (1 − u − v, u, v) of its corners 0, 1, 2.
struct RayHit {
  double t = 0;       ///< ray parameter (a distance when the direction is a unit vector)
  int triangle = -1;  ///< the mesh's face index
  double u = 0, v = 0;
};

/// Immutable after construction; queries are const and thread-safe. Keeps its own copy of the triangle corners.
class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);

  int num_triangles() const { return static_cast<int>(corners_.size()); }
  /// Corner c of triangle t (the mesh's face t).
  const Eigen::Vector3d& corner(int t, int c) const { return corners_[t][c]; }
  const Eigen::AlignedBox3d& bounds() const { return nodes_.front().box; }

  /// Appends to `out` (cleared first) the triangles whose bounding boxes meet the plane n·x = offset inside the ball
  /// of `radius` about `center` (n unit). A superset of the triangles the plane cuts there, in ascending order.
  void TrianglesNearPlane(const Eigen::Vector3d& n, double offset, const Eigen::Vector3d& center, double radius,
                          std::vector<int>& out) const;

  /// Appends to `out` (cleared first) the triangles whose bounding boxes overlap `box`, in ascending order.
  void TrianglesInBox(const Eigen::AlignedBox3d& box, std::vector<int>& out) const;

  /// Whether `point` lies inside the closed mesh: parity of the crossings of a ray (a fixed, generic direction).
  /// Meaningful only for a closed mesh.
  bool Contains(const Eigen::Vector3d& point) const;

  /// The closest triangle the ray origin + t · direction meets with 0 <= t < t_max (both faces count; a ray through
  /// a shared edge hits one of its triangles). `direction` need not be unit but must be nonzero and finite.
  /// Returns false, leaving `hit` unchanged, when there is none. Deterministic: ties keep the first found.
  bool Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max, RayHit& hit) const;

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    std::int32_t first = 0;  // leaf: first index into order_; inner: left child (right = left + 1)
    std::int32_t count = 0;  // leaf: number of triangles; inner: 0
  };
  void Build(int index, int begin, int end, int depth);
  template <typename Overlaps, typename Visit>
  void Traverse(const Overlaps& overlaps, const Visit& visit) const;

  std::vector<std::array<Eigen::Vector3d, 3>> corners_;
  std::vector<Eigen::AlignedBox3d> boxes_;
  std::vector<Eigen::Vector3d> centroids_;
  std::vector<std::int32_t> order_;
  std::vector<Node> nodes_;
  // Centre and half-size of every node's and triangle's box, precomputed for the hot plane query.
  std::vector<Eigen::Vector3d> node_center_, node_half_, triangle_center_, triangle_half_;
};

}  // namespace bestpick::mesh
