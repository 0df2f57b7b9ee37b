#include "bestpick/quality/epsilon.hpp"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "bestpick/core/error.hpp"
#include "test_util.hpp"

namespace bestpick::quality {
namespace {

struct Contacts {
  ContactMatrix points;
  ContactMatrix normals;
};

// Expects the fast and qhull values of q to be the same: both -1, or within 1e-9 relative.
void ExpectSameQ(double fast, double qhull, const std::string& what) {
  if (qhull < 0 || fast < 0) {
    EXPECT_EQ(fast, qhull) << what;
  } else {
    EXPECT_LE(std::abs(fast - qhull), 1e-9 * qhull) << what << ": fast " << fast << " qhull " << qhull;
  }
}

double Q(EpsilonEvaluator& evaluator, const Contacts& c, const Eigen::Vector3d& com, double rho, double mu, int edges,
         EpsilonMethod method) {
  EpsilonOptions options;
  options.mu = mu;
  options.cone_edges = edges;
  options.method = method;
  return evaluator.Evaluate(c.points, c.normals, com, rho, options);
}

// Fast vs qhull on one set; returns the qhull value.
double CompareMethods(EpsilonEvaluator& evaluator, const Contacts& c, const Eigen::Vector3d& com, double rho, double mu,
                      int edges, const std::string& what) {
  const double fast = Q(evaluator, c, com, rho, mu, edges, EpsilonMethod::kFast);
  const double qhull = Q(evaluator, c, com, rho, mu, edges, EpsilonMethod::kQhull);
  ExpectSameQ(fast, qhull, what);
  return qhull;
}

// n contacts on a sphere of radius r about the origin, outward normals.
Contacts SphereContacts(int n, double r, std::mt19937& rng) {
  std::normal_distribution<double> gauss;
  Contacts c{ContactMatrix(n, 3), ContactMatrix(n, 3)};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    c.points.row(i) = r * d.transpose();
    c.normals.row(i) = d.transpose();
  }
  return c;
}

// n contacts on the surface of the box [-a, a] (half extents), outward face normals.
Contacts BoxContacts(int n, const Eigen::Vector3d& a, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> face(0, 5);
  Contacts c{ContactMatrix(n, 3), ContactMatrix(n, 3)};
  for (int i = 0; i < n; ++i) {
    const int f = face(rng), axis = f / 2;
    const double sign = f % 2 ? 1.0 : -1.0;
    Eigen::Vector3d p(unit(rng) * a.x(), unit(rng) * a.y(), unit(rng) * a.z());
    p(axis) = sign * a(axis);
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    normal(axis) = sign;
    c.points.row(i) = p.transpose();
    c.normals.row(i) = normal.transpose();
  }
  return c;
}

// A parallel-jaw grasp of the box [-a, a] across its ±x faces: k contacts per face at the given (y, z).
Contacts BoxPinch(const Eigen::Vector3d& a, const std::vector<Eigen::Vector2d>& yz) {
  const int k = static_cast<int>(yz.size());
  Contacts c{ContactMatrix(2 * k, 3), ContactMatrix(2 * k, 3)};
  for (int i = 0; i < k; ++i) {
    c.points.row(i) << a.x(), yz[i].x(), yz[i].y();
    c.normals.row(i) << 1, 0, 0;
    c.points.row(k + i) << -a.x(), yz[i].x(), yz[i].y();
    c.normals.row(k + i) << -1, 0, 0;
  }
  return c;
}

const Eigen::Vector3d kHalf(0.03, 0.02, 0.05);
const double kRho = kHalf.norm();

TEST(EpsilonQuality, BoxGrippedAcrossParallelFacesIsStable) {
  EpsilonEvaluator evaluator;
  // Three contacts per finger pad, not collinear: a finite patch on each face.
  const Contacts c = BoxPinch(kHalf, {{-0.01, -0.01}, {0.01, -0.01}, {0.0, 0.012}});
  const double q = CompareMethods(evaluator, c, Eigen::Vector3d::Zero(), kRho, 0.5, 8, "box pinch");
  EXPECT_GT(q, 0.0);
  // The pure squeeze direction cannot give more than the friction-free share: q < |f_tangential| · ... ≤ μ.
  EXPECT_LT(q, 0.5);
  // More friction, a wider cone: a larger q.
  const double q_more = CompareMethods(evaluator, c, Eigen::Vector3d::Zero(), kRho, 0.8, 8, "box pinch, mu 0.8");
  EXPECT_GT(q_more, q);
  // The free function gives the same value as the evaluator.
  EXPECT_EQ(EpsilonQuality(c.points, c.normals, Eigen::Vector3d::Zero(), kRho),
            q > 0 ? Q(evaluator, c, Eigen::Vector3d::Zero(), kRho, 0.5, 8, EpsilonMethod::kFast) : -1.0);
}

TEST(EpsilonQuality, TwoOpposedPointContactsAreRankDeficient) {
  EpsilonEvaluator evaluator;
  const Contacts c = BoxPinch(kHalf, {{0.0, 0.0}});
  for (const EpsilonMethod method : {EpsilonMethod::kFast, EpsilonMethod::kQhull})
    EXPECT_EQ(Q(evaluator, c, Eigen::Vector3d::Zero(), kRho, 0.5, 8, method), -1.0);
  EXPECT_EQ(evaluator.stats().rank_deficient, 2);
}

TEST(EpsilonQuality, SingleContactAndEmptySetAreNotClosed) {
  EpsilonEvaluator evaluator;
  ContactMatrix p(1, 3), n(1, 3);
  p << 0.03, 0, 0;
  n << 1, 0, 0;
  EXPECT_EQ(evaluator.Evaluate(p, n, Eigen::Vector3d::Zero(), kRho), -1.0);
  const ContactMatrix none(0, 3);
  EXPECT_EQ(evaluator.Evaluate(none, none, Eigen::Vector3d::Zero(), kRho), -1.0);
}

TEST(EpsilonQuality, FrictionlessPinchIsNotClosed) {
  EpsilonEvaluator evaluator;
  const Contacts c = BoxPinch(kHalf, {{-0.01, -0.01}, {0.01, -0.01}, {0.0, 0.012}});
  for (const EpsilonMethod method : {EpsilonMethod::kFast, EpsilonMethod::kQhull})
    EXPECT_EQ(Q(evaluator, c, Eigen::Vector3d::Zero(), kRho, 0.0, 8, method), -1.0);
}

TEST(EpsilonQuality, FastAgreesWithQhullOnRandomContacts) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> contacts(2, 20), edges(4, 12);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  EpsilonEvaluator evaluator;
  int closed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    int n = contacts(rng), m = edges(rng);
    while (n * m > 56) (m > 4 ? m : n) -= 1;  // keeps the qhull reference fast (it takes ~ms per set)
    const bool sphere = trial % 2 == 0;
    const Contacts c = sphere ? SphereContacts(n, 0.04, rng) : BoxContacts(n, kHalf, rng);
    const Eigen::Vector3d com = sphere ? Eigen::Vector3d(0.002, -0.001, 0.003) : Eigen::Vector3d(0.001, 0, -0.002);
    const double q =
        CompareMethods(evaluator, c, com, sphere ? 0.045 : kRho, mu(rng), m,
                       "trial " + std::to_string(trial) + " n " + std::to_string(n) + " m " + std::to_string(m));
    closed += q > 0;
  }
  EXPECT_GT(closed, 10);  // the comparison covers force-closed sets, not only -1 ones
  EXPECT_EQ(evaluator.stats().fallbacks, 0);
}

