#include "bestpick/mesh/resting_poses.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::MakeBox;
using testing::TestData;

constexpr double kPi = 3.14159265358979323846;

double Sum(const std::vector<RestingPose>& poses) {
  double sum = 0;
  for (const auto& p : poses) sum += p.probability;
  return sum;
}

// The pose whose down_P is nearest `down` (expects one within 1e-9).
const RestingPose& PoseFacing(const std::vector<RestingPose>& poses, const Eigen::Vector3d& down) {
  const RestingPose* best = &poses.front();
  for (const auto& p : poses)
    if (p.down_P.dot(down) > best->down_P.dot(down)) best = &p;
  EXPECT_NEAR(best->down_P.dot(down.normalized()), 1.0, 1e-9) << "no pose faces " << down.transpose();
  return *best;
}

bool HasPoseFacing(const std::vector<RestingPose>& poses, const Eigen::Vector3d& down) {
  for (const auto& p : poses)
    if (p.down_P.dot(down.normalized()) > 1 - 1e-9) return true;
  return false;
}

// A mesh on the given points whose faces merely use every point: the hull needs only the vertices.
TriangleMesh PointsOnly(const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  Vertices v(n, 3);
  for (int i = 0; i < n; ++i) v.row(i) = points[i].transpose();
  Faces f((n + 2) / 3, 3);
  for (int i = 0; i < f.rows(); ++i) f.row(i) << (3 * i) % n, (3 * i + 1) % n, (3 * i + 2) % n;
  return TriangleMesh(v, f);
}

// A right prism over the regular n-gon of circumradius r (axis z, z in [0, h]), closed and outward.
TriangleMesh Prism(int n, double r, double h) {
  Vertices v(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    v.row(i) << r * std::cos(a), r * std::sin(a), 0;
    v.row(n + i) << r * std::cos(a), r * std::sin(a), h;
  }
  Faces f(2 * (n - 2) + 2 * n, 3);
  int k = 0;
  for (int i = 1; i + 1 < n; ++i) {
    f.row(k++) << 0, i + 1, i;          // bottom, seen from below
    f.row(k++) << n, n + i, n + i + 1;  // top
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    f.row(k++) << i, j, n + j;
    f.row(k++) << i, n + j, n + i;
  }
  return TriangleMesh(v, f);
}

// The same mesh with its vertices renumbered at random (faces remapped, then shuffled).
TriangleMesh Shuffled(const TriangleMesh& mesh, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<int> order(mesh.num_vertices());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);  // new index i holds old vertex order[i]
  std::vector<int> new_index(order.size());
  Vertices v(mesh.num_vertices(), 3);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    v.row(i) = mesh.vertices().row(order[i]);
    new_index[order[i]] = i;
  }
  std::vector<int> face_order(mesh.num_faces());
  std::iota(face_order.begin(), face_order.end(), 0);
  std::shuffle(face_order.begin(), face_order.end(), rng);
  Faces f(mesh.num_faces(), 3);
  for (int i = 0; i < mesh.num_faces(); ++i)
    for (int c = 0; c < 3; ++c) f(i, c) = new_index[mesh.faces()(face_order[i], c)];
  return TriangleMesh(v, f);
}

void ExpectSamePoses(const std::vector<RestingPose>& a, const std::vector<RestingPose>& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LE((a[i].down_P - b[i].down_P).norm(), tolerance) << "pose " << i;
    EXPECT_NEAR(a[i].probability, b[i].probability, tolerance) << "pose " << i;
    EXPECT_NEAR(a[i].height, b[i].height, tolerance) << "pose " << i;
    EXPECT_NEAR(a[i].margin, b[i].margin, tolerance) << "pose " << i;
    ASSERT_EQ(a[i].support_P.size(), b[i].support_P.size()) << "pose " << i;
    for (size_t k = 0; k < a[i].support_P.size(); ++k)
      EXPECT_LE((a[i].support_P[k] - b[i].support_P[k]).norm(), tolerance) << "pose " << i << " corner " << k;
    EXPECT_TRUE(a[i].X_TP.isApprox(b[i].X_TP, tolerance)) << "pose " << i;
  }
}

