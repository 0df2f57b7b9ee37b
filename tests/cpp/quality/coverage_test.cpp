#include "bestpick/quality/coverage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "test_util.hpp"

namespace bestpick::quality {
namespace {

using testing::MakeBox;
using testing::TestData;

constexpr double kPi = 3.14159265358979323846;

// The bar [0, 200] × [0, 20] × [0, 20] mm.
constexpr double kLength = 0.2, kWidth = 0.02;
mesh::TriangleMesh Bar() { return MakeBox(kLength, kWidth, kWidth); }
const double kBarArea = 4 * kLength * kWidth + 2 * kWidth * kWidth;

// A grasp across the bar's y faces at x = x0 (mid-height): pHg's x axis along +y, contacts on y = 0 and y = 20 mm.
Grasp AcrossBar(double x0, bool minus_side = true, bool plus_side = true) {
  Grasp g;
  g.X_PG.linear() << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // columns x = +y, y = +z, z = +x
  g.X_PG.translation() = Eigen::Vector3d(x0, kWidth / 2, kWidth / 2);
  std::vector<Eigen::Vector3d> points;
  if (minus_side) points.emplace_back(x0, 0, kWidth / 2);
  if (plus_side) points.emplace_back(x0, kWidth, kWidth / 2);
  g.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  g.normals.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) {
    g.points.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
    g.normals.row(static_cast<Eigen::Index>(i)) << 0, points[i].y() > 0 ? 1 : -1, 0;
  }
  return g;
}

std::vector<Grasp> AcrossBarAt(const std::vector<double>& xs) {
  std::vector<Grasp> grasps;
  for (double x : xs) grasps.push_back(AcrossBar(x));
  return grasps;
}

TEST(Coverage, GraspsAtOneEndLeaveTheOtherEndUncovered) {
  const std::vector<Grasp> grasps = AcrossBarAt({0.0, 0.01, 0.02, 0.03});
  const Coverage coverage = ComputeCoverage(Bar(), grasps);
  const double D = 0.1 * std::sqrt(kLength * kLength + 2 * kWidth * kWidth);
  EXPECT_DOUBLE_EQ(coverage.distance, D);
  EXPECT_EQ(coverage.num_grasps, 4);

  // Exactly: the grips are segments across y at z = 10 mm. On the z faces a point is covered up to
  // w = √(D² − (10 mm)²) past the last grip; on the y faces up to √(D² − (z − 10 mm)²); the x = 0 end is covered.
  const double h = kWidth / 2, w = std::sqrt(D * D - h * h);
  const double band = h * std::sqrt(D * D - h * h) + D * D * std::asin(h / D);  // ∫ √(D² − t²) dt over |t| <= h
  const double covered = 2 * kWidth * (0.03 + w) + 2 * (0.03 * kWidth + band) + kWidth * kWidth;
  EXPECT_NEAR(coverage.covered_fraction, covered / kBarArea, 0.003);
  EXPECT_LT(coverage.covered_fraction, 0.3);

  ASSERT_EQ(coverage.uncovered.size(), 1u);
  const UncoveredRegion& far = coverage.uncovered[0];
  EXPECT_NEAR(far.area_fraction, 1 - coverage.covered_fraction, 1e-12);
  // Its samples start just past x = 30 mm + w and reach the far end; they span the whole cross-section.
  EXPECT_GE(far.bounds_P.min().x(), 0.03 + w - 1e-9);
  EXPECT_LT(far.bounds_P.min().x(), 0.03 + w + 0.003);
  EXPECT_NEAR(far.bounds_P.max().x(), kLength, 1e-9);  // the far end face is sampled
  for (int k : {1, 2}) {
    EXPECT_NEAR(far.bounds_P.min()(k), 0, 0.002);
    EXPECT_NEAR(far.bounds_P.max()(k), kWidth, 0.002);
    EXPECT_NEAR(far.center_P(k), kWidth / 2, 0.001);
  }
  EXPECT_GT(far.center_P.x(), 0.11);
  EXPECT_LT(far.center_P.x(), 0.14);
}

TEST(Coverage, GraspsAlongTheBarCoverIt) {
  std::vector<double> xs;
  for (int i = 0; i <= 20; ++i) xs.push_back(0.01 * i);
  const Coverage coverage = ComputeCoverage(Bar(), AcrossBarAt(xs));
  EXPECT_EQ(coverage.covered_fraction, 1.0);
  EXPECT_TRUE(coverage.uncovered.empty());
  EXPECT_EQ(coverage.num_grasps, 21);
}

TEST(Coverage, NoGraspsLeaveTheWholePartUncovered) {
  const Coverage coverage = ComputeCoverage(Bar(), {});
  EXPECT_EQ(coverage.covered_fraction, 0.0);
  EXPECT_EQ(coverage.num_grasps, 0);
  ASSERT_EQ(coverage.uncovered.size(), 1u);
  EXPECT_EQ(coverage.uncovered[0].area_fraction, 1.0);
  const Eigen::AlignedBox3d bounds = Bar().bounds();
  EXPECT_LT((coverage.uncovered[0].bounds_P.min() - bounds.min()).norm(), 0.002);
  EXPECT_LT((coverage.uncovered[0].bounds_P.max() - bounds.max()).norm(), 0.002);
  EXPECT_LT((coverage.uncovered[0].center_P - bounds.center()).norm(), 1e-3);
}

TEST(Coverage, ExplicitDistance) {
  const std::vector<Grasp> grasps = AcrossBarAt({0.05, 0.1, 0.15});
  CoverageOptions options;
  options.distance = 0.005;
  const Coverage small = ComputeCoverage(Bar(), grasps, options);
  EXPECT_EQ(small.distance, 0.005);
  // D = 5 mm < 10 mm: only discs of radius D about each contact on the y faces.
  const double discs = 6 * kPi * 0.005 * 0.005;
  EXPECT_NEAR(small.covered_fraction, discs / kBarArea, 0.003);
  const Coverage automatic = ComputeCoverage(Bar(), grasps);
  EXPECT_GT(automatic.covered_fraction, 3 * small.covered_fraction);
  options.distance = automatic.distance;
  const Coverage same = ComputeCoverage(Bar(), grasps, options);
  EXPECT_EQ(same.covered_fraction, automatic.covered_fraction);
  EXPECT_EQ(same.uncovered.size(), automatic.uncovered.size());
}

TEST(Coverage, GripEnds) {
  CoverageOptions options;
  options.distance = 0.005;
  const double disc = kPi * 0.005 * 0.005 / kBarArea;
  const double both = ComputeCoverage(Bar(), {AcrossBar(0.1)}, options).covered_fraction;
  EXPECT_NEAR(both, 2 * disc, 0.001);
  // One side empty: the grip runs from the grasp centre (inside the bar, 10 mm from every face) to the contact.
  const double plus_only = ComputeCoverage(Bar(), {AcrossBar(0.1, false, true)}, options).covered_fraction;
  const double minus_only = ComputeCoverage(Bar(), {AcrossBar(0.1, true, false)}, options).covered_fraction;
  EXPECT_NEAR(plus_only, disc, 0.001);
  EXPECT_NEAR(minus_only, disc, 0.001);
  EXPECT_EQ(ComputeCoverage(Bar(), {AcrossBar(0.1, false, false)}, options).covered_fraction, 0.0);
  // Several contacts on one finger: their centroid is the grip's end.
  Grasp two = AcrossBar(0.1);
  two.points.resize(3, 3);
  two.points << 0.1, 0, 0.005, 0.1, 0, 0.015, 0.1, kWidth, 0.01;
  EXPECT_EQ(ComputeCoverage(Bar(), {two}, options).covered_fraction, both);
}

TEST(Coverage, RegionsLargestFirst) {
  // Grasps over x in [50, 80] mm leave two ends bare: the far one (x > ~100 mm) larger than the near one.
  const Coverage coverage = ComputeCoverage(Bar(), AcrossBarAt({0.05, 0.06, 0.07, 0.08}));
  ASSERT_EQ(coverage.uncovered.size(), 2u);
  EXPECT_GT(coverage.uncovered[0].area_fraction, coverage.uncovered[1].area_fraction);
  EXPECT_GT(coverage.uncovered[0].center_P.x(), 0.1);
  EXPECT_LT(coverage.uncovered[1].center_P.x(), 0.05);
  EXPECT_NEAR(coverage.uncovered[0].area_fraction + coverage.uncovered[1].area_fraction, 1 - coverage.covered_fraction,
              1e-12);
  // A bare gap smaller than 2 % of the area is not reported.
  std::vector<double> xs;
  for (int i = 0; i <= 20; ++i)
    if (i != 10) xs.push_back(0.01 * i);
  CoverageOptions options;
  options.distance = 0.0125;  // the gap at x = 100 mm: a narrow band on the z faces only
  const Coverage gap = ComputeCoverage(Bar(), AcrossBarAt(xs), options);
  EXPECT_LT(gap.covered_fraction, 1.0);
  EXPECT_TRUE(gap.uncovered.empty());
}

// n random grasps on a part: centres in `box`, random orientation, one contact ±half_width along x.
std::vector<Grasp> RandomGrasps(const Eigen::AlignedBox3d& box, int n, double half_width, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> gauss;
  std::vector<Grasp> grasps(n);
  for (int i = 0; i < n; ++i) {
    Grasp& g = grasps[i];
    g.id = i;
    const Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    g.X_PG.linear() = q.normalized().toRotationMatrix();
    g.X_PG.translation() = box.min() + box.sizes().cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    const Eigen::Vector3d x = g.X_PG.linear().col(0), c = g.X_PG.translation();
    g.points.resize(2, 3);
    g.points.row(0) = (c + half_width * x).transpose();
    g.points.row(1) = (c - half_width * x).transpose();
    g.normals = g.points;
  }
  return grasps;
}

// The covered share by brute force on independent random area-uniform samples.
double BruteForceCoverage(const mesh::TriangleMesh& part, const std::vector<Grasp>& grasps, double D, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> cumulative;
  double total = 0;
  for (int f = 0; f < part.num_faces(); ++f) cumulative.push_back(total += part.face_area(f));
  int covered = 0;
  for (int s = 0; s < n; ++s) {
    const int f = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), unit(rng) * total) -
                                   cumulative.begin());
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) {  // fold the square onto the triangle
      u = 1 - u;
      v = 1 - v;
    }
    const Eigen::Vector3d a = part.corner(f, 0);
    const Eigen::Vector3d p = a + u * (part.corner(f, 1) - a) + v * (part.corner(f, 2) - a);
    for (const Grasp& g : grasps) {
      // Both sides have one contact here: the grip is the segment between them.
      const Eigen::Vector3d a = g.points.row(1).transpose(), ab = (g.points.row(0) - g.points.row(1)).transpose();
      const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((p - a - t * ab).norm() <= D) {
        ++covered;
        break;
      }
    }
  }
  return static_cast<double>(covered) / n;
}