TEST(EpsilonQuality, FastAgreesWithQhullOnDegenerateContacts) {
  std::mt19937 rng(5);
  EpsilonEvaluator evaluator;
  const Eigen::Vector3d com(0.001, 0.002, 0);
  auto both = [&](const Contacts& c, double mu, int edges, const std::string& what) {
    return CompareMethods(evaluator, c, com, 0.05, mu, edges, what);
  };
  // Coplanar contacts: points and normals in the plane z = 0 (a planar section of a cylinder).
  Contacts planar{ContactMatrix(5, 3), ContactMatrix(5, 3)};
  for (int i = 0; i < 5; ++i) {
    const double theta = 2 * M_PI * i / 5 + 0.1;
    planar.normals.row(i) << std::cos(theta), std::sin(theta), 0;
    planar.points.row(i) = 0.02 * planar.normals.row(i);
  }
  EXPECT_GT(both(planar, 0.5, 6, "coplanar"), 0.0);
  // Collinear contacts along the z axis with normals pointing around it.
  Contacts line{ContactMatrix(6, 3), ContactMatrix(6, 3)};
  for (int i = 0; i < 6; ++i) {
    const double theta = 2 * M_PI * i / 6;
    line.points.row(i) << 0, 0, 0.01 * (i - 2.5);
    line.normals.row(i) << std::cos(theta), std::sin(theta), 0.3;
  }
  both(line, 0.6, 6, "collinear");
  // Duplicated and nearly duplicated contacts (1e-12 apart) of a force-closed set.
  const Contacts base = SphereContacts(5, 0.04, rng);
  Contacts doubled{ContactMatrix(10, 3), ContactMatrix(10, 3)};
  doubled.points << base.points, base.points;
  doubled.normals << base.normals, base.normals;
  const double q_base = both(base, 0.7, 6, "base");
  EXPECT_EQ(both(doubled, 0.7, 6, "duplicated"), q_base);
  Contacts near = doubled;
  near.points.bottomRows(5).array() += 1e-12;
  near.normals.bottomRows(5).array() += 1e-12;
  const double q_near = both(near, 0.7, 6, "nearly duplicated");
  if (q_base > 0) EXPECT_NEAR(q_near, q_base, 1e-9 * q_base);
  // A single contact repeated, and μ = 0 with many contacts (each cone collapses to its normal).
  Contacts same{ContactMatrix(4, 3), ContactMatrix(4, 3)};
  same.points.rowwise() = base.points.row(0);
  same.normals.rowwise() = base.normals.row(0);
  EXPECT_EQ(both(same, 0.5, 8, "one contact repeated"), -1.0);
  both(SphereContacts(8, 0.04, rng), 0.0, 4, "frictionless");
  // Contacts all on one side (normals with z > 0): never closed, and settled without any hull.
  Contacts one_sided = SphereContacts(8, 0.04, rng);
  for (int i = 0; i < 8; ++i) {
    one_sided.normals(i, 2) = std::abs(one_sided.normals(i, 2)) + 1.5;  // within 34° of +z, μ = 0.8: 39°
    one_sided.normals.row(i).normalize();
    one_sided.points.row(i) = 0.04 * one_sided.normals.row(i);
  }
  evaluator.ResetStats();
  EXPECT_EQ(both(one_sided, 0.8, 6, "one-sided"), -1.0);
  EXPECT_EQ(evaluator.stats().separated, 1);
  EXPECT_EQ(evaluator.stats().polytopes, 0);
  EXPECT_EQ(evaluator.stats().fallbacks, 0);
}