// Checks what every pose promises: unit down_P, the table frame, the support polygon on z = 0 and clockwise seen
// from above (counter-clockwise about down_P), the part above the table, positive margins.
void ExpectConsistentPoses(const TriangleMesh& mesh, const Eigen::Vector3d& com,
                           const std::vector<RestingPose>& poses) {
  const double size = mesh.bounds().diagonal().norm();
  for (size_t i = 0; i < poses.size(); ++i) {
    const RestingPose& p = poses[i];
    SCOPED_TRACE("pose " + std::to_string(i));
    EXPECT_NEAR(p.down_P.norm(), 1.0, 1e-12);
    EXPECT_GT(p.margin, 0);
    EXPECT_GT(p.probability, 0);
    ASSERT_GE(p.support_P.size(), 3u);
    const Eigen::Matrix3d R = p.X_TP.linear();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R * p.down_P - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
    EXPECT_LT((p.X_TP * com - Eigen::Vector3d(0, 0, p.height)).norm(), 1e-12 * size);
    double area = 0;  // signed, seen from above
    for (size_t k = 0; k < p.support_P.size(); ++k) {
      const Eigen::Vector3d a = p.X_TP * p.support_P[k], b = p.X_TP * p.support_P[(k + 1) % p.support_P.size()];
      EXPECT_NEAR(a.z(), 0, 1e-6 * size);
      area += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_LT(area, 0);
    for (int v = 0; v < mesh.num_vertices(); ++v)
      EXPECT_GE((p.X_TP * Eigen::Vector3d(mesh.vertices().row(v).transpose())).z(), -1e-9 * size);
    // The margin: the com's foot lies inside, `margin` from the nearest edge line.
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < p.support_P.size(); ++k) {
      const Eigen::Vector3d a = p.X_TP * p.support_P[k], b = p.X_TP * p.support_P[(k + 1) % p.support_P.size()];
      const Eigen::Vector2d e = (b - a).head<2>().normalized();
      nearest = std::min(nearest, -(e.x() * (0 - a.y()) - e.y() * (0 - a.x())));  // clockwise: inside on the right
    }
    EXPECT_NEAR(nearest, p.margin, 1e-9 * size);
  }
  if (!poses.empty()) {
    EXPECT_NEAR(Sum(poses), 1.0, 1e-12);
  }
  for (size_t i = 1; i < poses.size(); ++i) EXPECT_GE(poses[i - 1].probability, poses[i].probability - 1e-9);
}

// Solid angle of the rectangle [x0, x1] × [y0, y1] (in its own plane) seen from a point at distance d above the
// plane point (u, v): the signed sum of four rectangles with a corner at the foot, each atan(xy / (d √(x²+y²+d²))).
double RectangleSolidAngle(double x0, double x1, double y0, double y1, double u, double v, double d) {
  auto corner = [d](double x, double y) { return std::atan(x * y / (d * std::sqrt(x * x + y * y + d * d))); };
  return corner(x1 - u, y1 - v) - corner(x0 - u, y1 - v) - corner(x1 - u, y0 - v) + corner(x0 - u, y0 - v);
}

