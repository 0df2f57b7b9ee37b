#include "bestpick/mesh/resting_poses.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "bestpick/core/error.hpp"
#include "convex_hull_internal.hpp"
#include "core/constants_internal.hpp"
#include "core/short_number_internal.hpp"

namespace bestpick::mesh {

namespace {

constexpr char kWhat[] = "resting poses";

std::string Format(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out.precision(6);
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

std::uint64_t EdgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

// A face of the hull: coplanar hull triangles merged, with its boundary polygon.
struct Face {
  std::vector<int> triangles;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward, unit
  double offset = 0;                                 // normal · x <= offset on the whole hull
  std::vector<int> corners;                          // polygon, counter-clockwise about normal
  std::vector<std::vector<int>> across;              // faces across edge corners[i] → corners[i + 1]
  double solid_angle = 0;
  double height = 0;
  double margin = 0;
  int worst_edge = -1;  // the edge the com projection lies farthest beyond (or nearest to)
};

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee, IEEE TBME 1983). |det| because
// the orientation of qhull's triangles is not fixed; from a point inside the hull every triangle faces it anyway.
double SolidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = std::abs(a.dot(b.cross(c)));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2 * std::atan2(numerator, denominator);
}

// Lexicographic (x, y, z).
bool LexLess(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

using Edges = std::unordered_map<std::uint64_t, std::array<int, 2>>;  // hull edge → its two triangles

Edges EdgeTriangles(const std::vector<internal::HullTriangle>& triangles) {
  Edges edges;
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      auto [it, inserted] = edges.try_emplace(EdgeKey(triangles[t].corners[k], triangles[t].corners[(k + 1) % 3]),
                                              std::array<int, 2>{t, -1});
      if (!inserted) {
        BESTPICK_DEMAND(it->second[1] < 0, "a convex hull edge with more than two triangles");
        it->second[1] = t;
      }
    }
  for (const auto& entry : edges) BESTPICK_DEMAND(entry.second[1] >= 0, "a convex hull edge with one triangle");
  return edges;
}

// Merges coplanar hull triangles into faces. The units are qhull's facets (the triangles that share one plane
// exactly, as "Qt" triangulated them), so that a facet is never split along a diagonal that depends on the input
// order. Each face grows from a seed facet over adjacent facets, comparing every candidate with the seed (not with
// its neighbour: a gently curved surface cannot chain into one face); seeds are taken largest first, in an order
// that depends only on the geometry. Fills face_of (triangle → face).
std::vector<Face> MergeCoplanar(const std::vector<internal::HullTriangle>& triangles, const Edges& edges,
                                const std::vector<Eigen::Vector3d>& points, const std::vector<double>& areas,
                                double angle, double tolerance, std::vector<int>& face_of) {
  const int num_triangles = static_cast<int>(triangles.size());
  auto plane = [&](int t) {
    const auto& n = triangles[t].normal;
    return std::array<double, 4>{n.x(), n.y(), n.z(), triangles[t].offset};
  };
  std::vector<int> by_plane(num_triangles);
  std::iota(by_plane.begin(), by_plane.end(), 0);
  std::stable_sort(by_plane.begin(), by_plane.end(), [&](int a, int b) { return plane(a) < plane(b); });
  std::vector<int> facet_of(num_triangles);
  std::vector<std::vector<int>> facets;  // triangles, ascending
  for (size_t i = 0; i < by_plane.size(); ++i) {
    if (i == 0 || plane(by_plane[i]) != plane(by_plane[i - 1])) facets.emplace_back();
    facet_of[by_plane[i]] = static_cast<int>(facets.size()) - 1;
    facets.back().push_back(by_plane[i]);
  }
  const int num_facets = static_cast<int>(facets.size());
  std::vector<double> facet_area(num_facets, 0.0);
  double total_area = 0;
  for (int t = 0; t < num_triangles; ++t) {
    facet_area[facet_of[t]] += areas[t];
    total_area += areas[t];
  }
  // Seeds: area descending (equal within 1e-9 of the hull's area: rounding), then by plane; the facets are already
  // in plane order.
  std::vector<int> seeds(num_facets);
  std::iota(seeds.begin(), seeds.end(), 0);
  std::stable_sort(seeds.begin(), seeds.end(), [&](int a, int b) {
    return std::llround(facet_area[a] / total_area * 1e9) > std::llround(facet_area[b] / total_area * 1e9);
  });

  std::vector<int> face_of_facet(num_facets, -1);
  std::vector<Face> faces;
  for (int seed : seeds) {
    if (face_of_facet[seed] >= 0) continue;
    const int f = static_cast<int>(faces.size());
    const Eigen::Vector3d& n0 = triangles[facets[seed].front()].normal;
    const double offset0 = triangles[facets[seed].front()].offset;
    auto joins = [&](int g) {
      const Eigen::Vector3d& n = triangles[facets[g].front()].normal;
      if (std::atan2(n0.cross(n).norm(), n0.dot(n)) > angle) return false;
      for (int t : facets[g])
        for (int c : triangles[t].corners)
          if (std::abs(n0.dot(points[c]) - offset0) > tolerance) return false;
      return true;
    };
    Face face;
    std::vector<int> queue{seed};
    face_of_facet[seed] = f;
    for (size_t head = 0; head < queue.size(); ++head)
      for (int t : facets[queue[head]]) {
        face.triangles.push_back(t);
        for (int k = 0; k < 3; ++k) {
          const auto& pair = edges.at(EdgeKey(triangles[t].corners[k], triangles[t].corners[(k + 1) % 3]));
          const int g = facet_of[pair[0] == t ? pair[1] : pair[0]];
          if (face_of_facet[g] >= 0 || !joins(g)) continue;
          face_of_facet[g] = f;
          queue.push_back(g);
        }
      }
    std::sort(face.triangles.begin(), face.triangles.end());
    faces.push_back(std::move(face));
  }
  face_of.assign(num_triangles, -1);
  for (int t = 0; t < num_triangles; ++t) face_of[t] = face_of_facet[facet_of[t]];
  return faces;
}

// Walks the face's boundary edges (those whose other triangle lies in another face) into one closed polygon.
void TraceBoundary(int f, const std::vector<internal::HullTriangle>& triangles, const std::vector<int>& face_of,
                   const Edges& edges, const std::vector<Eigen::Vector3d>& points, Face& face) {
  std::unordered_map<int, std::vector<int>> next;  // boundary vertex → its boundary neighbours
  std::unordered_map<std::uint64_t, int> neighbour_face;
  for (int t : face.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[t].corners[k], b = triangles[t].corners[(k + 1) % 3];
      const auto& pair = edges.at(EdgeKey(a, b));
      const int other = pair[0] == t ? pair[1] : pair[0];
      if (face_of[other] == f) continue;
      next[a].push_back(b);
      next[b].push_back(a);
      neighbour_face[EdgeKey(a, b)] = face_of[other];
    }
  BESTPICK_DEMAND(!next.empty(), "a hull face without boundary");
  int start = next.begin()->first;
  for (const auto& entry : next) start = std::min(start, entry.first);  // a fixed start: the map's order is not
  std::vector<int> loop{start};
  int previous = -1, current = start;
  while (true) {
    const auto& around = next.at(current);
    BESTPICK_DEMAND(around.size() == 2, "a hull face whose boundary is not a simple polygon");
    const int step = around[0] != previous ? around[0] : around[1];
    if (step == start) break;
    BESTPICK_DEMAND(loop.size() < next.size(), "a hull face whose boundary is not one loop");
    loop.push_back(step);
    previous = current;
    current = step;
  }
  BESTPICK_DEMAND(loop.size() == next.size(), "a hull face whose boundary is not one loop");

  // Newell's area vector tells the loop's turning sense.
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < loop.size(); ++i) area += points[loop[i]].cross(points[loop[(i + 1) % loop.size()]]);
  if (area.dot(face.normal) < 0) std::reverse(loop.begin() + 1, loop.end());
  face.corners = loop;
  face.across.clear();
  for (size_t i = 0; i < loop.size(); ++i)
    face.across.push_back({neighbour_face.at(EdgeKey(loop[i], loop[(i + 1) % loop.size()]))});
}

