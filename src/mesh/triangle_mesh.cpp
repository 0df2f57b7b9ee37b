#include "bestpick/mesh/triangle_mesh.hpp"

#include <array>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include "bestpick/core/error.hpp"

namespace bestpick::mesh {

TriangleMesh::TriangleMesh(Vertices vertices, Faces faces) : vertices_(std::move(vertices)), faces_(std::move(faces)) {
  for (Eigen::Index i = 0; i < vertices_.rows(); ++i) {
    if (!vertices_.row(i).allFinite())
      throw InputError("mesh: vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or infinity)");
  }
  const auto n = static_cast<std::int32_t>(vertices_.rows());
  for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      if (faces_(f, c) < 0 || faces_(f, c) >= n)
        throw InputError("mesh: face " + std::to_string(f) + " refers to vertex " + std::to_string(faces_(f, c)) +
                         ", expected an index in [0, " + std::to_string(n) + ")");
    }
  }
}

Eigen::Vector3d TriangleMesh::face_normal(int f) const {
  const Eigen::Vector3d n = (corner(f, 1) - corner(f, 0)).cross(corner(f, 2) - corner(f, 0));
  const double norm = n.norm();
  return norm > 0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::Zero();
}

double TriangleMesh::face_area(int f) const {
  return 0.5 * (corner(f, 1) - corner(f, 0)).cross(corner(f, 2) - corner(f, 0)).norm();
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (int f = 0; f < num_faces(); ++f)
    for (int c = 0; c < 3; ++c) box.extend(corner(f, c));
  return box;
}

std::vector<Eigen::Vector3d> TriangleMesh::referenced_vertices() const {
  std::vector<char> used(num_vertices(), 0);
  for (int f = 0; f < num_faces(); ++f)
    for (int c = 0; c < 3; ++c) used[faces_(f, c)] = 1;
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < num_vertices(); ++v)
    if (used[v]) points.push_back(vertices_.row(v).transpose());
  return points;
}

double TriangleMesh::surface_area() const {
  double area = 0;
  for (int f = 0; f < num_faces(); ++f) area += face_area(f);
  return area;
}

TriangleMesh TriangleMesh::Transformed(const Eigen::Isometry3d& pose) const {
  Vertices v = (vertices_ * pose.linear().transpose()).rowwise() + pose.translation().transpose();
  return TriangleMesh(std::move(v), faces_);
}

TriangleMesh TriangleMesh::Scaled(double scale) const {
  BESTPICK_CHECK_ARG(std::isfinite(scale) && scale > 0, "scale must be finite and > 0, got " + std::to_string(scale));
  return TriangleMesh(vertices_ * scale, faces_);
}

namespace {

struct CellHash {
  size_t operator()(const std::array<std::int64_t, 3>& k) const {
    return static_cast<size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
  }
};

struct ExactHash {
  size_t operator()(const std::array<double, 3>& k) const {
    std::hash<double> h;
    return h(k[0]) * 31 * 31 + h(k[1]) * 31 + h(k[2]);
  }
};

}  // namespace

TriangleMesh WeldVertices(const TriangleMesh& mesh, double tolerance, int* removed) {
  BESTPICK_CHECK_ARG(std::isfinite(tolerance) && tolerance >= 0,
                     "weld tolerance must be finite and >= 0, got " + std::to_string(tolerance));
  const Vertices& v = mesh.vertices();
  std::vector<std::int32_t> remap(v.rows(), -1);
  std::vector<Eigen::Vector3d> kept;

  auto assign = [&](Eigen::Index i, std::int32_t target) { remap[i] = target; };
  if (tolerance == 0) {
    std::unordered_map<std::array<double, 3>, std::int32_t, ExactHash> index;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      for (int c = 0; c < 3; ++c) {
        const auto i = mesh.faces()(f, c);
        if (remap[i] >= 0) continue;
        const std::array<double, 3> key{v(i, 0) + 0.0, v(i, 1) + 0.0, v(i, 2) + 0.0};  // + 0.0 folds -0 into 0
        auto [it, inserted] = index.emplace(key, static_cast<std::int32_t>(kept.size()));
        if (inserted) kept.emplace_back(v.row(i).transpose());
        assign(i, it->second);
      }
    }
  } else {
    // Grid of cell size = tolerance: a match lies in the same or a neighbouring cell.
    std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::int32_t>, CellHash> grid;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      for (int c = 0; c < 3; ++c) {
        const auto i = mesh.faces()(f, c);
        if (remap[i] >= 0) continue;
        const Eigen::Vector3d p = v.row(i).transpose();
        std::array<std::int64_t, 3> cell;
        for (int k = 0; k < 3; ++k) cell[k] = static_cast<std::int64_t>(std::floor(p[k] / tolerance));
        std::int32_t match = -1;
        for (int dx = -1; dx <= 1 && match < 0; ++dx)
          for (int dy = -1; dy <= 1 && match < 0; ++dy)
            for (int dz = -1; dz <= 1 && match < 0; ++dz) {
              const auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
              if (it == grid.end()) continue;
              for (const std::int32_t j : it->second)
                if ((kept[j] - p).norm() <= tolerance) {
                  match = j;
                  break;
                }
            }
        if (match < 0) {
          match = static_cast<std::int32_t>(kept.size());
          kept.push_back(p);
          grid[cell].push_back(match);
        }
        assign(i, match);
      }
    }
  }

  Vertices welded(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) welded.row(static_cast<Eigen::Index>(i)) = kept[i].transpose();
  Faces faces(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) faces(f, c) = remap[mesh.faces()(f, c)];
  if (removed) *removed = mesh.num_vertices() - static_cast<int>(kept.size());
  return TriangleMesh(std::move(welded), std::move(faces));
}

}  // namespace bestpick::mesh
