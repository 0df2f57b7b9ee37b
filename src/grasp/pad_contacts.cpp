#include "bestpick/grasp/pad_contacts.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "bestpick/core/error.hpp"
#include "contacts_internal.hpp"

namespace bestpick::grasp {

namespace {

// A convex polygon of at most 3 + 7 corners: a triangle clipped by the six faces of the footprint and the band.
struct Polygon {
  std::array<Eigen::Vector3d, 12> corner;
  int size = 0;
};

// Sutherland–Hodgman step: the part of `in` where sign·x[axis] <= limit.
void Clip(const Polygon& in, int axis, double sign, double limit, Polygon& out) {
  out.size = 0;
  for (int i = 0; i < in.size; ++i) {
    const Eigen::Vector3d& a = in.corner[i];
    const Eigen::Vector3d& b = in.corner[(i + 1) % in.size];
    const double da = sign * a[axis] - limit, db = sign * b[axis] - limit;
    if (da <= 0) out.corner[out.size++] = a;
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.corner[out.size++] = a + (da / (da - db)) * (b - a);
  }
}

// Faces whose normals lie within 25° of a cone's first normal share the cone (one patch of a curved surface).
constexpr double kClusterCosine = 0.90630778703664994;  // cos 25°

// A cone of face normals of one pad's patch and its support points: deepest, then along y+z, y−z, −y+z, −y−z.
struct Cluster {
  Eigen::Vector3d seed;
  std::array<double, 5> best;
  std::array<Contact, 5> chosen;
};

}  // namespace

std::vector<Contact> ComputePadContacts(const mesh::TriangleBvh& bvh, const Eigen::Isometry3d& X_PG,
                                        const PadFootprint& pad, double epsilon, std::vector<int>& scratch) {
  BESTPICK_CHECK_ARG(std::isfinite(epsilon) && epsilon >= 0,
                     "epsilon must be finite and >= 0 [m], got " + std::to_string(epsilon));
  BESTPICK_CHECK_ARG(pad.half_width > 0 && pad.half_pad_width > 0 && pad.z_min < pad.z_max,
                     "the pad footprint must have a positive width, pad width and length");
  const Eigen::Matrix3d R = X_PG.linear();
  const Eigen::Vector3d origin = X_PG.translation();
  const Eigen::Vector3d half(pad.half_width, pad.half_pad_width, 0.5 * (pad.z_max - pad.z_min));
  const Eigen::Vector3d center = X_PG * Eigen::Vector3d(0, 0, 0.5 * (pad.z_min + pad.z_max));
  const Eigen::Vector3d reach = R.cwiseAbs() * half;
  bvh.TrianglesInBox(Eigen::AlignedBox3d(center - reach, center + reach), scratch);

  // Each triangle clipped to the footprint, in the gripper frame.
  std::vector<Polygon> pieces;
  std::vector<int> piece_triangle;
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  Polygon a, b;
  for (const int t : scratch) {
    a.size = 3;
    for (int c = 0; c < 3; ++c) a.corner[c] = R.transpose() * (bvh.corner(t, c) - origin);
    Clip(a, 0, +1, pad.half_width, b);
    Clip(b, 0, -1, pad.half_width, a);
    Clip(a, 1, +1, pad.half_pad_width, b);
    Clip(b, 1, -1, pad.half_pad_width, a);
    Clip(a, 2, +1, pad.z_max, b);
    Clip(b, 2, -1, -pad.z_min, a);
    if (a.size < 3) continue;
    for (int i = 0; i < a.size; ++i) {
      x_min = std::min(x_min, a.corner[i].x());
      x_max = std::max(x_max, a.corner[i].x());
    }
    pieces.push_back(a);
    piece_triangle.push_back(t);
  }

  std::vector<Contact> contacts;
  for (const int side : {+1, -1}) {
    // The band within ε of this side's extreme: side·x >= side·extreme − ε.
    const double limit = side > 0 ? -(x_max - epsilon) : x_min + epsilon;
    // The patch, by the faces' normals in cones of 25°, each cone by its support points: its deepest corner (along
    // ±x) and its extremes in the four diagonal directions of the pad's plane (y ± z; the first found on a tie).
    std::vector<Cluster> clusters;
    for (size_t p = 0; p < pieces.size(); ++p) {
      Clip(pieces[p], 0, -side, limit, b);
      if (b.size == 0) continue;
      const int t = piece_triangle[p];
      const Eigen::Vector3d normal =
          (bvh.corner(t, 1) - bvh.corner(t, 0)).cross(bvh.corner(t, 2) - bvh.corner(t, 0)).normalized();
      if (!normal.allFinite()) continue;  // a degenerate triangle has no normal to push along
      Cluster* cluster = nullptr;
      for (Cluster& c : clusters)
        if (c.seed.dot(normal) >= kClusterCosine) {
          cluster = &c;
          break;
        }
      if (!cluster) {
        clusters.push_back({normal, {}, {}});
        clusters.back().best.fill(-std::numeric_limits<double>::infinity());
        cluster = &clusters.back();
      }
      for (int i = 0; i < b.size; ++i) {
        const Eigen::Vector3d& q = b.corner[i];
        const std::array<double, 5> score = {side * q.x(), q.y() + q.z(), q.y() - q.z(), -q.y() + q.z(),
                                             -q.y() - q.z()};
        for (int k = 0; k < 5; ++k)
          if (score[k] > cluster->best[k]) {
            cluster->best[k] = score[k];
            cluster->chosen[k] = {X_PG * q, normal, side};
          }
      }
    }
    for (const Cluster& c : clusters)
      for (const Contact& contact : c.chosen) internal::AddUniqueContact(contacts, contact);
  }
  return contacts;
}

}  // namespace bestpick::grasp