TEST(EpsilonQuality, TranslationLeavesQUnchanged) {
  std::mt19937 rng(11);
  EpsilonEvaluator evaluator;
  const Eigen::Vector3d com(0.002, -0.001, 0.001), shift(0.4, -0.25, 0.7);
  int closed = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Contacts c = SphereContacts(6, 0.04, rng);
    const double q = Q(evaluator, c, com, 0.045, 0.6, 8, EpsilonMethod::kFast);
    c.points.rowwise() += shift.transpose();
    const double q_moved = Q(evaluator, c, com + shift, 0.045, 0.6, 8, EpsilonMethod::kFast);
    if (q < 0) {
      EXPECT_EQ(q_moved, -1.0);
    } else {
      EXPECT_NEAR(q_moved, q, 1e-12 * q);
      ++closed;
    }
  }
  EXPECT_GT(closed, 3);
}

TEST(EpsilonQuality, RotationChangesQOnlyWithinTheConeDiscretisation) {
  std::mt19937 rng(13);
  EpsilonEvaluator evaluator;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d com(0.002, -0.001, 0.001);
  EpsilonOptions options;
  options.cone_edges = 16;
  options.mu = 0.5;
  int closed = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Contacts c = SphereContacts(5, 0.04, rng);
    const Contacts r{c.points * rotation.transpose(), c.normals * rotation.transpose()};
    // With the cone basis carried along (the wrenches rotated as a whole), q is the same to rounding.
    const WrenchMatrix w = ContactWrenches(c.points, c.normals, com, 0.045, options);
    Eigen::Matrix<double, 6, 6> rotate = Eigen::Matrix<double, 6, 6>::Zero();
    rotate.topLeftCorner<3, 3>() = rotation;
    rotate.bottomRightCorner<3, 3>() = rotation;
    const double q = evaluator.EvaluateWrenches(w);
    const double q_carried = evaluator.EvaluateWrenches(rotate * w);
    if (q < 0) {
      EXPECT_EQ(q_carried, -1.0);
      continue;
    }
    ++closed;
    EXPECT_NEAR(q_carried, q, 1e-12 * q);
    // With the fixed tangent rule the cone polygon turns about each normal: q moves, but only by about the gap
    // between a 16-gon and its circle (1 − cos(π/16) ≈ 2 %).
    const double q_rule = evaluator.Evaluate(r.points, r.normals, rotation * com, 0.045, options);
    EXPECT_NEAR(q_rule, q, 0.05 * q);
  }
  EXPECT_GT(closed, 1);
}

