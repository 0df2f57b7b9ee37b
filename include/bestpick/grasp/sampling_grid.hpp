#pragma once
/// \file
/// The (d, θ, φ) sampling grid of GRASP_GENERATOR along a wire-frame
/// (docs/concepts.md, "The offline stage: the grasp set"; docs/any-part.md, "The sampling grid and its mirror twins").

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
  bool operator==(const GridIndex& o) const { return segment == o.segment && m == o.m && k == o.k && j == o.j; }
  bool operator<(const GridIndex& o) const;
};

/// The grid over a wire-frame, closed under the mirror twin
/// (docs/any-part.md, "The sampling grid and its mirror twins"): with K = max(1, round(π / (2Δ))) for the nominal
/// angle step Δ, Δθ = Δφ = π / (2K), n_θ = 4K and n_φ = 2K + 1, so that θ = 0, π/2, π, 3π/2 and φ = π/2 lie on the
/// grid and every sample (m, k, j) has its twin (m, k + n_θ/2 mod n_θ, n_φ − 1 − j): the same plane Ψ_g and the
/// same contacts approached from the other side (pHg turned by π about its y axis). Samples are numbered
/// segment-major, then m, k, j (j fastest), so the canonical half of a position (k < n_θ/2) comes first.
/// The largest grid the constructor accepts: 50 million samples (about half a gigabyte of per-sample state and,
/// at ~20 µs a sample, a quarter of an hour on 2 cores). A step that would give more is a typing error.
inline constexpr std::int64_t kMaxGridSamples = 50'000'000;

class SamplingGrid {
 public:
  /// \param step Δd [m], > 0
  /// \param angle_step nominal Δ [rad], in (0, π] (Δd / r_avg, see docs/concepts.md, "Symbols"); the grid's steps
  ///        are π / (2K) as above
  /// \throws InputError on an empty wire-frame, a step that is not finite and > 0, or a grid of more than
  ///         kMaxGridSamples samples (naming the count and both steps)
  SamplingGrid(const mesh::Wireframe& wireframe, double step, double angle_step);
  /// The number of samples the grid of these steps would have, counted without building it (in doubles, so that
  /// it cannot overflow).
  static double CountSamples(const mesh::Wireframe& wireframe, double step, double angle_step);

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
  /// pHg of a sample: x = p(θ), z = a(θ, φ), y = z × x, origin A_i + d·e_i. The pose of a twin (k >= n_θ/2) is
  /// its canonical sample's with x and z negated exactly, so twins cut the part in bit-identical planes.
  Eigen::Isometry3d Pose(const GridIndex& index) const;
  /// The mirror twin (m, k + n_θ/2 mod n_θ, n_φ − 1 − j); Twin(Twin(i)) == i.
  GridIndex Twin(const GridIndex& index) const;
  /// Whether the sample is the canonical one of its twin pair (k < n_θ/2).
  bool IsCanonical(const GridIndex& index) const { return index.k < n_theta_ / 2; }
  /// The number of canonical samples, num_samples() / 2.
  std::int64_t num_canonical() const { return num_samples_ / 2; }
  /// The linear index of the c-th canonical sample (c in [0, num_canonical()), ascending with c).
  std::int64_t CanonicalSample(std::int64_t c) const;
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

/// r_avg (docs/concepts.md, "Symbols"): the area-weighted mean distance from the part's surface to the nearest
/// wire-frame segment (each triangle sampled at its centroid and at the midpoints between the centroid and its
/// corners).
double MeanSurfaceDistance(const mesh::TriangleMesh& mesh, const mesh::Wireframe& wireframe);

/// The grasp pose a grid sample with e = y would have near `pose`: the stencil step (dm, dk, dj) of a grasp known
/// only by its pose (docs/any-part.md, "Where the thesis leaves a choice"): ±Δd along y, ±Δθ about y, ±Δφ about
/// x, each through the grasp centre.
Eigen::Isometry3d StencilPose(const Eigen::Isometry3d& pose, int dm, int dk, int dj, double step, double delta_theta,
                              double delta_phi);

}  // namespace bestpick::grasp