TEST(RestingPoses, CubeHasSixEqualPoses) {
  const TriangleMesh cube = MakeBox(0.02, 0.02, 0.02);
  const Eigen::Vector3d com(0.01, 0.01, 0.01);
  const auto poses = ComputeRestingPoses(cube, com);
  ASSERT_EQ(poses.size(), 6u);
  for (const auto& p : poses) {
    EXPECT_NEAR(p.probability, 1.0 / 6, 1e-12);
    EXPECT_NEAR(p.height, 0.01, 1e-15);
    EXPECT_NEAR(p.margin, 0.01, 1e-15);
    EXPECT_EQ(p.support_P.size(), 4u);  // the two triangles of a side merged into one square
  }
  // Ties in probability: ordered by down_P's z, then y, then x, smallest first.
  const std::vector<Eigen::Vector3d> order{{0, 0, -1}, {0, -1, 0}, {-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (size_t i = 0; i < 6; ++i) EXPECT_LT((poses[i].down_P - order[i]).norm(), 1e-12) << "pose " << i;
  // The support polygon starts at its lexicographically smallest corner.
  EXPECT_LT((poses[0].support_P[0] - Eigen::Vector3d::Zero()).norm(), 1e-15);
  ExpectConsistentPoses(cube, com, poses);
}

TEST(RestingPoses, LongBoxMatchesRectangleSolidAngles) {
  const double a = 0.3, b = 0.1, c = 0.05;
  const TriangleMesh box = MakeBox(a, b, c);
  const Eigen::Vector3d com(a / 2, b / 2, c / 2);
  const auto poses = ComputeRestingPoses(box, com);
  ASSERT_EQ(poses.size(), 6u);
  const double diagonal = std::sqrt(a * a + b * b + c * c);
  // A face of sides s × t at distance d/2 from the centre: Ω = 4 atan(s t / (d · diagonal)).
  auto probability = [&](double s, double t, double d) { return std::atan(s * t / (d * diagonal)) / kPi; };
  const double pz = probability(a, b, c), py = probability(a, c, b), px = probability(b, c, a);
  EXPECT_NEAR(2 * (px + py + pz), 1.0, 1e-14);
  EXPECT_NEAR(PoseFacing(poses, {0, 0, -1}).probability, pz, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {0, 0, 1}).probability, pz, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {0, -1, 0}).probability, py, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {0, 1, 0}).probability, py, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {-1, 0, 0}).probability, px, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {1, 0, 0}).probability, px, 1e-12);
  // The largest faces are the most likely: first the bottom, then the top (ties by down_P.z).
  EXPECT_LT((poses[0].down_P - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((poses[1].down_P - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_NEAR(poses[0].height, c / 2, 1e-15);
  EXPECT_NEAR(poses[0].margin, b / 2, 1e-15);
  ExpectConsistentPoses(box, com, poses);
}

TEST(RestingPoses, OffCentreComOnABox) {
  // Every face of a cuboid stays stable for any com inside (its foot on a face always lies inside the face); the
  // probabilities follow the off-centre solid angles.
  const double a = 0.3, b = 0.2, c = 0.1;
  const Eigen::Vector3d com(0.05, 0.15, 0.07);
  const auto poses = ComputeRestingPoses(MakeBox(a, b, c), com);
  ASSERT_EQ(poses.size(), 6u);
  const double fourpi = 4 * kPi;
  EXPECT_NEAR(PoseFacing(poses, {0, 0, -1}).probability,
              RectangleSolidAngle(0, a, 0, b, com.x(), com.y(), com.z()) / fourpi, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {0, 0, 1}).probability,
              RectangleSolidAngle(0, a, 0, b, com.x(), com.y(), c - com.z()) / fourpi, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {-1, 0, 0}).probability,
              RectangleSolidAngle(0, b, 0, c, com.y(), com.z(), com.x()) / fourpi, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {0, 1, 0}).probability,
              RectangleSolidAngle(0, a, 0, c, com.x(), com.z(), b - com.y()) / fourpi, 1e-12);
  EXPECT_NEAR(PoseFacing(poses, {-1, 0, 0}).margin, std::min({com.y(), b - com.y(), com.z(), c - com.z()}), 1e-15);
  ExpectConsistentPoses(MakeBox(a, b, c), com, poses);
}

// The box [0, 2] × [0, 1] × [0, 1] with its top edge at x = 2 chamfered at 45° (the cut from (1.5, ·, 1) to
// (2, ·, 0.5)): seven faces. Returns the outward normals and offsets (n · x <= offset) through the arguments.
TriangleMesh ChamferedBox(std::vector<Eigen::Vector3d>& normals, std::vector<double>& offsets) {
  std::vector<Eigen::Vector3d> points;
  for (double y : {0.0, 1.0})
    for (const Eigen::Vector2d& xz : {Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0), Eigen::Vector2d(2, 0.5),
                                      Eigen::Vector2d(1.5, 1), Eigen::Vector2d(0, 1)})
      points.emplace_back(xz.x(), y, xz.y());
  normals = {
      {0, 0, -1}, {0, 0, 1}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, Eigen::Vector3d(1, 0, 1) / std::sqrt(2)};
  offsets = {0, 1, 0, 2, 0, 1, 2.5 / std::sqrt(2)};
  return PointsOnly(points);
}

// The share of directions from `com` whose ray leaves the convex polytope {n_i · x <= offset_i} through face i:
// an estimate of solid angle / 4π independent of the triangle formula (a Fibonacci sphere of n directions).
std::vector<double> RayShares(const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& offsets,
                              const Eigen::Vector3d& com, int n) {
  std::vector<double> share(normals.size(), 0.0);
  const double golden = kPi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
    const Eigen::Vector3d d(r * std::cos(golden * i), r * std::sin(golden * i), z);
    int exit = -1;
    double t_min = std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < normals.size(); ++f) {
      const double along = normals[f].dot(d);
      if (along <= 0) continue;
      const double t = (offsets[f] - normals[f].dot(com)) / along;
      if (t < t_min) {
        t_min = t;
        exit = static_cast<int>(f);
      }
    }
    share[exit] += 1.0 / n;
  }
  return share;
}

