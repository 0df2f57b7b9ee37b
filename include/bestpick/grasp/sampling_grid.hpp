#pragma once
/// \file
/// The (d, θ, φ) sampling grid of GRASP_GENERATOR along a wire-frame (DESIGN §4).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/mesh/wireframe.hpp"

namespace bestpick::grasp {

/// Where a sample lies on the grid: segment i, position m (d = m·Δd), pinch angle k (θ = k·Δθ, periodic) and
/// approach angle j (φ = j·Δφ, both ends included).
struct GridIndex {
  int segment = 0;
  int m = 0;
  int k = 0;
  int j = 0;
  bool operator==(const GridIndex& o) const {
    return segment == o.segment && m == o.m && k == o.k && j == o.j;
  }
  bool operator<(const GridIndex& o) const;
};

/// The grid over a wire-frame. Samples are numbered segment-major, then m, k, j (j fastest).
class SamplingGrid {
 public:
  /// \param step Δd [m], > 0
  /// \param angle_step nominal Δθ = Δφ [rad], > 0 (DESIGN §4: Δd / r_avg); n_θ and n_φ are rounded so that the
  ///        steps divide 2π and π exactly
  /// \throws InputError on an empty wire-frame or a step that is not finite and > 0
  SamplingGrid(const mesh::Wireframe& wireframe, double step, double angle_step);

  int num_segments() const { return static_cast<int>(segments_.size()); }
  /// Positions along segment i: ⌊L_i/Δd⌋ + 1.
  int num_positions(int segment) const { return segments_[segment].num_positions; }
  int n_theta() const { return n_theta_; }
  int n_phi() const { return n_phi_; }
  double step() const { return step_; }
  double delta_theta() const { return delta_theta_; }
  double delta_phi() const { return delta_phi_; }
  std::int64_t num_samples() const { return num_samples_; }

  std::int64_t Linear(const GridIndex& index) const;
  GridIndex Index(std::int64_t linear) const;
  /// pHg of a sample: x = p(θ), z = a(θ, φ), y = z × x, origin A_i + d·e_i.
  Eigen::Isometry3d Pose(const GridIndex& index) const;
  /// The neighbour at (m + dm, k + dk mod n_θ, j + dj), or nothing when m or j leaves its range (no wrap).
  std::optional<GridIndex> Neighbour(const GridIndex& index, int dm, int dk, int dj) const;

 private:
  struct SegmentFrame {
    Eigen::Vector3d a, e, u0;
    int num_positions = 0;
    std::int64_t first_sample = 0;
  };
  std::vector<SegmentFrame> segments_;
  double step_ = 0, delta_theta_ = 0, delta_phi_ = 0;
  int n_theta_ = 0, n_phi_ = 0;
  std::int64_t num_samples_ = 0;
};

/// r_avg of DESIGN §4: the area-weighted mean distance from the part's surface to the nearest wire-frame segment
/// (each triangle sampled at its centroid and at the midpoints between the centroid and its corners).
double MeanSurfaceDistance(const mesh::TriangleMesh& mesh, const mesh::Wireframe& wireframe);

/// The grasp pose a grid sample with e = y would have near `pose`: the stencil step (dm, dk, dj) of a grasp known
/// only by its pose (DESIGN §4): ±Δd along y, ±Δθ about y, ±Δφ about x, each through the grasp centre.
Eigen::Isometry3d StencilPose(const Eigen::Isometry3d& pose, int dm, int dk, int dj, double step, double delta_theta,
                              double delta_phi);

}  // namespace bestpick::grasp
