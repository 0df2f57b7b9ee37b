#include "bestpick/grasp/cross_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bestpick/core/error.hpp"
#include "contacts_internal.hpp"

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

}  // namespace

void internal::AddUniqueContact(std::vector<Contact>& contacts, const Contact& c) {
  for (const Contact& o : contacts) {
    if (o.side == c.side && (o.point_P - c.point_P).norm() <= 1e-9 && o.normal_P.dot(c.normal_P) >= 1 - 1e-9) return;
  }
  contacts.push_back(c);
}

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
          if (p->x() >= lo && p->x() <= hi) internal::AddUniqueContact(contacts, {to_part(*p), s.normal_P, side});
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
        if (options.hull_only && i > 0 && i < count - 1) continue;
        const double t = t0 + (t1 - t0) * (i + 0.5) / count;
        internal::AddUniqueContact(contacts, {to_part(s.a + t * d), s.normal_P, side});
      }
    }
  }
  return contacts;
}

namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Appends the corners of the convex hull of the group's points (Andrew's monotone chain; points on a hull edge
// are dropped, exactly: only a point that is inside or on the hull goes). The group holds one normal.
void AppendHullCorners(const std::vector<Contact>& contacts, const std::vector<int>& group, std::vector<Contact>& out) {
  const Eigen::Vector3d p0 = contacts[group[0]].point_P;
  int far = group[0];
  for (const int i : group)
    if ((contacts[i].point_P - p0).squaredNorm() > (contacts[far].point_P - p0).squaredNorm()) far = i;
  if (far == group[0]) {  // every point equal
    out.push_back(contacts[group[0]]);
    return;
  }
  const Eigen::Vector3d u = (contacts[far].point_P - p0).normalized();
  // The plane of the group: through p0, spanned by u and the direction of the point farthest from the line.
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (const int i : group) {
    const Eigen::Vector3d d = contacts[i].point_P - p0;
    const Eigen::Vector3d off = d - d.dot(u) * u;
    if (off.squaredNorm() > w.squaredNorm()) w = off;
  }
  const bool collinear = w.norm() <= 1e-12;
  const Eigen::Vector3d v = collinear ? Eigen::Vector3d::Zero() : Eigen::Vector3d(w.normalized());
  const Eigen::Vector3d m = u.cross(v);
  if (!collinear)
    for (const int i : group)
      if (std::abs(m.dot(contacts[i].point_P - p0)) > 1e-12) {  // not coplanar: keep the group whole
        for (const int j : group) out.push_back(contacts[j]);
        return;
      }
  std::vector<std::pair<Eigen::Vector2d, int>> points;
  for (const int i : group) {
    const Eigen::Vector3d d = contacts[i].point_P - p0;
    points.push_back({Eigen::Vector2d(d.dot(u), d.dot(v)), i});
  }
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.first.x() != b.first.x() ? a.first.x() < b.first.x() : a.first.y() < b.first.y();
  });
  if (collinear) {
    out.push_back(contacts[points.front().second]);
    if (points.back().first != points.front().first) out.push_back(contacts[points.back().second]);
    return;
  }
  std::vector<int> hull;  // indices into points
  for (int pass = 0; pass < 2; ++pass) {
    const size_t start = hull.size();
    for (int k = 0; k < static_cast<int>(points.size()); ++k) {
      const int i = pass == 0 ? k : static_cast<int>(points.size()) - 1 - k;
      while (hull.size() >= start + 2 &&
             Cross(points[hull[hull.size() - 2]].first, points[hull.back()].first, points[i].first) <= 0)
        hull.pop_back();
      hull.push_back(i);
    }
    hull.pop_back();  // the last point of each chain starts the other
  }
  for (const int i : hull) out.push_back(contacts[points[i].second]);
}

}  // namespace

const std::vector<Contact>& WrenchSpanningContacts(const std::vector<Contact>& contacts, std::vector<Contact>& out) {
  out.clear();
  std::vector<char> grouped(contacts.size(), 0);
  std::vector<int> group;
  for (size_t i = 0; i < contacts.size(); ++i) {
    if (grouped[i]) continue;
    group.clear();
    for (size_t j = i; j < contacts.size(); ++j)
      // Normals equal to rounding only: a larger tolerance would let a contact outside the group's hull go.
      if (!grouped[j] && (contacts[j].normal_P - contacts[i].normal_P).squaredNorm() <= 1e-24) {
        grouped[j] = 1;
        group.push_back(static_cast<int>(j));
      }
    if (group.size() <= 2) {
      for (const int j : group) out.push_back(contacts[j]);
    } else {
      AppendHullCorners(contacts, group, out);
    }
  }
  return out;
}

}  // namespace bestpick::grasp
