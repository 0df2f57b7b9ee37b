#pragma once
/// \file
/// A wire-frame S_p (DESIGN §4): straight segments A_i → B_i in the part frame along which grasps are sampled.

#include <vector>

#include <Eigen/Core>

namespace bestpick::mesh {

/// One segment A → B [m], part frame.
struct Segment {
  Eigen::Vector3d a;
  Eigen::Vector3d b;
  double length() const { return (b - a).norm(); }
};

/// An ordered list of segments, each of non-zero length with finite end points.
class Wireframe {
 public:
  Wireframe() = default;
  /// \throws InputError naming the first segment that is not finite or has zero length
  explicit Wireframe(std::vector<Segment> segments);

  const std::vector<Segment>& segments() const { return segments_; }
  int num_segments() const { return static_cast<int>(segments_.size()); }
  double total_length() const;

 private:
  std::vector<Segment> segments_;
};

}  // namespace bestpick::mesh