TEST(EpsilonQuality, ContactWrenchesFollowTheTangentRule) {
  ContactMatrix p(2, 3), n(2, 3);
  p << 0.03, 0, 0, 0, 0.02, 0;
  n << 2, 0, 0, 0, 1, 0;  // not unit: normalised
  EpsilonOptions options;
  options.cone_edges = 4;
  options.mu = 0.5;
  const WrenchMatrix w = ContactWrenches(p, n, Eigen::Vector3d::Zero(), 0.1, options);
  ASSERT_EQ(w.rows(), 6);
  ASSERT_EQ(w.cols(), 8);
  // Contact 0: n = −x, |n_x| >= 0.9 so k = y, t1 = n × y = −z, t2 = n × t1 = −y; edge 0 is n + μ t1.
  Eigen::Matrix<double, 6, 1> expected;
  expected << -1, 0, -0.5, 0, 0.03 * 0.5 / 0.1, 0;
  EXPECT_TRUE(w.col(0).isApprox(expected, 1e-15)) << w.col(0).transpose();
  // Edge 1 (α = π/2) is n + μ t2 = (−1, −0.5, 0), torque (0.03, 0, 0) × f / ρ = (0, 0, −0.15).
  expected << -1, -0.5, 0, 0, 0, -0.15;
  EXPECT_TRUE(w.col(1).isApprox(expected, 1e-15)) << w.col(1).transpose();
  // Contact 1: n = −y, |n_x| < 0.9 so k = x, t1 = n × x = +z.
  expected << 0, -1, 0.5, 0.02 * 0.5 / 0.1, 0, 0;
  EXPECT_TRUE(w.col(4).isApprox(expected, 1e-15)) << w.col(4).transpose();
}

