#include "bestpick/mesh/skeleton.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/topology.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::ProjectData;
using testing::TestData;

// The box [0, sx] × [0, sy] × [0, sz] with each face cut into a grid of squares of side about `cell` (two right
// triangles each), welded and outward oriented: fine enough for the flow, which needs more than 12 triangles.
TriangleMesh MakeGridBox(double sx, double sy, double sz, double cell) {
  const std::array<double, 3> size{sx, sy, sz};
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::lround(size[a] / cell)));
  std::map<std::array<int, 3>, int> index;  // lattice point -> vertex
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  const auto vertex = [&](const std::array<int, 3>& q) {
    const auto [it, added] = index.emplace(q, static_cast<int>(points.size()));
    if (added) points.emplace_back(sx * q[0] / n[0], sy * q[1] / n[1], sz * q[2] / n[2]);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // (u, v, axis) is right-handed
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n[u]; ++i)
        for (int j = 0; j < n[v]; ++j) {
          const auto corner = [&](int di, int dj) {
            std::array<int, 3> q{};
            q[axis] = side * n[axis];
            q[u] = i + di;
            q[v] = j + dj;
            return vertex(q);
          };
          const int c00 = corner(0, 0), c10 = corner(1, 0), c11 = corner(1, 1), c01 = corner(0, 1);
          // Counter-clockwise seen from +axis on the far side, clockwise on the near side.
          if (side == 1) {
            triangles.push_back({c00, c10, c11});
            triangles.push_back({c00, c11, c01});
          } else {
            triangles.push_back({c00, c11, c10});
            triangles.push_back({c00, c01, c11});
          }
        }
  }
  Vertices vertices(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) vertices.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  Faces faces(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f)
    faces.row(static_cast<Eigen::Index>(f)) << triangles[f][0], triangles[f][1], triangles[f][2];
  return TriangleMesh(vertices, faces);
}

// Distance from p to the line through a with direction e (unit).
double DistanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& e) {
  const Eigen::Vector3d d = p - a;
  return (d - d.dot(e) * e).norm();
}

void ExpectInside(const Wireframe& w, const Eigen::AlignedBox3d& box, double slack) {
  const Eigen::AlignedBox3d grown(box.min().array() - slack, box.max().array() + slack);
  for (int i = 0; i < w.num_segments(); ++i) {
    EXPECT_TRUE(grown.contains(w.segments()[i].a)) << "segment " << i << " a = " << w.segments()[i].a.transpose();
    EXPECT_TRUE(grown.contains(w.segments()[i].b)) << "segment " << i << " b = " << w.segments()[i].b.transpose();
  }
}

void ExpectIdentical(const Wireframe& x, const Wireframe& y) {
  ASSERT_EQ(x.num_segments(), y.num_segments());
  for (int i = 0; i < x.num_segments(); ++i) {
    EXPECT_EQ(x.segments()[i].a, y.segments()[i].a) << "segment " << i;
    EXPECT_EQ(x.segments()[i].b, y.segments()[i].b) << "segment " << i;
  }
}

TEST(Skeleton, GridBoxHelperIsSolid) {
  const TriangleMesh box = MakeGridBox(0.2, 0.02, 0.02, 0.005);
  EXPECT_TRUE(AnalyzeTopology(box).is_solid()) << AnalyzeTopology(box).Summary();
  EXPECT_NEAR(AnalyzeTopology(box).signed_volume, 0.2 * 0.02 * 0.02, 1e-15);
}

TEST(Skeleton, LongBoxGivesItsAxis) {
  const TriangleMesh box = MakeGridBox(0.2, 0.02, 0.02, 0.005);
  SkeletonOptions options;
  options.segments = 1;
  const Wireframe w = ComputeSkeleton(box, options);
  ASSERT_EQ(w.num_segments(), 1);
  const Segment& s = w.segments()[0];
  const Eigen::Vector3d axis_point(0, 0.01, 0.01), e = Eigen::Vector3d::UnitX();
  EXPECT_LT(DistanceToLine(s.a, axis_point, e), 0.003) << s.a.transpose();
  EXPECT_LT(DistanceToLine(s.b, axis_point, e), 0.003) << s.b.transpose();
  EXPECT_GT(s.length(), 0.7 * 0.2);
  EXPECT_LT(s.length(), 0.2 + 1e-9);

  // More segments follow the same axis, and the same box 10 times smaller (2 cm) gives the same shape scaled.
  options.segments = 3;
  const Wireframe w3 = ComputeSkeleton(box, options);
  EXPECT_EQ(w3.num_segments(), 3);
  for (const Segment& t : w3.segments()) {
    EXPECT_LT(DistanceToLine(t.a, axis_point, e), 0.003);
    EXPECT_LT(DistanceToLine(t.b, axis_point, e), 0.003);
  }
  options.segments = 1;
  const Wireframe small = ComputeSkeleton(box.Scaled(0.1), options);
  ASSERT_EQ(small.num_segments(), 1);
  EXPECT_NEAR(small.segments()[0].length(), 0.1 * s.length(), 0.02 * s.length());
}

