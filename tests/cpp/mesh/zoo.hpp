#pragma once
// A zoo of test parts: every example part, an open (punched) variant, and two real meshes with the flaws real
// exports have, for tests that must hold on industrial parts and not only on the demo con-rod.

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bestpick/mesh/example_parts.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/triangle_mesh.hpp"
#include "test_util.hpp"

namespace bestpick::testing {

/// One part of the zoo.
struct ZooPart {
  std::string name;
  mesh::TriangleMesh mesh;  ///< metres
  /// The mesh as it stands passes AnalyzeTopology().is_solid() (closed, oriented, outward, no degenerate or
  /// duplicate faces). It may still consist of several shells, overlapping ones included.
  bool solid = false;
};

/// The mesh without the faces whose centroid lies within `radius` [m] of any of `centers` (mesh frame), and
/// without the vertices no remaining face uses (the others keep their order): a mesh with holes in its surface.
inline mesh::TriangleMesh PunchHoles(const mesh::TriangleMesh& m, const std::vector<Eigen::Vector3d>& centers,
                                     double radius) {
  std::vector<int> kept;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d centroid = (m.corner(f, 0) + m.corner(f, 1) + m.corner(f, 2)) / 3;
    const bool hit = std::any_of(centers.begin(), centers.end(),
                                 [&](const Eigen::Vector3d& c) { return (centroid - c).norm() <= radius; });
    if (!hit) kept.push_back(f);
  }
  std::vector<int> index(m.num_vertices(), -1);
  for (int f : kept)
    for (int c = 0; c < 3; ++c) index[m.faces()(f, c)] = 0;
  int next = 0;
  for (int& i : index)
    if (i == 0) i = next++;
  mesh::Vertices vertices(next, 3);
  for (int v = 0; v < m.num_vertices(); ++v)
    if (index[v] >= 0) vertices.row(index[v]) = m.vertices().row(v);
  mesh::Faces faces(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t k = 0; k < kept.size(); ++k)
    for (int c = 0; c < 3; ++c) faces(static_cast<Eigen::Index>(k), c) = index[m.faces()(kept[k], c)];
  return mesh::TriangleMesh(std::move(vertices), std::move(faces));
}

/// Every example part (solid), then:
/// - `punched-t-bracket`: the t-bracket with a few triangles removed in 3 places (two on the top face, one on the
///   bottom), so it is open: boundary edges, not solid;
/// - `conrod-cad`: `parts/conrod_cad_inch.stl` from the shared data, in inches: a CAD con-rod exported as three
///   overlapping closed shells;
/// - `hexnut-tn06`: `parts/hexnut_tn06_mm.obj`, in mm: a hex-nut-like part whose normals point inwards (closed
///   and oriented, but not solid until RepairMesh() turns it outwards).
inline std::vector<ZooPart> Zoo() {
  std::vector<ZooPart> zoo;
  for (const std::string& name : mesh::ExamplePartNames()) zoo.push_back({name, mesh::MakeExamplePart(name), true});
  // 1.5 mm < the 1.8 mm sheet, so that each punch opens one face of the plate, not both.
  const double mm = 1e-3;
  zoo.push_back({"punched-t-bracket",
                 PunchHoles(mesh::MakeExamplePart("t-bracket"),
                            {Eigen::Vector3d(0, -40, 0.9) * mm, Eigen::Vector3d(30, 35, 0.9) * mm,
                             Eigen::Vector3d(-30, 50, -0.9) * mm},
                            1.5 * mm),
                 false});
  zoo.push_back({"conrod-cad", mesh::LoadMesh(TestData("conrod_cad_inch.stl"), "inch"), true});
  zoo.push_back({"hexnut-tn06", mesh::LoadMesh(TestData("hexnut_tn06_mm.obj"), "mm"), false});
  return zoo;
}

}  // namespace bestpick::testing
