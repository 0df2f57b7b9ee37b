#include "bestpick/grasp/cross_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bestpick/core/error.hpp"

namespace bestpick::grasp {

namespace {

// Liang–Barsky clip of p + t·(q − p), t ∈ [0, 1], to the rectangle |x| <= hx, |y| <= hy.
bool ClipToRectangle(Eigen::Vector2d& p, Eigen::Vector2d& q, const Eigen::Vector2d& half) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = q - p;
  const double pk[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double qk[4] = {p.x() + half.x(), half.x() - p.x(), p.y() + half.y(), half.y() - p.y()};
  for (int i = 0; i < 4; ++i) {
    if (pk[i] == 0) {
      if (qk[i] < 0) return false;
      continue;
    }
    const double t = qk[i] / pk[i];
    if (pk[i] < 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const Eigen::Vector2d start = p + t0 * d, end = p + t1 * d;
  p = start;
  q = end;
  return true;
}

void AddUnique(std::vector<Contact>& contacts, const Contact& c) {
  for (const Contact& o : contacts) {
    if (o.side == c.side && (o.point_P - c.point_P).norm() <= 1e-9 && o.normal_P.dot(c.normal_P) >= 1 - 1e-9) return;
  }
  contacts.push_back(c);
}

}  // namespace

void ComputeCrossSection(const mesh::TriangleBvh& bvh, const Eigen::Isometry3d& X_PG,
                         const Eigen::Vector2d& half_extents, std::vector<SectionSegment>& out,
                         std::vector<int>& scratch) {
  const Eigen::Vector3d center = X_PG.translation(), n = X_PG.linear().col(2);
  bvh.TrianglesNearPlane(n, n.dot(center), center, half_extents.norm(), scratch);
  CutTriangles(bvh, scratch, X_PG, half_extents, out);
}

void CutTriangles(const mesh::TriangleBvh& bvh, const std::vector<int>& triangles, const Eigen::Isometry3d& X_PG,
                  const Eigen::Vector2d& half_extents, std::vector<SectionSegment>& out) {
  out.clear();
  const Eigen::Vector3d center = X_PG.translation();
  const Eigen::Vector3d x_axis = X_PG.linear().col(0), y_axis = X_PG.linear().col(1), n = X_PG.linear().col(2);
  for (const int t : triangles) {
    double d[3];
    for (int c = 0; c < 3; ++c) d[c] = n.dot(bvh.corner(t, c) - center);
    // A corner on the plane counts as above it: one rule for every triangle, so shared corners cut consistently.
    const bool above[3] = {d[0] >= 0, d[1] >= 0, d[2] >= 0};
    if (above[0] == above[1] && above[1] == above[2]) continue;
    Eigen::Vector3d ends[2];
    int found = 0;
    for (int c = 0; c < 3 && found < 2; ++c) {
      const int c2 = (c + 1) % 3;
      if (above[c] == above[c2]) continue;
      const double s = d[c] / (d[c] - d[c2]);
      ends[found++] = bvh.corner(t, c) + s * (bvh.corner(t, c2) - bvh.corner(t, c));
    }
    if (found != 2) continue;
    Eigen::Vector2d a((ends[0] - center).dot(x_axis), (ends[0] - center).dot(y_axis));
    Eigen::Vector2d b((ends[1] - center).dot(x_axis), (ends[1] - center).dot(y_axis));
    if (!ClipToRectangle(a, b, half_extents)) continue;
    const Eigen::Vector3d normal =
        (bvh.corner(t, 1) - bvh.corner(t, 0)).cross(bvh.corner(t, 2) - bvh.corner(t, 0)).normalized();
    if (!normal.allFinite()) continue;  // a degenerate triangle has no normal to push along
    out.push_back({a, b, normal, t});
  }
}

std::vector<Contact> ComputeContacts(const std::vector<SectionSegment>& section, const Eigen::Isometry3d& X_PG,
                                     const ContactOptions& options) {
  BESTPICK_CHECK_ARG(std::isfinite(options.epsilon) && options.epsilon >= 0,
                     "epsilon must be finite and >= 0 [m], got " + std::to_string(options.epsilon));
  BESTPICK_CHECK_ARG(std::isfinite(options.spacing) && options.spacing >= 0,
                     "contact spacing must be finite and >= 0 [m], got " + std::to_string(options.spacing));
  std::vector<Contact> contacts;
  if (section.empty()) return contacts;
  double x_min = section[0].a.x(), x_max = x_min;
  for (const auto& s : section) {
    x_min = std::min({x_min, s.a.x(), s.b.x()});
    x_max = std::max({x_max, s.a.x(), s.b.x()});
  }
  const Eigen::Vector3d center = X_PG.translation();
  const Eigen::Vector3d x_axis = X_PG.linear().col(0), y_axis = X_PG.linear().col(1);
  auto to_part = [&](const Eigen::Vector2d& p) -> Eigen::Vector3d { return center + p.x() * x_axis + p.y() * y_axis; };

  for (const int side : {+1, -1}) {
    // The band of x within ε of this side's extreme.
    const double lo = side > 0 ? x_max - options.epsilon : -std::numeric_limits<double>::infinity();
    const double hi = side > 0 ? std::numeric_limits<double>::infinity() : x_min + options.epsilon;
    for (const auto& s : section) {
      if (options.spacing == 0) {
        for (const Eigen::Vector2d* p : {&s.a, &s.b})
          if (p->x() >= lo && p->x() <= hi) AddUnique(contacts, {to_part(*p), s.normal_P, side});
        continue;
      }
      // The part of the piece inside the band, sampled at the centres of pieces about `spacing` long.
      const Eigen::Vector2d d = s.b - s.a;
      double t0 = 0, t1 = 1;
      if (d.x() != 0) {
        double ta = (lo - s.a.x()) / d.x(), tb = (hi - s.a.x()) / d.x();
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      } else if (s.a.x() < lo || s.a.x() > hi) {
        continue;
      }
      if (t0 > t1) continue;
      const double length = (t1 - t0) * d.norm();
      const int count = std::max(1, static_cast<int>(std::ceil(length / options.spacing - 1e-9)));
      for (int i = 0; i < count; ++i) {
        const double t = t0 + (t1 - t0) * (i + 0.5) / count;
        AddUnique(contacts, {to_part(s.a + t * d), s.normal_P, side});
      }
    }
  }
  return contacts;
}

}  // namespace bestpick::grasp
