#include "bestpick/mesh/shells.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/squared_distance_3.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/topology.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "shells_internal.hpp"

namespace bestpick::mesh {

namespace internal {

std::vector<int> ShellLabels(const TriangleMesh& mesh, int* count) {
  // Union-find over vertices; the smaller index becomes the root so that the result does not depend on the order
  // in which the faces join the sets.
  std::vector<int> parent(mesh.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  const Faces& faces = mesh.faces();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 2; ++c) {
      const int a = root(faces(f, c)), b = root(faces(f, c + 1));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> label_of_root(mesh.num_vertices(), -1), labels(mesh.num_faces());
  int next = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    int& label = label_of_root[root(faces(f, 0))];
    if (label < 0) label = next++;
    labels[f] = label;
  }
  if (count) *count = next;
  return labels;
}

std::vector<TriangleMesh> SplitByLabel(const TriangleMesh& mesh, const std::vector<int>& labels, int count) {
  BESTPICK_DEMAND(static_cast<int>(labels.size()) == mesh.num_faces(), "one label per face");
  // The faces grouped by label, in order (a counting sort), then each group renumbered as SelectFaces() does, with
  // one index array whose entries a group used are reset after it.
  std::vector<int> first(count + 1, 0);
  for (const int label : labels) {
    BESTPICK_DEMAND(label >= 0 && label < count, "labels in [0, count)");
    ++first[label + 1];
  }
  for (int s = 0; s < count; ++s) first[s + 1] += first[s];
  std::vector<int> grouped(labels.size());
  std::vector<int> next(first.begin(), first.end() - 1);
  for (int f = 0; f < mesh.num_faces(); ++f) grouped[next[labels[f]]++] = f;

  std::vector<std::int32_t> index(mesh.num_vertices(), -1);
  std::vector<TriangleMesh> parts;
  parts.reserve(count);
  std::vector<std::int32_t> order;
  for (int s = 0; s < count; ++s) {
    Faces faces(first[s + 1] - first[s], 3);
    order.clear();
    for (int k = first[s]; k < first[s + 1]; ++k)
      for (int c = 0; c < 3; ++c) {
        const std::int32_t v = mesh.faces()(grouped[k], c);
        if (index[v] < 0) {
          index[v] = static_cast<std::int32_t>(order.size());
          order.push_back(v);
        }
        faces(k - first[s], c) = index[v];
      }
    Vertices vertices(static_cast<Eigen::Index>(order.size()), 3);
    for (size_t i = 0; i < order.size(); ++i) {
      vertices.row(static_cast<Eigen::Index>(i)) = mesh.vertices().row(order[i]);
      index[order[i]] = -1;
    }
    parts.emplace_back(std::move(vertices), std::move(faces));
  }
  return parts;
}

TriangleMesh SelectFaces(const TriangleMesh& mesh, const std::vector<int>& labels, int label) {
  BESTPICK_DEMAND(static_cast<int>(labels.size()) == mesh.num_faces(), "one label per face");
  std::vector<std::int32_t> index(mesh.num_vertices(), -1);
  std::vector<std::int32_t> order;
  int num_faces = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) num_faces += labels[f] == label;
  Faces faces(num_faces, 3);
  int row = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (labels[f] != label) continue;
    for (int c = 0; c < 3; ++c) {
      std::int32_t& i = index[mesh.faces()(f, c)];
      if (i < 0) {
        i = static_cast<std::int32_t>(order.size());
        order.push_back(mesh.faces()(f, c));
      }
      faces(row, c) = i;
    }
    ++row;
  }
  Vertices vertices(static_cast<Eigen::Index>(order.size()), 3);
  for (size_t i = 0; i < order.size(); ++i) vertices.row(static_cast<Eigen::Index>(i)) = mesh.vertices().row(order[i]);
  return TriangleMesh(std::move(vertices), std::move(faces));
}

TriangleMesh Concatenate(const std::vector<TriangleMesh>& parts) {
  Eigen::Index num_vertices = 0, num_faces = 0;
  for (const TriangleMesh& part : parts) {
    num_vertices += part.num_vertices();
    num_faces += part.num_faces();
  }
  Vertices vertices(num_vertices, 3);
  Faces faces(num_faces, 3);
  Eigen::Index v = 0, f = 0;
  for (const TriangleMesh& part : parts) {
    vertices.middleRows(v, part.num_vertices()) = part.vertices();
    faces.middleRows(f, part.num_faces()) = (part.faces().array() + static_cast<std::int32_t>(v)).matrix();
    v += part.num_vertices();
    f += part.num_faces();
  }
  return TriangleMesh(std::move(vertices), std::move(faces));
}

}  // namespace internal

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Kernel::Triangle_3 CgalTriangle(const TriangleBvh& bvh, int t) {
  const auto point = [&](int c) {
    const Eigen::Vector3d& p = bvh.corner(t, c);
    return Kernel::Point_3(p.x(), p.y(), p.z());
  };
  return Kernel::Triangle_3(point(0), point(1), point(2));
}

