#pragma once
/// \file
/// A wire-frame S_p (docs/concepts.md, "The offline stage: the grasp set"): straight segments A_i → B_i in the
/// part frame along which grasps are sampled.

#include <vector>

#include <Eigen/Core>

namespace bestpick::mesh {

/// One segment A → B [m], part frame.
struct Segment {
  Eigen::Vector3d a;
  Eigen::Vector3d b;
  double length() const { return (b - a).norm(); }
};

/// The most segments a wire-frame may have: every segment costs at least one grid position (n_θ·n_φ samples), and
/// the mean surface distance r_avg compares every one with the part's surface. A part needs tens to hundreds.
inline constexpr int kMaxWireframeSegments = 1000;
/// The largest end-point coordinate [m] (1 km): farther is a unit or frame error, and its length would overflow.
inline constexpr double kMaxWireframeCoordinate = 1e3;

/// An ordered list of segments, each of non-zero length with finite end points within kMaxWireframeCoordinate.
class Wireframe {
 public:
  Wireframe() = default;
  /// \throws InputError for more than kMaxWireframeSegments segments, or naming the first segment whose end points
  ///         are not finite or farther than kMaxWireframeCoordinate, or that has zero length
  explicit Wireframe(std::vector<Segment> segments);

  const std::vector<Segment>& segments() const { return segments_; }
  int num_segments() const { return static_cast<int>(segments_.size()); }
  double total_length() const;

 private:
  std::vector<Segment> segments_;
};

}  // namespace bestpick::mesh
