#include "bestpick/mesh/plausibility.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "bestpick/mesh/solid_preparation.hpp"
#include "solid_test_meshes.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::MakeFanBox;

// A 60 x 30 x 20 mm box of a few hundred vertices, with vertex `v` moved to `p`.
TriangleMesh BoxWithVertexAt(int v, const Eigen::Vector3d& p) {
  TriangleMesh box = MakeFanBox(0.06, 0.03, 0.02, 12);
  Vertices vertices = box.vertices();
  vertices.row(v) = p.transpose();
  return TriangleMesh(vertices, box.faces());
}

TEST(Plausibility, APlainPartIsPlausible) {
  EXPECT_EQ(ImplausiblePartReason(MakeFanBox(0.06, 0.03, 0.02, 12)), "");
  EXPECT_NO_THROW(CheckPartPlausible(MakeFanBox(0.06, 0.03, 0.02, 12)));
}

TEST(Plausibility, AFewFarVerticesAreNamedWithHowManyAndHowFar) {
  const TriangleMesh box = MakeFanBox(0.06, 0.03, 0.02, 12);
  ASSERT_GE(box.num_vertices(), kMinVerticesForBulk);
  // A flipped exponent bit: one coordinate scaled by 2^64.
  const TriangleMesh damaged =
      BoxWithVertexAt(5, box.vertices().row(5).transpose() * std::pow(2.0, 64) + Eigen::Vector3d(1e18, 0, 0));
  const std::string reason = ImplausiblePartReason(damaged);
  EXPECT_NE(reason.find("1 of the part's " + std::to_string(box.num_vertices()) + " vertices lie up to "),
            std::string::npos)
      << reason;
  EXPECT_NE(reason.find("from the rest, which fit in 60 mm"), std::string::npos) << reason;
  EXPECT_NE(reason.find("a damaged file"), std::string::npos) << reason;
  // Refused by the repair before any work, in the same words.
  BESTPICK_EXPECT_THROWS_MESSAGE(PrepareSolid(damaged), InputError, "vertices lie up to");
}

TEST(Plausibility, FarButNotTooFarIsAShapeNotDamage) {
  // A vertex 5 m out from a 60 mm box (83 times its size) is no damage by the bulk's rule; the part is then 5 m
  // across, which is within the limits.
  EXPECT_EQ(ImplausiblePartReason(BoxWithVertexAt(5, Eigen::Vector3d(5.0, 0.01, 0.01))), "");
  // A finely meshed head beside a long shank of eight vertices (a nail): the shank is 25 times the head.
  const TriangleMesh head = MakeFanBox(0.02, 0.02, 0.02, 16);
  const TriangleMesh shank = testing::MakeBox(0.5, 0.004, 0.004);
  EXPECT_EQ(ImplausiblePartReason(CombineShells({head, shank})), "");
}

TEST(Plausibility, SizeAndPlace) {
  EXPECT_EQ(ImplausiblePartReason(TriangleMesh()), "the part mesh has no triangles");
  EXPECT_NE(ImplausiblePartReason(MakeFanBox(30, 20, 10, 8)).find("the part is 30 m across"), std::string::npos);
  EXPECT_NE(ImplausiblePartReason(MakeFanBox(5e-5, 5e-5, 5e-5, 8)).find("outside the plausible 0.1 mm to 10 m"),
            std::string::npos);
  TriangleMesh far = MakeFanBox(0.06, 0.03, 0.02, 12);
  far = far.Transformed(Eigen::Isometry3d(Eigen::Translation3d(20, 0, 0)));
  EXPECT_NE(ImplausiblePartReason(far).find("from its frame's origin, more than 10 m"), std::string::npos);
}

}  // namespace
}  // namespace bestpick::mesh
