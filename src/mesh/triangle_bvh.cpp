#include "bestpick/mesh/triangle_bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "bestpick/core/error.hpp"

namespace bestpick::mesh {

namespace {
constexpr int kLeafSize = 4;
}

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  BESTPICK_CHECK_ARG(!mesh.empty(), "a BVH needs a mesh with triangles");
  const int n = mesh.num_faces();
  corners_.resize(n);
  boxes_.resize(n);
  centroids_.resize(n);
  order_.resize(n);
  for (int t = 0; t < n; ++t) {
    Eigen::AlignedBox3d box;
    for (int c = 0; c < 3; ++c) {
      corners_[t][c] = mesh.corner(t, c);
      box.extend(corners_[t][c]);
    }
    boxes_[t] = box;
    centroids_[t] = (corners_[t][0] + corners_[t][1] + corners_[t][2]) / 3.0;
    order_[t] = t;
  }
  nodes_.reserve(2 * (n / kLeafSize + 1));
  nodes_.emplace_back();
  Build(0, 0, n, 0);
  for (const Node& node : nodes_) {
    node_center_.push_back(node.box.center());
    node_half_.push_back(node.box.sizes() / 2);
  }
  for (const auto& box : boxes_) {
    triangle_center_.push_back(box.center());
    triangle_half_.push_back(box.sizes() / 2);
  }
}

// Median split along the longest axis of the centroids' box; node 0 is the root, children are stored in pairs.
void TriangleBvh::Build(int index, int begin, int end, int depth) {
  Eigen::AlignedBox3d box, centroid_box;
  for (int i = begin; i < end; ++i) {
    box.extend(boxes_[order_[i]]);
    centroid_box.extend(centroids_[order_[i]]);
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafSize || depth >= 60) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return;
  }
  int axis = 0;
  centroid_box.sizes().maxCoeff(&axis);
  const int middle = (begin + end) / 2;
  // Ties broken by triangle index so the tree (and every query's order) is deterministic.
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end, [&](int a, int b) {
    const double ca = centroids_[a][axis], cb = centroids_[b][axis];
    return ca < cb || (ca == cb && a < b);
  });
  const int left = static_cast<int>(nodes_.size());
  nodes_[index].first = left;
  nodes_[index].count = 0;
  nodes_.emplace_back();
  nodes_.emplace_back();
  Build(left, begin, middle, depth + 1);
  Build(left + 1, middle, end, depth + 1);
}

template <typename Overlaps, typename Visit>
void TriangleBvh::Traverse(const Overlaps& overlaps, const Visit& visit) const {
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!overlaps(node.box)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int t = order_[i];
        if (overlaps(boxes_[t])) visit(t);
      }
    } else {
      stack[top++] = node.first + 1;
      stack[top++] = node.first;
    }
  }
}

}  // namespace bestpick::mesh

namespace bestpick::mesh {

void TriangleBvh::TrianglesNearPlane(const Eigen::Vector3d& n, double offset, const Eigen::Vector3d& center,
                                     double radius, std::vector<int>& out) const {
  out.clear();
  const Eigen::Vector3d abs_n = n.cwiseAbs();
  // A box (centre c, half-size h) meets the plane when |n·c − offset| <= |n|·h, and the ball's bounding box when
  // |c − center| <= h + radius on every axis. A hair of slack keeps a box that only touches the plane (a triangle
  // with a corner on it): rounding must not drop what the cut of every triangle would find.
  const double slack = 1e-12 * (1 + std::abs(offset) + center.cwiseAbs().sum());
  auto overlaps = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
    if (std::abs(n.dot(c) - offset) > abs_n.dot(h) + slack) return false;
    return ((c - center).cwiseAbs() - h).maxCoeff() <= radius;
  };
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int index = stack[--top];
    if (!overlaps(node_center_[index], node_half_[index])) continue;
    const Node& node = nodes_[index];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int t = order_[i];
        if (overlaps(triangle_center_[t], triangle_half_[t])) out.push_back(t);
      }
    } else {
      stack[top++] = node.first + 1;
      stack[top++] = node.first;
    }
  }
  std::sort(out.begin(), out.end());
}