TEST(Skeleton, DemoConrodGivesFiveSegmentsInsideItsBounds) {
  const TriangleMesh conrod = LoadMesh(ProjectData("conrod/conrod.ply"));
  const Wireframe w = ComputeSkeleton(conrod);  // K = 5
  EXPECT_EQ(w.num_segments(), 5);
  ExpectInside(w, conrod.bounds(), 1e-6);
  // Along the shank: one segment runs mostly along x in the plane z = 0.
  bool shank = false;
  for (const Segment& s : w.segments()) {
    const Eigen::Vector3d d = (s.b - s.a).normalized();
    if (std::abs(d.x()) > 0.95 && s.length() > 0.03 && std::abs(s.a.z()) < 0.003 && std::abs(s.b.z()) < 0.003)
      shank = true;
  }
  EXPECT_TRUE(shank);
  ExpectIdentical(w, ComputeSkeleton(conrod));  // deterministic
}

TEST(Skeleton, CadConrodInInches) {
  const TriangleMesh conrod = LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  for (const int k : {1, 4}) {
    SkeletonOptions options;
    options.segments = k;
    const Wireframe w = ComputeSkeleton(conrod, options);
    EXPECT_EQ(w.num_segments(), k);
    ExpectInside(w, conrod.bounds(), 1e-6);
  }
}

TEST(Skeleton, RejectsBadInput) {
  const TriangleMesh box = MakeGridBox(0.2, 0.02, 0.02, 0.01);
  SkeletonOptions options;
  options.segments = 0;
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeSkeleton(box, options), InputError, "segments must be >= 1, got 0");
  options = {};
  options.spur_ratio = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeSkeleton(box, options), InputError, "spur_ratio");

  // Drop the two triangles of one grid square: open, with 4 boundary edges.
  Faces open(box.num_faces() - 2, 3);
  open = box.faces().bottomRows(box.num_faces() - 2);
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeSkeleton(TriangleMesh(box.vertices(), open)), InputError,
                                 "skeleton needs a closed mesh; this one is open \\(4 boundary edges");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeSkeleton(TriangleMesh()), InputError, "no faces");

  // One face flipped: not consistently oriented.
  Faces flipped = box.faces();
  std::swap(flipped(0, 1), flipped(0, 2));
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeSkeleton(TriangleMesh(box.vertices(), flipped)), InputError,
                                 "consistently oriented.*3 edges");
}

TEST(Skeleton, TwoComponentsEachGetTheirSkeleton) {
  const TriangleMesh box = MakeGridBox(0.1, 0.02, 0.02, 0.005);
  const TriangleMesh other = box.Transformed(Eigen::Isometry3d(Eigen::Translation3d(0, 0.1, 0)));
  Vertices v(2 * box.num_vertices(), 3);
  v << box.vertices(), other.vertices();
  Faces f(2 * box.num_faces(), 3);
  f << box.faces(), (box.faces().array() + box.num_vertices()).matrix();
  SkeletonOptions options;
  options.segments = 2;
  const Wireframe w = ComputeSkeleton(TriangleMesh(v, f), options);
  ASSERT_EQ(w.num_segments(), 2);
  std::vector<double> y;
  for (const Segment& s : w.segments()) {
    EXPECT_NEAR(s.a.y(), s.b.y(), 0.003);
    EXPECT_GT(s.length(), 0.05);
    y.push_back(s.a.y());
  }
  std::sort(y.begin(), y.end());
  EXPECT_NEAR(y[0], 0.01, 0.003);
  EXPECT_NEAR(y[1], 0.11, 0.003);
}

TEST(Skeleton, InwardNormalsGiveTheSameSkeleton) {
  const TriangleMesh box = MakeGridBox(0.2, 0.02, 0.02, 0.005);
  Faces inward = box.faces();
  inward.col(1).swap(inward.col(2));
  SkeletonOptions options;
  options.segments = 1;
  const Wireframe w = ComputeSkeleton(TriangleMesh(box.vertices(), inward), options);
  ASSERT_EQ(w.num_segments(), 1);
  EXPECT_GT(w.segments()[0].length(), 0.7 * 0.2);
}

}  // namespace
}  // namespace bestpick::mesh
