#include "bestpick/grasp/sampling_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>

#include "bestpick/core/error.hpp"
#include "core/constants_internal.hpp"

namespace bestpick::grasp {

namespace {

double SegmentDistance(const Eigen::Vector3d& p, const mesh::Segment& s) {
  const Eigen::Vector3d ab = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (s.a + t * ab - p).norm();
}

int QuarterSteps(double angle_step) { return std::max(1, static_cast<int>(std::lround(kPi / (2 * angle_step)))); }
}  // namespace

double SamplingGrid::CountSamples(const mesh::Wireframe& wireframe, double step, double angle_step) {
  const double quarter = std::max(1.0, std::round(kPi / (2 * angle_step)));
  double positions = 0;
  for (const mesh::Segment& s : wireframe.segments()) positions += std::floor(s.length() / step * (1 + 1e-12)) + 1;
  return positions * (4 * quarter) * (2 * quarter + 1);
}

bool GridIndex::operator<(const GridIndex& o) const {
  return std::tie(segment, m, k, j) < std::tie(o.segment, o.m, o.k, o.j);
}

SamplingGrid::SamplingGrid(const mesh::Wireframe& wireframe, double step, double angle_step) {
  BESTPICK_CHECK_ARG(wireframe.num_segments() > 0, "the wire-frame has no segments");
  BESTPICK_CHECK_ARG(std::isfinite(step) && step > 0,
                     "step (Δd) must be finite and > 0 [m], got " + std::to_string(step));
  BESTPICK_CHECK_ARG(std::isfinite(angle_step) && angle_step > 0 && angle_step <= kPi,
                     "angle step must be finite and in (0, π] [rad], got " + std::to_string(angle_step));
  step_ = step;
  // Counted in doubles first: a tiny step would overflow the integer counts below and exhaust memory.
  const double count = CountSamples(wireframe, step, angle_step);
  if (!(count <= static_cast<double>(kMaxGridSamples))) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the grid would have %.3g samples, more than the limit of %lld: choose a larger step "
                  "(Δd = %.4g mm now) or angle step (%.4g rad now)",
                  count, static_cast<long long>(kMaxGridSamples), 1000 * step, angle_step);
    throw InputError(text);
  }
  // K quarter-turn steps: n_θ = 4K is even (the twin's θ + π is on the grid) and n_φ − 1 = 2K (φ = π/2 is too).
  const int quarter = QuarterSteps(angle_step);
  n_theta_ = 4 * quarter;
  n_phi_ = 2 * quarter + 1;
  delta_theta_ = delta_phi_ = kPi / (2 * quarter);
  const std::int64_t per_position = static_cast<std::int64_t>(n_theta_) * n_phi_;
  for (const mesh::Segment& s : wireframe.segments()) {
    SegmentFrame f;
    f.a = s.a;
    f.e = (s.b - s.a) / s.length();
    // A fixed reference u0 ⊥ e makes the grid reproducible: e × z, or e × x when e is near z.
    const Eigen::Vector3d reference = std::abs(f.e.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    f.u0 = f.e.cross(reference).normalized();
    // A hair of tolerance so that a length that is a multiple of Δd keeps its last position despite rounding.
    f.num_positions = static_cast<int>(std::floor(s.length() / step * (1 + 1e-12))) + 1;
    f.first_sample = num_samples_;
    num_samples_ += f.num_positions * per_position;
    segments_.push_back(f);
  }
}

std::int64_t SamplingGrid::Linear(const GridIndex& i) const {
  const SegmentFrame& f = segments_.at(i.segment);
  return f.first_sample + (static_cast<std::int64_t>(i.m) * n_theta_ + i.k) * n_phi_ + i.j;
}

GridIndex SamplingGrid::Index(std::int64_t linear) const {
  BESTPICK_DEMAND(linear >= 0 && linear < num_samples_, "sample index out of range");
  int segment = num_segments() - 1;
  while (segments_[segment].first_sample > linear) --segment;
  std::int64_t rest = linear - segments_[segment].first_sample;
  GridIndex i;
  i.segment = segment;
  i.j = static_cast<int>(rest % n_phi_);
  rest /= n_phi_;
  i.k = static_cast<int>(rest % n_theta_);
  i.m = static_cast<int>(rest / n_theta_);
  return i;
}