TEST(RestingPoses, UnstableFacesDrainIntoTheirNeighbours) {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  const TriangleMesh part = ChamferedBox(normals, offsets);
  enum { kBottom, kTop, kMinusX, kPlusX, kMinusY, kPlusY, kChamfer };

  // The solid's own com: its foot on the chamfer lies beyond the chamfer's top edge, so the chamfer topples onto the
  // top face; the short +x end is still (narrowly) stable.
  const double removed = 0.125;  // the cut prism: triangle (1.5, 1), (2, 1), (2, 0.5) in xz, 1 deep
  const Eigen::Vector3d com =
      (2.0 * Eigen::Vector3d(1, 0.5, 0.5) - removed * Eigen::Vector3d(5.5 / 3, 0.5, 2.5 / 3)) / (2 - removed);
  auto poses = ComputeRestingPoses(part, com);
  ExpectConsistentPoses(part, com, poses);
  ASSERT_EQ(poses.size(), 6u);
  EXPECT_FALSE(HasPoseFacing(poses, normals[kChamfer]));
  auto share = RayShares(normals, offsets, com, 400000);
  for (int f : {kBottom, kMinusX, kPlusX, kMinusY, kPlusY})
    EXPECT_NEAR(PoseFacing(poses, normals[f]).probability, share[f], 2e-4) << "face " << f;
  EXPECT_NEAR(PoseFacing(poses, normals[kTop]).probability, share[kTop] + share[kChamfer], 2e-4);
  EXPECT_NEAR(PoseFacing(poses, normals[kPlusX]).margin, 0.5 - com.z(), 1e-12);

  // Raise the com: now the +x end topples onto the chamfer, which topples onto the top (a chain of two rolls).
  const Eigen::Vector3d high(com.x(), 0.5, 0.6);
  poses = ComputeRestingPoses(part, high);
  ExpectConsistentPoses(part, high, poses);
  ASSERT_EQ(poses.size(), 5u);
  EXPECT_FALSE(HasPoseFacing(poses, normals[kChamfer]));
  EXPECT_FALSE(HasPoseFacing(poses, normals[kPlusX]));
  share = RayShares(normals, offsets, high, 400000);
  EXPECT_NEAR(PoseFacing(poses, normals[kTop]).probability, share[kTop] + share[kChamfer] + share[kPlusX], 2e-4);
  EXPECT_NEAR(PoseFacing(poses, normals[kBottom]).probability, share[kBottom], 2e-4);
}

