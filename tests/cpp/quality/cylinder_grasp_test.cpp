// The whole evaluation chain (cross-section, contacts, epsilon quality) on a cylinder, whose answers are known
// in kind: a pinch across the diameter in a plane through the axis holds (line contacts), two point contacts on
// the pinch line cannot resist a torque about that line.
#include <cmath>

#include <gtest/gtest.h>

#include "bestpick/grasp/cross_section.hpp"
#include "bestpick/mesh/topology.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/quality/epsilon.hpp"

namespace bestpick::quality {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A closed prism of `sides` sides approximating a cylinder of radius r and length h along z, centred at the origin;
// a vertex at angle 0 (on +x).
mesh::TriangleMesh Cylinder(double r, double h, int sides) {
  mesh::Vertices v(2 * sides + 2, 3);
  for (int i = 0; i < sides; ++i) {
    const double a = 2 * kPi * i / sides;
    v.row(i) << r * std::cos(a), r * std::sin(a), -h / 2;
    v.row(sides + i) << r * std::cos(a), r * std::sin(a), h / 2;
  }
  v.row(2 * sides) << 0, 0, -h / 2;
  v.row(2 * sides + 1) << 0, 0, h / 2;
  mesh::Faces f(4 * sides, 3);
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    f.row(4 * i) << i, j, sides + j;
    f.row(4 * i + 1) << i, sides + j, sides + i;
    f.row(4 * i + 2) << 2 * sides, j, i;
    f.row(4 * i + 3) << 2 * sides + 1, sides + i, sides + j;
  }
  return mesh::TriangleMesh(v, f);
}

struct Evaluation {
  double fast, qhull;
  std::vector<grasp::Contact> contacts;
};

Evaluation Evaluate(const mesh::TriangleBvh& bvh, const Eigen::Isometry3d& X_PG, double epsilon) {
  std::vector<grasp::SectionSegment> section;
  std::vector<int> scratch;
  grasp::ComputeCrossSection(bvh, X_PG, Eigen::Vector2d(0.04, 0.01), section, scratch);
  Evaluation e;
  e.contacts = grasp::ComputeContacts(section, X_PG, {epsilon, 0.0});
  ContactMatrix points(e.contacts.size(), 3), normals(e.contacts.size(), 3);
  for (size_t i = 0; i < e.contacts.size(); ++i) {
    points.row(i) = e.contacts[i].point_P.transpose();
    normals.row(i) = e.contacts[i].normal_P.transpose();
  }
  EpsilonOptions options;
  e.fast = EpsilonQuality(points, normals, Eigen::Vector3d::Zero(), 0.03, options);
  options.method = EpsilonMethod::kQhull;
  e.qhull = EpsilonQuality(points, normals, Eigen::Vector3d::Zero(), 0.03, options);
  return e;
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& pinch, const Eigen::Vector3d& approach) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = pinch;
  X.linear().col(1) = approach.cross(pinch);
  X.linear().col(2) = approach;
  return X;
}

TEST(CylinderGrasp, PinchInAPlaneThroughTheAxisHolds) {
  const auto cylinder = Cylinder(0.01, 0.06, 64);
  ASSERT_TRUE(mesh::AnalyzeTopology(cylinder).is_solid());
  const mesh::TriangleBvh bvh(cylinder);
  // Pinch along x, approach along −y: the gripper plane is the xz-plane, which holds the axis.
  const Evaluation e = Evaluate(bvh, Pose(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY()), 0.003);
  ASSERT_GE(e.contacts.size(), 4u);
  for (const auto& c : e.contacts) {
    EXPECT_NEAR(std::abs(c.point_P.x()), 0.01, 1e-12);  // on the two lines x = ±r
    EXPECT_LE(std::abs(c.point_P.z()), 0.01 + 1e-12);   // within the 20 mm finger pad
  }
  EXPECT_GT(e.fast, 0);
  EXPECT_NEAR(e.fast, e.qhull, 1e-9 * e.qhull);
}

TEST(CylinderGrasp, TwoPointContactsCannotResistTorqueAboutThePinchLine) {
  const auto cylinder = Cylinder(0.01, 0.06, 24);  // few sides: the qhull reference stays quick
  const mesh::TriangleBvh bvh(cylinder);
  // Approach along the axis: the section is the 24-gon; with ε = 0 only its two extreme vertices touch.
  const Evaluation point = Evaluate(bvh, Pose(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()), 0.0);
  ASSERT_FALSE(point.contacts.empty());
  for (const auto& c : point.contacts) EXPECT_NEAR(std::abs(c.point_P.x()), 0.01, 1e-12);
  EXPECT_EQ(point.fast, -1);
  EXPECT_EQ(point.qhull, -1);
  // A soft finger (ε = 1.5 mm, ±32° of arc) spreads the contacts along the arc: now the grasp holds.
  const Evaluation soft = Evaluate(bvh, Pose(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()), 0.0015);
  EXPECT_GT(soft.contacts.size(), point.contacts.size());
  EXPECT_GT(soft.fast, 0);
  EXPECT_NEAR(soft.fast, soft.qhull, 1e-9 * soft.qhull);
}

}  // namespace
}  // namespace bestpick::quality