std::int64_t SamplingGrid::CanonicalSample(std::int64_t c) const {
  BESTPICK_DEMAND(c >= 0 && c < num_canonical(), "canonical sample index out of range");
  // Each position holds n_θ·n_φ samples, its canonical half (k < n_θ/2) first and contiguous.
  const std::int64_t half = static_cast<std::int64_t>(n_theta_ / 2) * n_phi_;
  return (c / half) * (2 * half) + c % half;
}

GridIndex SamplingGrid::Twin(const GridIndex& i) const {
  GridIndex t = i;
  t.k = (i.k + n_theta_ / 2) % n_theta_;
  t.j = n_phi_ - 1 - i.j;
  return t;
}

Eigen::Isometry3d SamplingGrid::Pose(const GridIndex& i) const {
  if (!IsCanonical(i)) {
    // Exactly the canonical pose turned by π about y: p → −p, a → −a (θ + π, π − φ).
    Eigen::Isometry3d pose = Pose(Twin(i));
    pose.linear().col(0) = -pose.linear().col(0);
    pose.linear().col(2) = -pose.linear().col(2);
    return pose;
  }
  const SegmentFrame& f = segments_.at(i.segment);
  const double theta = i.k * delta_theta_, phi = i.j * delta_phi_;
  const Eigen::Vector3d p = std::cos(theta) * f.u0 + std::sin(theta) * f.e.cross(f.u0);
  const Eigen::Vector3d a = std::cos(phi) * f.e + std::sin(phi) * p.cross(f.e);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = p;
  pose.linear().col(1) = a.cross(p);
  pose.linear().col(2) = a;
  pose.translation() = f.a + (i.m * step_) * f.e;
  return pose;
}

std::optional<GridIndex> SamplingGrid::Neighbour(const GridIndex& i, int dm, int dk, int dj) const {
  GridIndex n = i;
  n.m += dm;
  n.j += dj;
  if (n.m < 0 || n.m >= segments_.at(i.segment).num_positions || n.j < 0 || n.j >= n_phi_) return std::nullopt;
  n.k = ((i.k + dk) % n_theta_ + n_theta_) % n_theta_;
  return n;
}

double MeanSurfaceDistance(const mesh::TriangleMesh& mesh, const mesh::Wireframe& wireframe) {
  BESTPICK_CHECK_ARG(!mesh.empty(), "the mesh has no triangles");
  BESTPICK_CHECK_ARG(wireframe.num_segments() > 0, "the wire-frame has no segments");
  double weighted = 0, area = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double a = mesh.face_area(f);
    if (a == 0) continue;
    const Eigen::Vector3d centroid = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
    const Eigen::Vector3d samples[4] = {centroid, 0.5 * (centroid + mesh.corner(f, 0)),
                                        0.5 * (centroid + mesh.corner(f, 1)), 0.5 * (centroid + mesh.corner(f, 2))};
    double sum = 0;
    for (const auto& p : samples) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& s : wireframe.segments()) nearest = std::min(nearest, SegmentDistance(p, s));
      sum += nearest;
    }
    weighted += a * sum / 4;
    area += a;
  }
  BESTPICK_CHECK_ARG(area > 0, "the mesh has no surface area");
  return weighted / area;
}

Eigen::Isometry3d StencilPose(const Eigen::Isometry3d& pose, int dm, int dk, int dj, double step, double delta_theta,
                              double delta_phi) {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  local.translation() = Eigen::Vector3d(0, dm * step, 0);
  local.rotate(Eigen::AngleAxisd(dk * delta_theta, Eigen::Vector3d::UnitY()));
  local.rotate(Eigen::AngleAxisd(dj * delta_phi, Eigen::Vector3d::UnitX()));
  return pose * local;
}

}  // namespace bestpick::grasp