// One shell with what the pair tests need, built once.
struct ShellModel {
  explicit ShellModel(TriangleMesh m) : mesh(std::move(m)), bvh(mesh), closed(AnalyzeTopology(mesh).is_closed()) {}
  TriangleMesh mesh;
  TriangleBvh bvh;
  bool closed;
};

// Whether some triangle of `a` is within `tolerance` of some triangle of `b` (0: they intersect or touch). The
// triangles of the smaller shell query the other's tree; CGAL's triangle distance is exactly 0 for intersecting
// triangles (exact predicates), so tolerance 0 is a true intersection test.
bool Near(const ShellModel& a, const ShellModel& b, double tolerance) {
  const ShellModel& small = a.bvh.num_triangles() <= b.bvh.num_triangles() ? a : b;
  const ShellModel& large = &small == &a ? b : a;
  const double squared_tolerance = tolerance * tolerance;
  std::vector<int> candidates;
  for (int t = 0; t < small.bvh.num_triangles(); ++t) {
    Eigen::AlignedBox3d box;
    for (int c = 0; c < 3; ++c) box.extend(small.bvh.corner(t, c));
    box.min().array() -= tolerance;
    box.max().array() += tolerance;
    large.bvh.TrianglesInBox(box, candidates);
    if (candidates.empty()) continue;
    const Kernel::Triangle_3 mine = CgalTriangle(small.bvh, t);
    for (const int u : candidates)
      if (CGAL::squared_distance(mine, CgalTriangle(large.bvh, u)) <= squared_tolerance) return true;
  }
  return false;
}

// Whether `inner` lies inside the closed shell `outer`: when their surfaces do not meet, one vertex decides.
bool Inside(const ShellModel& inner, const ShellModel& outer) {
  return outer.closed && outer.bvh.bounds().contains(inner.bvh.bounds()) &&
         outer.bvh.Contains(inner.mesh.vertices().row(inner.mesh.faces()(0, 0)).transpose());
}

}  // namespace

std::vector<TriangleMesh> SplitShells(const TriangleMesh& mesh) {
  int count = 0;
  const std::vector<int> labels = internal::ShellLabels(mesh, &count);
  return internal::SplitByLabel(mesh, labels, count);
}

std::vector<TriangleMesh> GroupTouchingShells(const TriangleMesh& mesh, double tolerance) {
  BESTPICK_CHECK_ARG(std::isfinite(tolerance) && tolerance >= 0,
                     "tolerance must be finite and >= 0 [m], got " + std::to_string(tolerance));
  std::vector<TriangleMesh> shells = SplitShells(mesh);
  const int n = static_cast<int>(shells.size());
  if (n <= 1) return shells;

  std::vector<ShellModel> models;
  models.reserve(n);
  for (TriangleMesh& shell : shells) models.emplace_back(std::move(shell));

  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int s) {
    while (parent[s] != s) s = parent[s] = parent[parent[s]];
    return s;
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (root(i) == root(j)) continue;  // already one solid: skip the costly tests
      Eigen::AlignedBox3d grown = models[i].bvh.bounds();
      grown.min().array() -= tolerance;
      grown.max().array() += tolerance;
      if (!grown.intersects(models[j].bvh.bounds())) continue;
      // Containment first: one ray against one shell is far cheaper than the triangle pairs.
      if (Inside(models[j], models[i]) || Inside(models[i], models[j]) || Near(models[i], models[j], tolerance)) {
        const int a = root(i), b = root(j);
        parent[std::max(a, b)] = std::min(a, b);
      }
    }

  // Groups in order of their first shell; within a group, shells in their own order.
  std::vector<int> group_of_root(n, -1);
  std::vector<std::vector<TriangleMesh>> members;
  for (int s = 0; s < n; ++s) {
    int& g = group_of_root[root(s)];
    if (g < 0) {
      g = static_cast<int>(members.size());
      members.emplace_back();
    }
    members[g].push_back(std::move(models[s].mesh));
  }
  std::vector<TriangleMesh> groups;
  groups.reserve(members.size());
  for (auto& parts : members) groups.push_back(parts.size() == 1 ? std::move(parts[0]) : internal::Concatenate(parts));
  return groups;
}

}  // namespace bestpick::mesh
