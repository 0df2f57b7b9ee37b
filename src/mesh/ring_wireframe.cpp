// The ring method of the automatic wire-frame: rotational parts (discs, rings, flanges, pulleys, nuts).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Eigenvalues>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "core/constants_internal.hpp"
#include "mesh/wireframe_methods_internal.hpp"

namespace bestpick::mesh::internal {

namespace {

constexpr int kSectors = 36;    // azimuth sectors of the rotation test
constexpr int kMeridians = 12;  // half-planes of the radial profile
constexpr int kRadii = 240;     // radii sampled across the profile

std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", 1000 * metres);
  return text;
}

// A unit vector ⊥ axis, fixed by the axis alone (as the sampling grid fixes its u0).
Eigen::Vector3d Reference(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d k = std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  return axis.cross(k).normalized();
}

// Points on the surface about `spacing` apart (every vertex, and a barycentric lattice on larger triangles).
std::vector<Eigen::Vector3d> SurfacePoints(const TriangleMesh& mesh, double spacing) {
  std::vector<Eigen::Vector3d> points;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::clamp(static_cast<int>(std::ceil(longest / spacing)), 1, 64);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) points.push_back(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
  }
  return points;
}

// The radial profile of a solid of revolution-like part: for each sampled radius, the material's extent along the
// axis in each meridian half-plane (even-odd crossings of the line r = const with the section).
struct Profile {
  double dr = 0;
  std::vector<double> radius;                             // kRadii samples, (i + 1/2)·dr
  std::vector<std::array<double, kMeridians>> thickness;  // material length along the axis
  std::vector<std::array<double, kMeridians>> middle;     // middle of the thickest material interval
};

Profile RadialProfile(const TriangleMesh& mesh, const RotationalFrame& frame) {
  Profile profile;
  profile.dr = frame.radius / kRadii;
  profile.radius.resize(kRadii);
  profile.thickness.assign(kRadii, {});
  profile.middle.assign(kRadii, {});
  for (int i = 0; i < kRadii; ++i) profile.radius[i] = (i + 0.5) * profile.dr;
  std::vector<std::vector<double>> crossings(kRadii);
  for (int k = 0; k < kMeridians; ++k) {
    const double psi = 2 * kPi * k / kMeridians + 1e-3;  // off the grid angles of a polygonal outline
    const Eigen::Vector3d d = std::cos(psi) * frame.u + std::sin(psi) * frame.v, n = frame.axis.cross(d);
    for (auto& c : crossings) c.clear();
    // The section of each triangle by the meridian plane, in (r, h), on the half-plane r >= 0.
    for (int f = 0; f < mesh.num_faces(); ++f) {
      std::array<Eigen::Vector3d, 3> q;
      std::array<double, 3> side;
      for (int c = 0; c < 3; ++c) {
        q[c] = mesh.corner(f, c) - frame.origin;
        side[c] = n.dot(q[c]);
      }
      Eigen::Vector2d ends[2];
      int found = 0;
      for (int c = 0; c < 3 && found < 2; ++c) {
        const int e = (c + 1) % 3;
        if ((side[c] >= 0) == (side[e] >= 0)) continue;
        const Eigen::Vector3d p = q[c] + (side[c] / (side[c] - side[e])) * (q[e] - q[c]);
        ends[found++] = Eigen::Vector2d(d.dot(p), frame.axis.dot(p));
      }
      if (found != 2) continue;
      const double r0 = std::min(ends[0].x(), ends[1].x()), r1 = std::max(ends[0].x(), ends[1].x());
      if (r1 < 0) continue;
      const int i0 = std::max(0, static_cast<int>(std::ceil(r0 / profile.dr - 0.5)));
      const int i1 = std::min(kRadii - 1, static_cast<int>(std::floor(r1 / profile.dr - 0.5)));
      for (int i = i0; i <= i1; ++i) {
        const double r = profile.radius[i];
        if (r < r0 || r >= r1) continue;  // half-open: a crossing at a shared end point counts once
        const double t = (r - ends[0].x()) / (ends[1].x() - ends[0].x());
        crossings[i].push_back(ends[0].y() + t * (ends[1].y() - ends[0].y()));
      }
    }
    for (int i = 0; i < kRadii; ++i) {
      auto& c = crossings[i];
      std::sort(c.begin(), c.end());
      double total = 0, best = 0, middle = 0;
      for (size_t m = 0; m + 1 < c.size(); m += 2) {
        total += c[m + 1] - c[m];
        if (c[m + 1] - c[m] > best) {
          best = c[m + 1] - c[m];
          middle = 0.5 * (c[m] + c[m + 1]);
        }
      }
      profile.thickness[i][k] = total;
      profile.middle[i][k] = middle;
    }
  }
  return profile;
}

double Median(std::array<double, kMeridians> values) {
  std::nth_element(values.begin(), values.begin() + kMeridians / 2, values.end());
  return values[kMeridians / 2];
}

// A radial band of material: [r0, r1] and the middle of the material there along the axis.
struct Annulus {
  double r0 = 0, r1 = 0, h = 0;
};

