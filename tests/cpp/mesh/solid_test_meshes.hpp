#pragma once
// Test meshes for the solid preparation and shell tests: boxes with known defects.

#include <array>
#include <map>
#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::testing {

/// The box [0, sx] × [0, sy] × [0, sz], outward, each of its six faces a fan of 4n triangles from the face's centre
/// to its border cut into n segments per side (so a missing face leaves a hole of 4n edges). Face k (0: −x, 1: +x,
/// 2: −y, 3: +y, 4: −z, 5: +z) is left out when skip_face == k. The centre of face k is vertex FanCentre(k) when
/// no face before it is skipped.
inline mesh::TriangleMesh MakeFanBox(double sx, double sy, double sz, int n, int skip_face = -1) {
  const std::array<double, 3> size{sx, sy, sz};
  std::map<std::array<int, 3>, int> index;  // lattice point in units of half a segment -> vertex
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  const auto vertex = [&](const std::array<int, 3>& q) {
    const auto [it, added] = index.emplace(q, static_cast<int>(points.size()));
    if (added) points.emplace_back(sx * q[0] / (2.0 * n), sy * q[1] / (2.0 * n), sz * q[2] / (2.0 * n));
    return it->second;
  };
  (void)size;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // (u, v, axis) right-handed
    for (int side = 0; side < 2; ++side) {
      if (2 * axis + side == skip_face) continue;
      const auto at = [&](int qu, int qv) {
        std::array<int, 3> q{};
        q[axis] = side * 2 * n;
        q[u] = qu;
        q[v] = qv;
        return vertex(q);
      };
      const int centre = at(n, n);
      std::vector<int> ring;  // counter-clockwise about +axis
      for (int i = 0; i < n; ++i) ring.push_back(at(2 * i, 0));
      for (int i = 0; i < n; ++i) ring.push_back(at(2 * n, 2 * i));
      for (int i = 0; i < n; ++i) ring.push_back(at(2 * n - 2 * i, 2 * n));
      for (int i = 0; i < n; ++i) ring.push_back(at(0, 2 * n - 2 * i));
      for (size_t i = 0; i < ring.size(); ++i) {
        const int a = ring[i], b = ring[(i + 1) % ring.size()];
        if (side == 1)
          triangles.push_back({centre, a, b});
        else
          triangles.push_back({centre, b, a});
      }
    }
  }
  mesh::Vertices vertices(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) vertices.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  mesh::Faces faces(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f)
    faces.row(static_cast<Eigen::Index>(f)) << triangles[f][0], triangles[f][1], triangles[f][2];
  return mesh::TriangleMesh(vertices, faces);
}

/// The mesh moved by t.
inline mesh::TriangleMesh Moved(const mesh::TriangleMesh& mesh, const Eigen::Vector3d& t) {
  return mesh.Transformed(Eigen::Isometry3d(Eigen::Translation3d(t)));
}

/// Every face reversed (normals inward).
inline mesh::TriangleMesh Inverted(const mesh::TriangleMesh& mesh) {
  mesh::Faces f = mesh.faces();
  f.col(1).swap(f.col(2));
  return mesh::TriangleMesh(mesh.vertices(), f);
}

}  // namespace bestpick::testing