// Drops corners within `tolerance` of the line through their neighbours (vertices that only subdivide an edge),
// so that margins and toppling see the polygon's true edges. A merged edge keeps the faces across all its parts.
void DropCollinearCorners(const std::vector<Eigen::Vector3d>& points, double tolerance, Face& face) {
  bool changed = true;
  while (changed && face.corners.size() > 3) {
    changed = false;
    for (size_t i = 0; i < face.corners.size() && face.corners.size() > 3; ++i) {
      const size_t n = face.corners.size(), prev = (i + n - 1) % n, next = (i + 1) % n;
      const Eigen::Vector3d& a = points[face.corners[prev]];
      const Eigen::Vector3d& b = points[face.corners[i]];
      const Eigen::Vector3d& c = points[face.corners[next]];
      const Eigen::Vector3d chord = c - a;
      if (!((b - a).cross(chord).norm() <= tolerance * chord.norm())) continue;
      auto& merged = face.across[prev];
      merged.insert(merged.end(), face.across[i].begin(), face.across[i].end());
      face.corners.erase(face.corners.begin() + i);
      face.across.erase(face.across.begin() + i);
      changed = true;
    }
  }
  for (auto& faces : face.across) {
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  }
}

// X_TP by the rule documented with RestingPose::X_TP.
Eigen::Isometry3d TablePose(const Eigen::Vector3d& down, const Eigen::Vector3d& com, double height) {
  const Eigen::Vector3d z = -down;
  const Eigen::Vector3d k = std::abs(down.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (k - k.dot(z) * z).normalized();
  Eigen::Matrix3d R_PT;
  R_PT << x, z.cross(x), z;
  Eigen::Isometry3d X_TP = Eigen::Isometry3d::Identity();
  X_TP.linear() = R_PT.transpose();
  X_TP.translation() = Eigen::Vector3d(0, 0, height) - R_PT.transpose() * com;
  return X_TP;
}

std::int64_t Quantize(double value) { return std::llround(value * 1e9); }

}  // namespace

