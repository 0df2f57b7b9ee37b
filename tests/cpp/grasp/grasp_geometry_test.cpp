#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/grasp/cross_section.hpp"
#include "bestpick/grasp/feasibility.hpp"
#include "bestpick/grasp/pad_contacts.hpp"
#include "bestpick/grasp/sampling_grid.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/quality/epsilon.hpp"
#include "mesh/solid_test_meshes.hpp"
#include "test_util.hpp"

namespace bestpick::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

mesh::Wireframe OneSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return mesh::Wireframe({{a, b}}); }

using testing::CentredBox;

TEST(SamplingGrid, StepsDivideTheirRangesAndPosesFollowDesign) {
  const SamplingGrid grid(OneSegment({0, 0, 0}, {0.1, 0, 0}), 0.003, 0.25);
  EXPECT_EQ(grid.num_positions(0), 34);  // ⌊0.1 / 0.003⌋ + 1
  EXPECT_EQ(grid.n_theta(), 24);         // 4K, K = round(π / (2 · 0.25)) = 6
  EXPECT_EQ(grid.n_phi(), 13);           // 2K + 1
  EXPECT_NEAR(grid.delta_theta() * grid.n_theta(), 2 * kPi, 1e-12);
  EXPECT_NEAR(grid.delta_phi() * (grid.n_phi() - 1), kPi, 1e-12);
  EXPECT_EQ(grid.delta_theta(), grid.delta_phi());
  EXPECT_EQ(grid.num_samples(), 34 * 24 * 13);

  // e = x, u0 = e × z = −y. θ = 0, φ = 0: pinch −y, approach along e.
  const Eigen::Isometry3d p0 = grid.Pose({0, 0, 0, 0});
  EXPECT_LT((p0.linear().col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((p0.linear().col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  for (std::int64_t s = 0; s < grid.num_samples(); s += 97) {
    const GridIndex i = grid.Index(s);
    EXPECT_EQ(grid.Linear(i), s);
    const Eigen::Isometry3d pose = grid.Pose(i);
    EXPECT_LT((pose.linear().transpose() * pose.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_GT(pose.linear().determinant(), 0);
    EXPECT_NEAR(pose.linear().col(0).dot(Eigen::Vector3d::UnitX()), 0, 1e-12);  // pinch ⊥ segment
    EXPECT_NEAR(pose.translation().x(), i.m * 0.003, 1e-15);
  }
  // A segment along z takes u0 = e × x.
  const SamplingGrid vertical(OneSegment({0, 0, 0}, {0, 0, 0.01}), 0.003, 0.5);
  EXPECT_LT((vertical.Pose({0, 0, 0, 0}).linear().col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
}

// The grid is closed under the mirror twin for every nominal step: K = round(π / (2Δ)), n_θ = 4K, n_φ = 2K + 1;
// θ = 0, π/2, π, 3π/2 and φ = π/2 are on it; the twin is the pose turned by π about y, exactly, and an involution.
TEST(SamplingGrid, ClosedUnderTheTwinMapForEveryStep) {
  for (const double step : {0.05, 0.11, 0.25, 0.2999, 0.3, 0.45, 0.7, 1.0, 1.6, 3.0}) {
    const SamplingGrid grid(OneSegment({0.01, -0.02, 0.03}, {0.05, 0.04, 0.01}), 0.004, step);
    const int K = std::max(1, static_cast<int>(std::lround(kPi / (2 * step))));
    ASSERT_EQ(grid.n_theta(), 4 * K) << step;
    ASSERT_EQ(grid.n_phi(), 2 * K + 1) << step;
    EXPECT_NEAR(grid.delta_theta(), kPi / (2 * K), 1e-15);
    EXPECT_EQ(grid.delta_theta(), grid.delta_phi());
    EXPECT_NEAR(K * grid.delta_phi(), kPi / 2, 1e-14);    // φ = π/2 on the grid
    EXPECT_NEAR(2 * K * grid.delta_theta(), kPi, 1e-14);  // θ = π on the grid
    EXPECT_EQ(grid.num_canonical() * 2, grid.num_samples());
    std::set<std::int64_t> seen;
    for (std::int64_t c = 0; c < grid.num_canonical(); ++c) {
      const std::int64_t s = grid.CanonicalSample(c);
      const GridIndex i = grid.Index(s);
      ASSERT_TRUE(grid.IsCanonical(i));
      const GridIndex t = grid.Twin(i);
      ASSERT_FALSE(grid.IsCanonical(t));
      ASSERT_EQ(grid.Twin(t), i);
      EXPECT_EQ(t.m, i.m);
      EXPECT_EQ(t.k, i.k + 2 * K);
      EXPECT_EQ(t.j, 2 * K - i.j);
      seen.insert(s);
      seen.insert(grid.Linear(t));
      if (c % 7) continue;
      // The twin's pose is the pose turned by π about its own y axis: same origin, same y, x and z negated, bit
      // for bit; and (up to rounding) the grid's own formula at θ + π, π − φ.
      const Eigen::Isometry3d pose = grid.Pose(i), twin = grid.Pose(t);
      EXPECT_EQ(twin.translation(), pose.translation());
      EXPECT_EQ(twin.linear().col(1), pose.linear().col(1));
      EXPECT_EQ(twin.linear().col(0), (-pose.linear().col(0)).eval());
      EXPECT_EQ(twin.linear().col(2), (-pose.linear().col(2)).eval());
      const Eigen::Isometry3d turned = pose * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY());
      EXPECT_LT((turned.matrix() - twin.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    }
    EXPECT_EQ(static_cast<std::int64_t>(seen.size()), grid.num_samples());  // every sample is in exactly one pair
  }
}

TEST(SamplingGrid, NeighboursWrapInThetaOnly) {
  const SamplingGrid grid(OneSegment({0, 0, 0}, {0.03, 0, 0}), 0.003, 0.5);
  const GridIndex corner{0, 0, 0, 0};
  EXPECT_FALSE(grid.Neighbour(corner, -1, 0, 0));
  EXPECT_FALSE(grid.Neighbour(corner, 0, 0, -1));
  const auto wrapped = grid.Neighbour(corner, 0, -1, 0);
  ASSERT_TRUE(wrapped);
  EXPECT_EQ(wrapped->k, grid.n_theta() - 1);
  const GridIndex last{0, grid.num_positions(0) - 1, 3, grid.n_phi() - 1};
  EXPECT_FALSE(grid.Neighbour(last, 1, 0, 0));
  EXPECT_FALSE(grid.Neighbour(last, 0, 0, 1));
  EXPECT_TRUE(grid.Neighbour(last, -1, 1, -1));
  BESTPICK_EXPECT_THROWS_MESSAGE(SamplingGrid(OneSegment({0, 0, 0}, {1, 0, 0}), 0, 0.1), InputError, "step");
}

TEST(SamplingGrid, StencilPoseMatchesTheGridAtHalfPi) {
  // At φ = π/2 the gripper's y axis is the segment axis: the pose-only stencil must land on the grid neighbours.
  const SamplingGrid grid(OneSegment({0.01, 0.02, 0}, {0.05, 0.04, 0.01}), 0.003, 0.3);
  ASSERT_EQ((grid.n_phi() - 1) % 2, 0);
  const GridIndex i{0, 4, 5, (grid.n_phi() - 1) / 2};
  for (int dm = -1; dm <= 1; ++dm)
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj) {
        const Eigen::Isometry3d expected = grid.Pose(*grid.Neighbour(i, dm, dk, dj));
        const Eigen::Isometry3d stencil =
            StencilPose(grid.Pose(i), dm, dk, dj, grid.step(), grid.delta_theta(), grid.delta_phi());
        EXPECT_LT((expected.matrix() - stencil.matrix()).cwiseAbs().maxCoeff(), 1e-12) << dm << dk << dj;
      }
}

TEST(MeanSurfaceDistance, CylinderLikeBoxAroundItsAxis) {
  // A thin square plate's surface is at mean distance ≈ its half-thickness from a segment through its middle.
  const auto plate = CentredBox(1.0, 1.0, 0.002);
  const double r = MeanSurfaceDistance(plate, OneSegment({-0.5, 0, 0}, {0.5, 0, 0}));
  EXPECT_GT(r, 0.2);
  EXPECT_LT(r, 0.3);  // the mean |y| over the square is 0.25
}

TEST(TriangleBvh, ContainsAndPlaneQueryAgreeWithBruteForce) {
  const auto conrod = mesh::MakeConrod();
  const mesh::TriangleBvh bvh(conrod);
  EXPECT_TRUE(bvh.Contains(Eigen::Vector3d(0.06, 0, 0.0)));       // in the web
  EXPECT_FALSE(bvh.Contains(Eigen::Vector3d(0, 0, 0)));           // in the big-end bore
  EXPECT_TRUE(bvh.Contains(Eigen::Vector3d(-0.0275, 0, 0.005)));  // in the big-end ring
  EXPECT_FALSE(bvh.Contains(Eigen::Vector3d(0.06, 0, 0.008)));    // in the pocket
  EXPECT_FALSE(bvh.Contains(Eigen::Vector3d(0.3, 0, 0)));
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1).normalized();
  const Eigen::Vector3d center(0.05, 0.01, 0.0);
  std::vector<int> near;
  bvh.TrianglesNearPlane(n, n.dot(center), center, 0.05, near);
  for (int t = 0; t < conrod.num_faces(); ++t) {
    double lo = 1e9, hi = -1e9;
    bool in_ball = false;
    for (int c = 0; c < 3; ++c) {
      const double d = n.dot(conrod.corner(t, c) - center);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      in_ball |= (conrod.corner(t, c) - center).norm() < 0.04;
    }
    if (lo < 0 && hi > 0 && in_ball) EXPECT_TRUE(std::binary_search(near.begin(), near.end(), t)) << t;
  }
}

TEST(TriangleBvh, BoxQueryAndCutAgreeWithBruteForce) {
  const auto conrod = mesh::MakeConrod();
  const mesh::TriangleBvh bvh(conrod);
  const Eigen::AlignedBox3d query(Eigen::Vector3d(0.02, -0.01, -0.02), Eigen::Vector3d(0.05, 0.02, 0.0));
  std::vector<int> found;
  bvh.TrianglesInBox(query, found);
  std::vector<int> expected;
  for (int t = 0; t < conrod.num_faces(); ++t) {
    Eigen::AlignedBox3d box;
    for (int c = 0; c < 3; ++c) box.extend(conrod.corner(t, c));
    if (box.intersects(query)) expected.push_back(t);
  }
  EXPECT_EQ(found, expected);
  EXPECT_FALSE(found.empty());
  // The BVH-accelerated section equals the cut of every triangle.
  std::vector<int> all(conrod.num_faces());
  for (int t = 0; t < conrod.num_faces(); ++t) all[t] = t;
  const SamplingGrid grid(mesh::ConrodWireframe(), 0.003, 0.3);
  std::vector<SectionSegment> fast, brute;
  std::vector<int> scratch;
  // Every sample: planes that pass exactly through vertices (φ = π/2 and θ = 0, π/2 lie on the grid) must not
  // lose a triangle to the BVH's rounding.
  for (std::int64_t s = 0; s < grid.num_samples(); ++s) {
    const Eigen::Isometry3d X = grid.Pose(grid.Index(s));
    ComputeCrossSection(bvh, X, Eigen::Vector2d(0.04, 0.01), fast, scratch);
    CutTriangles(bvh, all, X, Eigen::Vector2d(0.04, 0.01), brute);
    ASSERT_EQ(fast.size(), brute.size()) << s;
    for (size_t i = 0; i < fast.size(); ++i) {
      EXPECT_EQ(fast[i].triangle, brute[i].triangle);
      EXPECT_EQ(fast[i].a, brute[i].a);
    }
  }
}

TEST(CrossSection, BoxGrippedAcrossTwoParallelFaces) {
  const auto box = CentredBox(0.04, 0.1, 0.1);
  const mesh::TriangleBvh bvh(box);
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();  // pinch along x across the 40 mm, approach along z
  std::vector<SectionSegment> section;
  std::vector<int> scratch;
  ComputeCrossSection(bvh, X_PG, Eigen::Vector2d(0.04, 0.01), section, scratch);
  ASSERT_FALSE(section.empty());
  for (const auto& s : section) {
    EXPECT_LE(std::abs(s.a.y()), 0.01 + 1e-15);
    EXPECT_LE(std::abs(s.b.y()), 0.01 + 1e-15);
  }
  const auto contacts = ComputeContacts(section, X_PG, {0.003, 0.0});
  int plus = 0, minus = 0;
  for (const auto& c : contacts) {
    EXPECT_NEAR(std::abs(c.point_P.x()), 0.02, 1e-12);
    EXPECT_NEAR(c.normal_P.x(), c.side, 1e-12);  // outward normal of the face the finger presses
    (c.side > 0 ? plus : minus)++;
  }
  EXPECT_GE(plus, 2);  // both ends of the clipped face line
  EXPECT_GE(minus, 2);
  // Sampled contacts: a 20 mm wide finger, 5 mm spacing → 4 per face.
  const auto sampled = ComputeContacts(section, X_PG, {0.003, 0.005});
  EXPECT_EQ(sampled.size(), 8u);
  EXPECT_TRUE(ComputeContacts({}, X_PG).empty());
}

// The pad model on a box pinched across two parallel faces: each pad touches its face over the pad's whole
// footprint, so the contacts are the corners of the footprint's rectangle on each face (4 + 4).
TEST(PadContacts, BoxPinchedAcrossParallelFacesTouchesTheWholePad) {
  const auto box = CentredBox(0.04, 0.1, 0.1);
  const mesh::TriangleBvh bvh(box);
  const Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();
  PadFootprint pad;  // 80 mm opening, 20 mm pads, from z = +5 mm back to −40 mm
  std::vector<int> scratch;
  const auto contacts = ComputePadContacts(bvh, X_PG, pad, 0.003, scratch);
  for (const auto& c : contacts) {
    EXPECT_NEAR(c.point_P.x(), 0.02 * c.side, 1e-12);
    EXPECT_NEAR(c.normal_P.x(), c.side, 1e-12);
    EXPECT_LE(std::abs(c.point_P.y()), 0.01 + 1e-12);
    EXPECT_TRUE(c.point_P.z() <= 0.005 + 1e-12 && c.point_P.z() >= -0.04 - 1e-12);
  }
  // Each face is two triangles, so the pad's rectangle comes in two pieces; the corners that span its wrenches are
  // the rectangle's four.
  std::vector<Contact> corners;
  WrenchSpanningContacts(contacts, corners);
  int plus = 0, minus = 0;
  for (const auto& c : corners) {
    EXPECT_NEAR(std::abs(c.point_P.y()), 0.01, 1e-12);
    EXPECT_TRUE(std::abs(c.point_P.z() - 0.005) < 1e-12 || std::abs(c.point_P.z() + 0.04) < 1e-12);
    (c.side > 0 ? plus : minus)++;
  }
  EXPECT_EQ(plus, 4);
  EXPECT_EQ(minus, 4);
  // Far from the part: nothing. A part shorter than the pads: the pads touch only where it is.
  Eigen::Isometry3d far = X_PG;
  far.translation() = Eigen::Vector3d(0, 0, 1);
  EXPECT_TRUE(ComputePadContacts(bvh, far, pad, 0.003, scratch).empty());
  const auto short_box = CentredBox(0.04, 0.1, 0.01);  // z in [−5, 5] mm
  const mesh::TriangleBvh short_bvh(short_box);
  for (const auto& c : ComputePadContacts(short_bvh, X_PG, pad, 0.003, scratch))
    EXPECT_LE(std::abs(c.point_P.z()), 0.005 + 1e-12);
}

// A thin plate pinched across its width with Ψ_g tilted out of the plate (the case of the T-bracket's arms): the
// plane model's section is a sliver whose extremes lie on the big faces, 67.5° off the pinch, so q = −1; the pads
// still press on the plate's narrow edges, inside the friction cone, so the grasp holds.
TEST(PadContacts, TiltedPinchOfAThinPlateHoldsOnlyWithPads) {
  const auto plate = CentredBox(0.038, 0.1, 0.0018);  // 38 mm wide (x), 1.8 mm thick (z)
  const mesh::TriangleBvh bvh(plate);
  // Pinch along x rotated by 22.5° about the plate's long axis y, approach "down" onto the plate.
  Eigen::Isometry3d X_PG(Eigen::AngleAxisd(kPi / 8, Eigen::Vector3d::UnitY()));
  std::vector<int> scratch;
  std::vector<SectionSegment> section;
  ComputeCrossSection(bvh, X_PG, Eigen::Vector2d(0.04, 0.01), section, scratch);
  const auto line = ComputeContacts(section, X_PG, {0.003, 0.0});
  const auto pads = ComputePadContacts(bvh, X_PG, PadFootprint{}, 0.003, scratch);
  const Eigen::Vector3d com = Eigen::Vector3d::Zero();
  const auto q = [&](const std::vector<Contact>& c) {
    quality::ContactMatrix p(c.size(), 3), n(c.size(), 3);
    for (size_t i = 0; i < c.size(); ++i) {
      p.row(i) = c[i].point_P.transpose();
      n.row(i) = c[i].normal_P.transpose();
    }
    return quality::EpsilonQuality(p, n, com, 0.06);
  };
  EXPECT_EQ(q(line), -1);
  EXPECT_GT(q(pads), 0);
  bool on_edge = false;
  for (const auto& c : pads) on_edge |= std::abs(std::abs(c.normal_P.x()) - 1) < 1e-12;
  EXPECT_TRUE(on_edge);
}

// Keeping only the hull corners of each same-normal group leaves q unchanged (the wrench is affine in the point).
TEST(CrossSection, WrenchSpanningContactsKeepQ) {
  const auto conrod = mesh::MakeConrod();
  const mesh::TriangleBvh bvh(conrod);
  const auto com = Eigen::Vector3d(0.037, 0, 0);
  const SamplingGrid grid(mesh::ConrodWireframe(), 0.003, 0.3);
  std::vector<SectionSegment> section;
  std::vector<int> scratch;
  std::vector<Contact> reduced;
  int compared = 0, shrunk = 0;
  const auto q = [&](const std::vector<Contact>& c, quality::EpsilonMethod method) {
    quality::ContactMatrix p(c.size(), 3), n(c.size(), 3);
    for (size_t i = 0; i < c.size(); ++i) {
      p.row(i) = c[i].point_P.transpose();
      n.row(i) = c[i].normal_P.transpose();
    }
    quality::EpsilonOptions o;
    o.method = method;
    return quality::EpsilonQuality(p, n, com, 0.08, o);
  };
  for (std::int64_t s = 0; s < grid.num_samples(); s += 37) {
    const Eigen::Isometry3d X = grid.Pose(grid.Index(s));
    for (const bool pad : {false, true}) {
      std::vector<Contact> contacts;
      if (pad) {
        contacts = ComputePadContacts(bvh, X, PadFootprint{}, 0.003, scratch);
      } else {
        ComputeCrossSection(bvh, X, Eigen::Vector2d(0.04, 0.01), section, scratch);
        contacts = ComputeContacts(section, X, {0.003, 0.002});
      }
      if (contacts.size() < 2) continue;
      WrenchSpanningContacts(contacts, reduced);
      ASSERT_LE(reduced.size(), contacts.size());
      shrunk += reduced.size() < contacts.size();
      const double full = q(contacts, quality::EpsilonMethod::kFast), fast = q(reduced, quality::EpsilonMethod::kFast);
      if (full < 0) {
        EXPECT_EQ(fast, -1) << s;
      } else {
        EXPECT_NEAR(fast, full, 1e-9 * full) << s;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(shrunk, compared / 4);
}

TEST(CrossSection, SectionMissesAPartOutsidePsi) {
  const auto box = CentredBox(0.01, 0.01, 0.01);
  const mesh::TriangleBvh bvh(box);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0.2, 0, 0);
  std::vector<SectionSegment> section;
  std::vector<int> scratch;
  ComputeCrossSection(bvh, far, Eigen::Vector2d(0.04, 0.01), section, scratch);
  EXPECT_TRUE(section.empty());
}

TEST(Feasibility, OpenGripperAroundThinBoxIsFeasibleWideBoxIsNot) {
  const auto gripper = gripper::Gripper::Default();  // 80 mm opening, 10 mm fingers
  const auto thin = CentredBox(0.04, 0.1, 0.02);
  const mesh::TriangleBvh thin_bvh(thin);
  const FeasibilityChecker thin_check(thin, thin_bvh, gripper);
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(thin_check.IsFeasible(X_PG));
  // Level 3 clearance widens the fingers inwards too, but 40 mm still fits between 80 mm − 2 × 2 mm.
  const FeasibilityChecker level3(thin, thin_bvh, gripper, gripper::Clearance::Level(3));
  EXPECT_TRUE(level3.IsFeasible(X_PG));

  const auto wide = CentredBox(0.09, 0.1, 0.02);
  const mesh::TriangleBvh wide_bvh(wide);
  const FeasibilityChecker wide_check(wide, wide_bvh, gripper);
  EXPECT_FALSE(wide_check.IsFeasible(X_PG));

  // A finger buried inside a big part (no surface crossing) collides; so does a small part inside the palm.
  const auto big = CentredBox(0.5, 0.5, 0.5);
  const mesh::TriangleBvh big_bvh(big);
  const FeasibilityChecker big_check(big, big_bvh, gripper);
  EXPECT_FALSE(big_check.IsFeasible(X_PG));
  const auto tiny = CentredBox(0.005, 0.005, 0.005);
  const mesh::TriangleBvh tiny_bvh(tiny);
  const FeasibilityChecker tiny_check(tiny, tiny_bvh, gripper);
  Eigen::Isometry3d in_palm = Eigen::Isometry3d::Identity();
  in_palm.translation() = -gripper.Palm().X_GB.translation();  // the part at the palm's centre
  EXPECT_FALSE(tiny_check.IsFeasible(in_palm));
  EXPECT_TRUE(tiny_check.IsFeasible(X_PG));
}

TEST(Feasibility, OnAPartModelAgreesWithItsOwnTreeAndReusesTheModels) {
  const auto gripper = gripper::Gripper::Default();
  const mesh::TriangleMesh conrod = mesh::MakeConrod();
  const mesh::PartModel model(conrod);
  // A solid as given: one triangle tree serves surface and solid.
  EXPECT_EQ(&model.surface_bvh(), &model.solid_bvh());
  const FeasibilityChecker own(model.solid(), model.solid_bvh(), gripper, gripper::Clearance::Level(2));
  const FeasibilityChecker shared(model, gripper, gripper::Clearance::Level(2));
  const SamplingGrid grid(mesh::ConrodWireframe(), 0.006, 0.3);
  int feasible = 0;
  for (std::int64_t i = 0; i < grid.num_samples(); ++i) {
    const Eigen::Isometry3d X_PG = grid.Pose(grid.Index(i));
    ASSERT_EQ(own.IsFeasible(X_PG), shared.IsFeasible(X_PG)) << "sample " << i;
    feasible += shared.IsFeasible(X_PG);
  }
  EXPECT_GT(feasible, 0);
  EXPECT_LT(feasible, grid.num_samples());
  // Holes closed in the solid only: the surface and the solid differ, and so do their trees.
  const mesh::PartModel filled(testing::MakeFanBox(0.04, 0.04, 0.04, 80, 5));
  EXPECT_EQ(filled.prepared().source, mesh::SolidSource::kFilled);
  EXPECT_NE(&filled.surface_bvh(), &filled.solid_bvh());
}

}  // namespace
}  // namespace bestpick::grasp