TEST(Coverage, MatchesBruteForceOnTheConrod) {
  const mesh::TriangleMesh conrod = mesh::LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  const std::vector<Grasp> grasps = RandomGrasps(conrod.bounds(), 12, 0.01, 3);
  const Coverage coverage = ComputeCoverage(conrod, grasps);
  const double brute = BruteForceCoverage(conrod, grasps, coverage.distance, 40000);
  EXPECT_GT(brute, 0.2);
  EXPECT_LT(brute, 0.9);
  EXPECT_NEAR(coverage.covered_fraction, brute, 0.012);  // 3σ of the random estimate plus the stratified one's error
  double regions = 0;
  for (const auto& r : coverage.uncovered) regions += r.area_fraction;
  EXPECT_LE(regions, 1 - coverage.covered_fraction + 1e-12);
}

TEST(Coverage, FastAndDeterministic) {
  const mesh::TriangleMesh conrod = mesh::LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  // The worst case: 20,000 grasps crowded into one end, so that samples stay uncovered and every grip does its
  // full walk (a set that covers everything stops early).
  Eigen::AlignedBox3d end = conrod.bounds();
  end.max().x() = end.min().x() + 0.3 * end.sizes().x();
  std::vector<Grasp> grasps = RandomGrasps(end, 20000, 0.01, 11);
  double best_ms = std::numeric_limits<double>::infinity();
  Coverage first;
  for (int run = 0; run < 3; ++run) {
    const auto start = std::chrono::steady_clock::now();
    first = ComputeCoverage(conrod, grasps);
    const std::chrono::duration<double, std::milli> elapsed = std::chrono::steady_clock::now() - start;
    best_ms = std::min(best_ms, elapsed.count());
  }
  std::cout << "coverage of 5000 samples by 20000 grasps at one end: " << best_ms << " ms, covered "
            << first.covered_fraction << ", " << first.uncovered.size() << " uncovered region(s)\n";
  EXPECT_LT(first.covered_fraction, 0.7);
  EXPECT_FALSE(first.uncovered.empty());
  EXPECT_LT(best_ms, 500);  // a few ms measured; generous for a loaded machine

  // The same grasps in another order: the same result to the bit.
  const Coverage again = ComputeCoverage(conrod, grasps);
  std::reverse(grasps.begin(), grasps.end());
  for (const Coverage& b : {again, ComputeCoverage(conrod, grasps)}) {
    EXPECT_EQ(first.covered_fraction, b.covered_fraction);
    ASSERT_EQ(first.uncovered.size(), b.uncovered.size());
    for (size_t i = 0; i < first.uncovered.size(); ++i) {
      EXPECT_EQ(first.uncovered[i].area_fraction, b.uncovered[i].area_fraction);
      EXPECT_EQ(first.uncovered[i].center_P, b.uncovered[i].center_P);
      EXPECT_EQ(first.uncovered[i].bounds_P.min(), b.uncovered[i].bounds_P.min());
      EXPECT_EQ(first.uncovered[i].bounds_P.max(), b.uncovered[i].bounds_P.max());
    }
  }
}

