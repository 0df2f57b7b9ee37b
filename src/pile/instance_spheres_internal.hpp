#pragma once
// The part instances of a pile model as bounding spheres sorted by camera-frame x: a box query visits only the
// instances within its x-slab whose spheres it meets, not all of them. Without it the pile model's Collides was
// linear in the instances and planning on every candidate quadratic (500 candidates: 13 s, 92 % of it in
// instances no gripper box came near). The test is conservative (the part lies in its sphere, the box in its own),
// so the answers do not change.

#include <algorithm>
#include <vector>

#include <Eigen/Geometry>

namespace bestpick::pile::internal {

class InstanceSpheres {
 public:
  InstanceSpheres() = default;

  /// The same part (its bounds in the part frame) at every pose.
  InstanceSpheres(const Eigen::AlignedBox3d& part_bounds, const std::vector<Eigen::Isometry3d>& camera_from_parts)
      : radius_(0.5 * part_bounds.diagonal().norm()) {
    const Eigen::Vector3d centre = part_bounds.center();
    std::vector<int> order(camera_from_parts.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::vector<Eigen::Vector3d> centres;
    for (const auto& pose : camera_from_parts) centres.push_back(pose * centre);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return centres[a].x() < centres[b].x(); });
    for (const int i : order) {
      ids_.push_back(i);
      centres_.push_back(centres[i]);
      x_.push_back(centres[i].x());
    }
  }

  /// Whether visit(i) returns true for an instance i whose sphere meets the sphere (centre, radius); the instances
  /// are visited in x order and the first true ends the search.
  template <typename Visit>
  bool AnyNear(const Eigen::Vector3d& centre, double radius, Visit&& visit) const {
    // A hair of slack, so that rounding cannot cull a box that touches a part.
    const double reach = (radius + radius_) * (1 + 1e-9) + 1e-12;
    const auto first = std::lower_bound(x_.begin(), x_.end(), centre.x() - reach);
    for (auto it = first; it != x_.end() && *it <= centre.x() + reach; ++it) {
      const size_t k = static_cast<size_t>(it - x_.begin());
      if ((centres_[k] - centre).squaredNorm() <= reach * reach && visit(ids_[k])) return true;
    }
    return false;
  }

 private:
  double radius_ = 0;
  std::vector<int> ids_;                  // instance indices in x order
  std::vector<Eigen::Vector3d> centres_;  // sphere centres, camera frame, in x order
  std::vector<double> x_;                 // their x, sorted
};

}  // namespace bestpick::pile::internal