// Bands of the median profile, split where the thickness steps (a hub, a web, a rim).
std::vector<Annulus> Annuli(const Profile& profile, double height) {
  std::vector<double> t(kRadii), h(kRadii);
  for (int i = 0; i < kRadii; ++i) {
    t[i] = Median(profile.thickness[i]);
    h[i] = Median(profile.middle[i]);
  }
  std::vector<Annulus> annuli;
  const double solid = 1e-3 * height;
  for (int i = 0; i < kRadii;) {
    if (t[i] <= solid) {
      ++i;
      continue;
    }
    const int start = i;
    while (i + 1 < kRadii && t[i + 1] > solid && std::abs(t[i + 1] - t[i]) <= 0.25 * std::max(t[i + 1], t[i])) ++i;
    const double r0 = start == 0 ? 0.0 : profile.radius[start] - 0.5 * profile.dr;
    const double r1 = profile.radius[i] + 0.5 * profile.dr;
    annuli.push_back({r0, r1, h[(start + i) / 2]});
    ++i;
  }
  return annuli;
}

}  // namespace

std::optional<RotationalFrame> FindRotationalFrame(const TriangleMesh& solid, double tolerance) {
  const MassProperties mass = ComputeMassProperties(solid);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(mass.inertia);
  const Eigen::Vector3d moments = eigen.eigenvalues();  // ascending
  std::vector<Eigen::Vector3d> candidates;
  // The axis of rotation carries the moment that differs; the two about the other axes are equal.
  if (moments(1) - moments(0) <= 0.05 * moments(1)) candidates.push_back(eigen.eigenvectors().col(2));
  if (moments(2) - moments(1) <= 0.05 * moments(2)) candidates.push_back(eigen.eigenvectors().col(0));
  std::optional<RotationalFrame> best;
  const double size = solid.bounds().diagonal().norm();
  const std::vector<Eigen::Vector3d> points = SurfacePoints(solid, size / 120);
  for (Eigen::Vector3d axis : candidates) {
    // A sign of our own: the largest component positive, so that the frame does not depend on the solver.
    Eigen::Index largest = 0;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis(largest) < 0) axis = -axis;
    RotationalFrame f;
    f.axis = axis;
    f.origin = mass.center_of_mass;
    f.u = Reference(axis);
    f.v = axis.cross(f.u);
    std::array<double, kSectors> outer{};
    double h_min = 1e300, h_max = -1e300;
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d q = p - f.origin;
      const double x = q.dot(f.u), y = q.dot(f.v), r = std::hypot(x, y);
      const int sector = std::clamp(static_cast<int>((std::atan2(y, x) + kPi) / (2 * kPi) * kSectors), 0, kSectors - 1);
      outer[sector] = std::max(outer[sector], r);
      h_min = std::min(h_min, q.dot(axis));
      h_max = std::max(h_max, q.dot(axis));
    }
    const auto [lo, hi] = std::minmax_element(outer.begin(), outer.end());
    f.radius = *hi;
    f.height = h_max - h_min;
    f.variation = *hi > 0 ? (*hi - *lo) / *hi : 1.0;
    if (f.variation <= tolerance && (!best || f.variation < best->variation)) best = f;
  }
  return best;
}

std::vector<Segment> RingWireframe(const TriangleMesh& solid, const RotationalFrame& frame, double step,
                                   std::vector<std::string>* notes) {
  const Profile profile = RadialProfile(solid, frame);
  std::vector<Annulus> annuli = Annuli(profile, frame.height);
  // A band narrower than Δd has no room for a grasp of its own: its neighbours cover it.
  annuli.erase(std::remove_if(annuli.begin(), annuli.end(), [&](const Annulus& a) { return a.r1 - a.r0 < step; }),
               annuli.end());
  std::vector<Segment> segments;
  const auto at = [&](double r, double psi, double h) -> Eigen::Vector3d {
    return frame.origin + r * (std::cos(psi) * frame.u + std::sin(psi) * frame.v) + h * frame.axis;
  };
  std::string bands;
  for (const Annulus& a : annuli) {
    const double r = 0.5 * (a.r0 + a.r1), width = a.r1 - a.r0;
    bands += (bands.empty() ? "" : ", ") + Millimetres(a.r0) + "-" + Millimetres(a.r1);
    if (r < step) continue;  // a solid centre: the diameters below cover it
    // As many chords as keep each within a quarter of the band's width of the circle (at least 6), each long
    // enough for three grasp positions.
    int chords = 6;
    while (chords < 64 && r * (1 - std::cos(kPi / chords)) > 0.25 * width) ++chords;
    while (chords > 3 && 2 * r * std::sin(kPi / chords) < 2 * step) --chords;
    for (int c = 0; c < chords; ++c)
      segments.push_back({at(r, 2 * kPi * c / chords, a.h), at(r, 2 * kPi * (c + 1) / chords, a.h)});
  }
  if (!annuli.empty()) {
    // Diameters over the hub (the innermost band), through the axis: pinches across the hub or the whole part.
    const Annulus& hub = annuli.front();
    const double half = std::max(std::min(hub.r1, 0.5 * frame.radius), step);
    for (int c = 0; c < 3; ++c) {
      const double psi = kPi * c / 3;
      segments.push_back({at(half, psi + kPi, hub.h), at(half, psi, hub.h)});
    }
  }
  if (notes) notes->push_back("annuli (radius, mm): " + (bands.empty() ? std::string("none") : bands));
  return segments;
}

}  // namespace bestpick::mesh::internal