TEST(Coverage, RejectsBadInput) {
  const std::vector<Grasp> grasps = AcrossBarAt({0.1});
  CoverageOptions options;
  for (double bad : {-0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    options.distance = bad;
    BESTPICK_EXPECT_THROWS_MESSAGE(ComputeCoverage(Bar(), grasps, options), InputError,
                                   "the distance D must be finite and > 0");
  }
  options = {};
  for (int bad : {99, 0, -5, 20'000'000}) {
    options.samples = bad;
    BESTPICK_EXPECT_THROWS_MESSAGE(ComputeCoverage(Bar(), grasps, options), InputError,
                                   "number of samples must be in \\[100, 10000000\\], got " + std::to_string(bad));
  }
  options.samples = 100;
  EXPECT_NO_THROW(ComputeCoverage(Bar(), grasps, options));
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeCoverage(mesh::TriangleMesh(), grasps), InputError, "no surface area");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeCoverage(MakeBox(1, 0, 0), grasps), InputError, "no surface area");
  std::vector<Grasp> broken = grasps;
  broken[0].id = 7;
  broken[0].points(0, 2) = std::nan("");
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeCoverage(Bar(), broken), InputError,
                                 "grasp 0 \\(id 7\\) has a pose or contact points that are not finite");
}

}  // namespace
}  // namespace bestpick::quality
