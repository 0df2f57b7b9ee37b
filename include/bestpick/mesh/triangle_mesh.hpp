#pragma once
/// \file
/// An indexed triangle mesh: float64 vertices and int32 faces, row-major so that numpy views them without a copy.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace bestpick::mesh {

/// N × 3 vertex positions [m], row-major.
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// M × 3 vertex indices of the triangles, counter-clockwise seen from outside, row-major.
using Faces = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// An immutable triangle mesh whose data always satisfies: every coordinate finite, every index in range.
/// (Topology — closed, oriented, degenerate faces — is a separate question: see topology.hpp.)
class TriangleMesh {
 public:
  TriangleMesh() = default;
  /// \throws InputError on a non-finite vertex or an index out of range (naming the first one found)
  TriangleMesh(Vertices vertices, Faces faces);

  const Vertices& vertices() const { return vertices_; }
  const Faces& faces() const { return faces_; }
  int num_vertices() const { return static_cast<int>(vertices_.rows()); }
  int num_faces() const { return static_cast<int>(faces_.rows()); }
  bool empty() const { return faces_.rows() == 0; }

  /// Corner c (0, 1, 2) of face f.
  Eigen::Vector3d corner(int f, int c) const { return vertices_.row(faces_(f, c)).transpose(); }
  /// Unit normal of face f by the right-hand rule (zero for a degenerate face).
  Eigen::Vector3d face_normal(int f) const;
  double face_area(int f) const;

  /// Axis-aligned bounds of the vertices referenced by faces (empty box for an empty mesh).
  Eigen::AlignedBox3d bounds() const;
  /// The vertices referenced by faces, each once, in index order (an unreferenced vertex takes part in nothing).
  std::vector<Eigen::Vector3d> referenced_vertices() const;
  double surface_area() const;

  /// The mesh with every vertex mapped by `pose`.
  TriangleMesh Transformed(const Eigen::Isometry3d& pose) const;
  /// The mesh scaled about the origin.
  TriangleMesh Scaled(double scale) const;

 private:
  Vertices vertices_;
  Faces faces_;
};

/// Merges vertices whose coordinates are equal (or within `tolerance` [m], by a grid hash) and drops vertices no
/// face uses. Faces keep their order; vertices are numbered in order of first use. Returns the number merged or
/// dropped through `removed` when given.
TriangleMesh WeldVertices(const TriangleMesh& mesh, double tolerance = 0.0, int* removed = nullptr);

}  // namespace bestpick::mesh
