#include "bestpick/mesh/shells.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "bestpick/mesh/topology.hpp"
#include "mesh/solid_test_meshes.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::Inverted;
using testing::MakeBox;
using testing::Moved;
using testing::TestData;

// The same triangles (corner by corner) in the same order.
void ExpectSameTriangles(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.num_faces(), b.num_faces());
  for (int f = 0; f < a.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(a.corner(f, c), b.corner(f, c)) << "face " << f << " corner " << c;
}

TEST(SplitShells, ComponentsInOrderOfTheirFirstFace) {
  EXPECT_TRUE(SplitShells(TriangleMesh()).empty());

  const TriangleMesh box = MakeBox(0.1, 0.2, 0.3);
  const std::vector<TriangleMesh> one = SplitShells(box);
  ASSERT_EQ(one.size(), 1u);
  ExpectSameTriangles(one[0], box);
  EXPECT_EQ(one[0].num_vertices(), 8);

  // Interleave the faces of two boxes: each shell keeps its faces in order; shells in order of their first face.
  const TriangleMesh far = Moved(MakeBox(0.01, 0.01, 0.01), {1, 0, 0});
  const TriangleMesh two = CombineShells({far, box});
  Faces interleaved(24, 3);
  for (int f = 0; f < 12; ++f) {
    interleaved.row(2 * f) = two.faces().row(12 + f);  // box first
    interleaved.row(2 * f + 1) = two.faces().row(f);
  }
  const std::vector<TriangleMesh> shells = SplitShells(TriangleMesh(two.vertices(), interleaved));
  ASSERT_EQ(shells.size(), 2u);
  ExpectSameTriangles(shells[0], box);
  ExpectSameTriangles(shells[1], far);
  EXPECT_EQ(shells[0].num_vertices(), 8);
  EXPECT_EQ(shells[1].num_vertices(), 8);
  // Vertices in order of first use.
  EXPECT_EQ(shells[0].faces().row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(shells[0].faces().row(1), Eigen::RowVector3i(0, 3, 1));

  // Two triangles sharing only a vertex are one shell; coincident but separate vertices are not shared.
  Vertices v(5, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
  Faces bowtie(2, 3);
  bowtie << 0, 1, 2, 0, 3, 4;
  EXPECT_EQ(SplitShells(TriangleMesh(v, bowtie)).size(), 1u);
  Vertices v2(6, 3);
  v2 << v, 0, 0, 0;
  Faces apart(2, 3);
  apart << 0, 1, 2, 5, 3, 4;
  EXPECT_EQ(SplitShells(TriangleMesh(v2, apart)).size(), 2u);
}

TEST(GroupTouchingShells, CadConrodIsOneSolid) {
  const TriangleMesh conrod = LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  const std::vector<TriangleMesh> shells = SplitShells(conrod);
  ASSERT_EQ(shells.size(), 3u);
  for (const TriangleMesh& shell : shells) EXPECT_TRUE(AnalyzeTopology(shell).is_solid());
  const std::vector<TriangleMesh> groups = GroupTouchingShells(conrod, 0);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].num_faces(), conrod.num_faces());
}

TEST(GroupTouchingShells, DisjointNearNestedAndTouching) {
  const TriangleMesh box = MakeBox(0.01, 0.01, 0.01);
  // Disjoint: two solids, in order of their first shell.
  const TriangleMesh apart = CombineShells({box, Moved(box, {0.05, 0, 0}), Moved(box, {0.1, 0, 0})});
  const std::vector<TriangleMesh> three = GroupTouchingShells(apart, 0.001);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_NEAR(three[1].bounds().min().x(), 0.05, 1e-15);

  // 0.1 mm apart: one solid with a 0.5 mm tolerance, two with 0.05 mm.
  const TriangleMesh near = CombineShells({box, Moved(box, {0.0101, 0.002, 0.003})});
  EXPECT_EQ(GroupTouchingShells(near, 0.0005).size(), 1u);
  EXPECT_EQ(GroupTouchingShells(near, 0.00005).size(), 2u);
  EXPECT_EQ(GroupTouchingShells(near, 0).size(), 2u);
  // A box turned 45° about z whose vertical edge faces the +x face 0.1 mm away, in its middle: the nearest vertices
  // are 5 mm apart, so only the triangle distance sees the gap.
  Eigen::Isometry3d turned = Eigen::Isometry3d::Identity();
  turned.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double half_diagonal = 0.01 / std::sqrt(2.0);  // the turned box's leftmost edge is at (−h, h)
  const TriangleMesh diamond = Moved(box.Transformed(turned), {0.0101 + half_diagonal, 0.005 - half_diagonal, 0});
  const TriangleMesh corner = CombineShells({box, diamond});
  EXPECT_EQ(GroupTouchingShells(corner, 0.0002).size(), 1u);
  EXPECT_EQ(GroupTouchingShells(corner, 0.00005).size(), 2u);

  // Touching face to face, and nested without touching (either orientation), are one solid at tolerance 0.
  EXPECT_EQ(GroupTouchingShells(CombineShells({box, Moved(box, {0.01, 0.003, 0})}), 0).size(), 1u);
  const TriangleMesh inner = Moved(MakeBox(0.002, 0.002, 0.002), {0.004, 0.004, 0.004});
  EXPECT_EQ(GroupTouchingShells(CombineShells({box, inner}), 0).size(), 1u);
  EXPECT_EQ(GroupTouchingShells(CombineShells({inner, Inverted(box)}), 0).size(), 1u);

  // Transitive: A touches B, B touches C, A and C are far apart.
  const TriangleMesh chain =
      CombineShells({box, Moved(box, {0.2, 0, 0}), Moved(box, {0.01, 0, 0}), Moved(box, {0.19, 0, 0}),
                     Moved(box, {0.1, 0, 0}), Moved(box, {0.02, 0, 0})});
  const std::vector<TriangleMesh> groups = GroupTouchingShells(chain, 0);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].num_faces(), 36);  // shells 0, 2, 5
  EXPECT_EQ(groups[1].num_faces(), 24);  // shells 1, 3
  EXPECT_EQ(groups[2].num_faces(), 12);  // shell 4
  EXPECT_NEAR(groups[1].bounds().min().x(), 0.19, 1e-15);

  BESTPICK_EXPECT_THROWS_MESSAGE(GroupTouchingShells(box, -1), InputError, "tolerance must be finite and >= 0");
}

}  // namespace
}  // namespace bestpick::mesh