void TriangleBvh::TrianglesInBox(const Eigen::AlignedBox3d& query, std::vector<int>& out) const {
  out.clear();
  Traverse([&](const Eigen::AlignedBox3d& box) { return box.intersects(query); }, [&](int t) { out.push_back(t); });
  std::sort(out.begin(), out.end());
}

namespace {

// Entry parameter of the ray into the box within [0, t_far], or +inf when it misses. A zero direction component
// gives ±inf (or NaN on the slab's boundary) in inv_dir; std::max / std::min with the running bound first skip a NaN.
inline double SlabEntry(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir,
                        double t_far) {
  double t0 = 0, t1 = t_far;
  for (int k = 0; k < 3; ++k) {
    double a = (box.min()[k] - origin[k]) * inv_dir[k], b = (box.max()[k] - origin[k]) * inv_dir[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

// Möller–Trumbore for the line origin + t · direction against a triangle, both faces. `closed` takes the
// barycentric ranges closed (no ray slips through a shared edge: the closest-hit query), else half-open (a shared
// edge is counted once: parity counting). Sets t, u, v and returns true when the line meets the triangle.
inline bool LineHitsTriangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             const std::array<Eigen::Vector3d, 3>& corners, bool closed, double& t, double& u,
                             double& v) {
  const Eigen::Vector3d& a = corners[0];
  const Eigen::Vector3d e1 = corners[1] - a, e2 = corners[2] - a;
  const Eigen::Vector3d pvec = direction.cross(e2);
  const double det = e1.dot(pvec);
  if (det == 0) return false;
  const double inv_det = 1.0 / det;
  const Eigen::Vector3d tvec = origin - a;
  u = tvec.dot(pvec) * inv_det;
  if (u < 0 || (closed ? u > 1 : u >= 1)) return false;
  const Eigen::Vector3d qvec = tvec.cross(e1);
  v = direction.dot(qvec) * inv_det;
  if (v < 0 || (closed ? u + v > 1 : u + v >= 1)) return false;
  t = e2.dot(qvec) * inv_det;
  return true;
}

}  // namespace

bool TriangleBvh::Contains(const Eigen::Vector3d& point) const {
  if (!bounds().contains(point)) return false;
  // A generic direction (irrational-looking components) makes hitting an edge or a vertex exactly improbable;
  // the half-open rule on the barycentric coordinates counts a shared edge once.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5773502691896258, 0.5772713489239821, 0.5774291820302547).normalized();
  const Eigen::Vector3d inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
  const double infinity = std::numeric_limits<double>::infinity();
  int crossings = 0;
  Traverse([&](const Eigen::AlignedBox3d& box) { return SlabEntry(box, point, inv, infinity) < infinity; },
           [&](int tri) {
             double t, u, v;
             if (LineHitsTriangle(point, dir, corners_[tri], false, t, u, v) && t > 0) ++crossings;
           });
  return crossings % 2 == 1;
}

bool TriangleBvh::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                          RayHit& hit) const {
  const Eigen::Vector3d inv_dir = direction.cwiseInverse();
  double best = t_max;
  bool found = false;
  // Near child first, and a node is skipped once a closer hit than its entry is known.
  struct Entry {
    int node;
    double t;
  };
  std::array<Entry, 128> stack;
  int top = 0;
  const double root_t = SlabEntry(nodes_[0].box, origin, inv_dir, best);
  if (!(root_t < best)) return false;
  stack[top++] = {0, root_t};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.t >= best) continue;
    const Node& node = nodes_[entry.node];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int tri = order_[i];
        double t, u, v;
        if (!LineHitsTriangle(origin, direction, corners_[tri], true, t, u, v)) continue;
        if (t >= 0 && t < best) {
          best = t;
          hit = {t, tri, u, v};
          found = true;
        }
      }
    } else {
      const int left = node.first, right = node.first + 1;
      const double tl = SlabEntry(nodes_[left].box, origin, inv_dir, best);
      const double tr = SlabEntry(nodes_[right].box, origin, inv_dir, best);
      // Push the far child first so the near one is popped next.
      if (tl <= tr) {
        if (tr < best) stack[top++] = {right, tr};
        if (tl < best) stack[top++] = {left, tl};
      } else {
        if (tl < best) stack[top++] = {left, tl};
        if (tr < best) stack[top++] = {right, tr};
      }
    }
  }
  return found;
}

}  // namespace bestpick::mesh