TEST(RestingPoses, PolygonalDiscRestsMostlyOnItsFlatFaces) {
  const double diameter = 0.078, thickness = 0.012;
  const TriangleMesh disc = Prism(64, diameter / 2, thickness);
  const Eigen::Vector3d com = CenterOfMass(disc);
  const auto poses = ComputeRestingPoses(disc, com);
  ASSERT_EQ(poses.size(), 66u);  // two flat faces and 64 sides, each side stable on its own
  EXPECT_LT((poses[0].down_P - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((poses[1].down_P - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_EQ(poses[0].support_P.size(), 64u);
  // Nearly the solid angle of the circumscribed disc: 2π (1 − h / √(h² + R²)) per face, h = half the thickness.
  const double h = thickness / 2, R = diameter / 2;
  const double disc_share = 0.5 * (1 - h / std::hypot(h, R));
  EXPECT_NEAR(poses[0].probability, disc_share, 0.01 * disc_share);
  EXPECT_NEAR(poses[0].probability, poses[1].probability, 1e-12);
  EXPECT_GT(poses[0].probability + poses[1].probability, 0.8);
  for (size_t i = 2; i < poses.size(); ++i) EXPECT_NEAR(poses[i].probability, poses[2].probability, 1e-12);
  EXPECT_NEAR(poses[0].margin, R * std::cos(kPi / 64), 1e-12);  // the inradius
  ExpectConsistentPoses(disc, com, poses);
}

TEST(RestingPoses, DeterministicAndIndependentOfVertexOrder) {
  const TriangleMesh disc = Prism(64, 0.039, 0.012);
  const Eigen::Vector3d com = CenterOfMass(disc);
  const auto first = ComputeRestingPoses(disc, com);
  const auto second = ComputeRestingPoses(disc, com);
  ExpectSamePoses(first, second, 0.0);
  for (unsigned seed : {1u, 2u, 3u}) ExpectSamePoses(first, ComputeRestingPoses(Shuffled(disc, seed), com), 1e-12);

  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  const TriangleMesh chamfered = ChamferedBox(normals, offsets);
  const Eigen::Vector3d c(0.9, 0.5, 0.5);
  const auto reference = ComputeRestingPoses(chamfered, c);
  for (unsigned seed : {4u, 5u}) ExpectSamePoses(reference, ComputeRestingPoses(Shuffled(chamfered, seed), c), 1e-12);

  // Real meshes: single-precision coordinates, many nearly coplanar hull triangles.
  const TriangleMesh nut = LoadMesh(TestData("hexnut_tn06_mm.obj"), "mm");
  const Eigen::Vector3d nut_com = nut.bounds().center();
  const auto nut_poses = ComputeRestingPoses(nut, nut_com);
  for (unsigned seed : {6u, 7u}) ExpectSamePoses(nut_poses, ComputeRestingPoses(Shuffled(nut, seed), nut_com), 1e-12);
  const TriangleMesh conrod = LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  const Eigen::Vector3d rod_com = conrod.bounds().center();
  ExpectSamePoses(ComputeRestingPoses(conrod, rod_com), ComputeRestingPoses(Shuffled(conrod, 8), rod_com), 1e-12);
}

TEST(RestingPoses, MergesNearlyCoplanarTrianglesWithinTheAngle) {
  // A unit cube whose top is a flat tent: a centre vertex lifted by 7e-7 tilts its four triangles by 1.4e-6 rad
  // (neighbours differ by 2e-6 rad; far corners lie 1.4e-6 off a triangle's plane, within 1e-6 × √3). Within the
  // default tolerances the top stays one face (a square); with the smallest angle it does not.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  points.emplace_back(0.5, 0.5, 1 + 7e-7);
  const TriangleMesh part = PointsOnly(points);
  const Eigen::Vector3d com(0.5, 0.5, 0.5);
  const auto merged = ComputeRestingPoses(part, com);
  ASSERT_EQ(merged.size(), 6u);
  EXPECT_EQ(PoseFacing(merged, {0, 0, 1}).support_P.size(), 4u);
  RestingPoseOptions fine;
  fine.coplanar_angle = 1e-6;
  const auto split = ComputeRestingPoses(part, com, fine);
  EXPECT_EQ(split.size(), 9u);  // the tent's four triangles are faces of their own, each stable
  ExpectConsistentPoses(part, com, split);
}

TEST(RestingPoses, HexNutRestsOnItsBigFaces) {
  // Its normals point inwards: the hull uses only the vertices, so that does not matter.
  const TriangleMesh nut = LoadMesh(TestData("hexnut_tn06_mm.obj"), "mm");
  const Eigen::Vector3d com = CenterOfMass(nut);
  const auto poses = ComputeRestingPoses(nut, com);
  ASSERT_GE(poses.size(), 2u);
  ExpectConsistentPoses(nut, com, poses);
  EXPECT_GT(std::abs(poses[0].down_P.z()), 0.999);
  EXPECT_GT(std::abs(poses[1].down_P.z()), 0.999);
  EXPECT_LT(poses[0].down_P.dot(poses[1].down_P), -0.999);
  EXPECT_GT(poses[0].probability + poses[1].probability, 0.5);
}

TEST(RestingPoses, ConrodRestsOnItsBigFaces) {
  const TriangleMesh conrod = LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  const Eigen::Vector3d com = CenterOfMass(conrod);
  const auto poses = ComputeRestingPoses(conrod, com);
  ASSERT_GE(poses.size(), 2u);
  ExpectConsistentPoses(conrod, com, poses);
  // The con-rod is flat across y (20 mm of its 142.5 × 20 × 50 mm).
  EXPECT_GT(std::abs(poses[0].down_P.y()), 0.999);
  EXPECT_GT(std::abs(poses[1].down_P.y()), 0.999);
  EXPECT_LT(poses[0].down_P.dot(poses[1].down_P), -0.999);
}

// Every chain of rolls ends on fine, nearly round hulls merged at the widest coplanar angle, with the com far off
// the axis: the poses cover the whole sphere of directions and every margin is >= 0.
TEST(RestingPoses, EveryRollEndsOnNearlyRoundHulls) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  RestingPoseOptions options;
  options.coplanar_angle = 0.01;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<Eigen::Vector3d> points;
    const int n = 200 + 40 * trial;  // points on a flattened ellipsoid, jittered off the surface
    for (int i = 0; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, ring = std::sqrt(1 - z * z), angle = 2.399963229728653 * i;
      const double jitter = 1 + 1e-4 * unit(random);
      points.emplace_back(0.06 * ring * std::cos(angle) * jitter, 0.03 * ring * std::sin(angle) * jitter,
                          0.01 * z * jitter);
    }
    Eigen::Vector3d com;  // inside, out to 95 % of the way to the surface
    do {
      com = Eigen::Vector3d(0.06 * unit(random), 0.03 * unit(random), 0.01 * unit(random));
    } while (com.cwiseQuotient(Eigen::Vector3d(0.06, 0.03, 0.01)).norm() > 0.95);
    const TriangleMesh hull = PointsOnly(points);
    std::vector<RestingPose> poses;
    ASSERT_NO_THROW(poses = ComputeRestingPoses(hull, com, options));
    ASSERT_FALSE(poses.empty());
    EXPECT_NEAR(Sum(poses), 1.0, 1e-9);
    for (const RestingPose& p : poses) EXPECT_GE(p.margin, 0);
  }
}

// Seven points of the solid wrapped around a damaged con-rod (one face index of data/conrod/conrod.ply changed),
// reduced from its hull: four nearly coplanar points at z = 11.05 mm are merged into one face, and two faces rolled
// onto each other (an internal error). Every roll now goes to a lower face.
TEST(RestingPoses, TwoFacesThatRollOntoEachOtherEndTheChain) {
  const std::vector<Eigen::Vector3d> points = {{-0.018005890368562493, -0.015789836727635415, -0.003759486931201985},
                                               {0.11373788676721999, 0.00962260533374265, 0.011046397363623107},
                                               {0.09092388135304573, -0.002585067938660201, 0.011046413247225386},
                                               {-0.02286160423321458, 0.007421666238428329, 0.010397227705569284},
                                               {0.09539264139604897, 0.006794627685623798, 0.011046510308897417},
                                               {-0.02492966546967142, -0.004152985701284683, 0.011046510308897419},
                                               {0.10073574739929232, 0.008980463109653228, -0.004987075401628647}};
  const Eigen::Vector3d com(0.037409077946547166, 8.61879792905236e-07, 1.4871426002418888e-06);
  std::vector<RestingPose> poses;
  ASSERT_NO_THROW(poses = ComputeRestingPoses(PointsOnly(points), com));
  ASSERT_FALSE(poses.empty());
  EXPECT_NEAR(Sum(poses), 1.0, 1e-9);
  for (const RestingPose& p : poses) EXPECT_GE(p.margin, 0);
}

TEST(RestingPoses, RejectsDegenerateInput) {
  const TriangleMesh cube = MakeBox();
  const Eigen::Vector3d centre(0.5, 0.5, 0.5);
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeRestingPoses(TriangleMesh(), centre), InputError, "has no triangles");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeRestingPoses(cube, Eigen::Vector3d(0.5, std::nan(""), 0.5)), InputError,
                                 "centre of mass must be finite");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeRestingPoses(cube, Eigen::Vector3d(2, 0.5, 0.5)), InputError,
                                 "lies outside the part's convex hull");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeRestingPoses(cube, Eigen::Vector3d(1, 0.5, 0.5)), InputError,
                                 "outside the part's convex hull or on its boundary");
  // A flat square (two triangles) and a flat box.
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeRestingPoses(MakeBox(1, 1, 0), Eigen::Vector3d(0.5, 0.5, 0)), InputError,
                                 "the part is flat");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeRestingPoses(PointsOnly({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), centre), InputError,
                                 "the part is flat");
  RestingPoseOptions options;
  for (double bad : {0.0, -1e-3, 0.5, std::numeric_limits<double>::infinity(), std::nan("")}) {
    options.coplanar_angle = bad;
    BESTPICK_EXPECT_THROWS_MESSAGE(ComputeRestingPoses(cube, centre, options), InputError,
                                   "coplanar angle must be in \\[1e-6, 0.01\\] rad");
  }
}

}  // namespace
}  // namespace bestpick::mesh