std::vector<RestingPose> ComputeRestingPoses(const TriangleMesh& mesh, const Eigen::Vector3d& center_of_mass,
                                             const RestingPoseOptions& options) {
  const double angle = options.coplanar_angle;
  if (!(std::isfinite(angle) && angle >= 1e-6 && angle <= 0.01))
    throw InputError(std::string(kWhat) + ": the coplanar angle must be in [1e-6, 0.01] rad, got " +
                     bestpick::internal::ShortNumber(angle));
  if (mesh.empty()) throw InputError(std::string(kWhat) + ": the mesh has no triangles");
  if (!center_of_mass.allFinite())
    throw InputError(std::string(kWhat) + ": the centre of mass must be finite, got " + Format(center_of_mass));

  const std::vector<Eigen::Vector3d> points = mesh.referenced_vertices();
  const double size = mesh.bounds().diagonal().norm();
  const double tolerance = 1e-6 * size;  // planes and collinear corners
  const double strict = 1e-9 * size;     // "strictly inside": beyond rounding

  const std::vector<internal::HullTriangle> triangles = internal::ConvexHullTriangles(points, kWhat);
  const int num_triangles = static_cast<int>(triangles.size());
  std::vector<double> areas(num_triangles);
  double volume = 0, min_height = std::numeric_limits<double>::infinity();
  for (int t = 0; t < num_triangles; ++t) {
    const auto& c = triangles[t].corners;
    areas[t] = 0.5 * (points[c[1]] - points[c[0]]).cross(points[c[2]] - points[c[0]]).norm();
    const double height = triangles[t].offset - triangles[t].normal.dot(center_of_mass);
    volume += areas[t] * height / 3;  // pyramids from the com: the hull's volume wherever the com lies
    min_height = std::min(min_height, height);
  }
  if (!(volume > 1e-12 * size * size * size))
    throw InputError(std::string(kWhat) + ": the part is flat (its convex hull has no volume), expected a solid");
  if (!(min_height > strict))
    throw InputError(std::string(kWhat) + ": the centre of mass " + Format(center_of_mass) +
                     " [m] lies outside the part's convex hull or on its boundary, expected a point inside the part");

  const Edges edges = EdgeTriangles(triangles);
  std::vector<int> face_of;
  std::vector<Face> faces = MergeCoplanar(triangles, edges, points, areas, angle, tolerance, face_of);

  std::vector<int> hull_vertices;
  for (const auto& t : triangles) hull_vertices.insert(hull_vertices.end(), t.corners.begin(), t.corners.end());
  std::sort(hull_vertices.begin(), hull_vertices.end());
  hull_vertices.erase(std::unique(hull_vertices.begin(), hull_vertices.end()), hull_vertices.end());

  const int num_faces = static_cast<int>(faces.size());
  double total_angle = 0;
  for (int f = 0; f < num_faces; ++f) {
    Face& face = faces[f];
    for (int t : face.triangles) face.normal += areas[t] * triangles[t].normal;
    face.normal =
        face.normal.norm() > 0 ? Eigen::Vector3d(face.normal.normalized()) : triangles[face.triangles.front()].normal;
    // The supporting plane along the averaged normal: the whole hull lies on its inner side.
    face.offset = -std::numeric_limits<double>::infinity();
    for (int v : hull_vertices) face.offset = std::max(face.offset, face.normal.dot(points[v]));
    TraceBoundary(f, triangles, face_of, edges, points, face);
    DropCollinearCorners(points, tolerance, face);

    for (int t : face.triangles) {
      const auto& c = triangles[t].corners;
      face.solid_angle +=
          SolidAngle(points[c[0]] - center_of_mass, points[c[1]] - center_of_mass, points[c[2]] - center_of_mass);
    }
    total_angle += face.solid_angle;

    face.height = face.offset - face.normal.dot(center_of_mass);
    const Eigen::Vector3d foot = center_of_mass + face.height * face.normal;
    face.margin = std::numeric_limits<double>::infinity();
    const size_t n = face.corners.size();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = points[face.corners[i]];
      const Eigen::Vector3d inward = face.normal.cross(points[face.corners[(i + 1) % n]] - a).normalized();
      const double distance = inward.dot(foot - a);
      if (distance < face.margin) {
        face.margin = distance;
        face.worst_edge = static_cast<int>(i);
      }
    }
  }
  BESTPICK_DEMAND(std::abs(total_angle - 4 * kPi) < 1e-6 * 4 * kPi,
                  "the hull's solid angles sum to " + std::to_string(total_angle) + ", not 4π");

  // Toppling: roll over the worst edge onto the face across it (of several, the one the roll reaches first: the
  // smallest rotation, i.e. the normal nearest this face's). In exact arithmetic the com height strictly decreases
  // at each roll. Merged near-coplanar faces and rounding can break that when the com lies over an edge (two faces
  // that each roll onto the other), so a roll goes only to a lower face: every chain ends, within num_faces rolls.
  // A face no roll leaves is where the part rests, balanced on that edge to rounding (its margin is taken as 0).
  auto stable = [&](int f) { return faces[f].margin > strict; };
  std::vector<char> rests(num_faces, 0);
  std::vector<double> probability(num_faces, 0.0);
  for (int f = 0; f < num_faces; ++f) {
    int current = f;
    while (!stable(current)) {
      const Face& face = faces[current];
      int next = -1;
      double best = -2;
      for (int g : face.across[face.worst_edge]) {
        const double alignment = face.normal.dot(faces[g].normal);
        if (faces[g].height < face.height && alignment > best) {
          best = alignment;
          next = g;
        }
      }
      if (next < 0) break;
      current = next;
    }
    rests[current] = 1;
    probability[current] += faces[f].solid_angle / total_angle;
  }

  std::vector<RestingPose> poses;
  for (int f = 0; f < num_faces; ++f) {
    if (!rests[f]) continue;
    const Face& face = faces[f];
    RestingPose pose;
    pose.down_P = face.normal;
    pose.height = face.height;
    pose.probability = probability[f];
    pose.margin = std::max(face.margin, 0.0);
    size_t first = 0;
    for (size_t i = 1; i < face.corners.size(); ++i)
      if (LexLess(points[face.corners[i]], points[face.corners[first]])) first = i;
    for (size_t i = 0; i < face.corners.size(); ++i)
      pose.support_P.push_back(points[face.corners[(first + i) % face.corners.size()]]);
    pose.X_TP = TablePose(face.normal, center_of_mass, face.height);
    poses.push_back(std::move(pose));
  }
  auto key = [](const RestingPose& p) {
    return std::make_tuple(-Quantize(p.probability), Quantize(p.down_P.z()), Quantize(p.down_P.y()),
                           Quantize(p.down_P.x()));
  };
  std::stable_sort(poses.begin(), poses.end(),
                   [&](const RestingPose& a, const RestingPose& b) { return key(a) < key(b); });
  return poses;
}

}  // namespace bestpick::mesh