TEST(EpsilonQuality, DegenerateInputsPrintNothing) {
  EpsilonEvaluator evaluator;
  std::mt19937 rng(17);
  std::normal_distribution<double> gauss;
  WrenchMatrix flat(6, 30), thin(6, 30), line(6, 12);
  for (int j = 0; j < 30; ++j)
    for (int k = 0; k < 6; ++k) {
      flat(k, j) = k == 5 ? 0.0 : gauss(rng);                // exactly rank 5
      thin(k, j) = k == 5 ? 1e-7 * gauss(rng) : gauss(rng);  // passes the rank test, nearly flat for qhull
    }
  for (int j = 0; j < 12; ++j) line.col(j) = (j - 5.5) * Eigen::Matrix<double, 6, 1>::Ones();
  const Contacts pinch = BoxPinch(kHalf, {{0.0, 0.0}});
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  double thin_fast = 0, thin_qhull = 0;
  for (const EpsilonMethod method : {EpsilonMethod::kFast, EpsilonMethod::kQhull}) {
    EXPECT_EQ(evaluator.EvaluateWrenches(flat, method), -1.0);
    EXPECT_EQ(evaluator.EvaluateWrenches(line, method), -1.0);
    EXPECT_EQ(evaluator.EvaluateWrenches(WrenchMatrix(6, 0), method), -1.0);
    EXPECT_EQ(Q(evaluator, pinch, Eigen::Vector3d::Zero(), kRho, 0.5, 8, method), -1.0);
    (method == EpsilonMethod::kFast ? thin_fast : thin_qhull) = evaluator.EvaluateWrenches(thin, method);
  }
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  // The nearly flat set: q at most the slab half-width, the same on both paths (or -1 on both).
  EXPECT_LE(thin_qhull, 1e-6);
  EXPECT_LE(thin_fast, 1e-6);
  EXPECT_EQ(thin_fast > 0, thin_qhull > 0);
}

TEST(EpsilonQuality, EvaluatorResultsDoNotDependOnHistory) {
  std::mt19937 rng(19);
  EpsilonEvaluator evaluator;
  const Contacts a = SphereContacts(6, 0.04, rng), b = SphereContacts(9, 0.04, rng);
  const Eigen::Vector3d com = Eigen::Vector3d::Zero();
  const double qa = Q(evaluator, a, com, 0.045, 0.5, 8, EpsilonMethod::kFast);
  Q(evaluator, b, com, 0.045, 0.9, 5, EpsilonMethod::kFast);
  Q(evaluator, b, com, 0.045, 0.9, 5, EpsilonMethod::kQhull);
  EXPECT_EQ(Q(evaluator, a, com, 0.045, 0.5, 8, EpsilonMethod::kFast), qa);
  EXPECT_EQ(EpsilonQuality(a.points, a.normals, com, 0.045), qa);
  EpsilonEvaluator moved = std::move(evaluator);
  EXPECT_EQ(Q(moved, a, com, 0.045, 0.5, 8, EpsilonMethod::kFast), qa);
}

TEST(EpsilonQuality, BadInputsThrowInputError) {
  ContactMatrix p(2, 3), n(2, 3), n1(1, 3);
  p << 0.03, 0, 0, -0.03, 0, 0;
  n << 1, 0, 0, -1, 0, 0;
  n1 << 1, 0, 0;
  const Eigen::Vector3d com = Eigen::Vector3d::Zero();
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, n1, com, 0.1), InputError, "same number of rows.*2 points.*1");
  ContactMatrix bad = p;
  bad(1, 2) = std::nan("");
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(bad, n, com, 0.1), InputError, "points row 1 is not finite");
  bad = n;
  bad(0, 0) = INFINITY;
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, bad, com, 0.1), InputError, "normals row 0 is not finite");
  bad.setZero();
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, bad, com, 0.1), InputError, "normals row 0 is zero");
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, n, com, 0.0), InputError, "rho .*> 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, n, com, std::nan("")), InputError, "rho .*finite");
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, n, Eigen::Vector3d(0, NAN, 0), 0.1), InputError,
                                 "center must be finite");
  EpsilonOptions options;
  options.mu = -0.1;
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, n, com, 0.1, options), InputError, "mu .*>= 0");
  options.mu = 0.5;
  options.cone_edges = 2;
  BESTPICK_EXPECT_THROWS_MESSAGE(EpsilonQuality(p, n, com, 0.1, options), InputError, "cone_edges must be >= 3, got 2");
  BESTPICK_EXPECT_THROWS_MESSAGE(ContactWrenches(p, n, com, -1.0), InputError, "rho");
  WrenchMatrix w = WrenchMatrix::Ones(6, 8);
  w(3, 4) = NAN;
  EpsilonEvaluator evaluator;
  BESTPICK_EXPECT_THROWS_MESSAGE(evaluator.EvaluateWrenches(w), InputError, "wrenches must be finite");
}

}  // namespace
}  // namespace bestpick::quality
