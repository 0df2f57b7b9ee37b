#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/io/grasp_set_json.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/quality/generate.hpp"
#include "bestpick/quality/robustness.hpp"
#include "test_util.hpp"

namespace bestpick::quality {
namespace {

using testing::CentredBox;

TEST(Robustness, StencilExistenceWrapAndFloor) {
  const grasp::SamplingGrid grid(mesh::Wireframe({{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.012, 0, 0)}}), 0.003,
                                 1.6);  // 5 positions, K = 1: n_theta 4, n_phi 3
  ASSERT_EQ(grid.num_positions(0), 5);
  ASSERT_EQ(grid.n_theta(), 4);
  ASSERT_EQ(grid.n_phi(), 3);
  SampleQualities qualities;
  qualities.feasible.assign(grid.num_samples(), 1);
  qualities.q.assign(grid.num_samples(), 0.2);
  const RobustSamples flat = ComputeRobustness(grid, qualities, 1e-3);
  // Robust: m in 1..3, every k (θ wraps), j = 1 only (φ does not wrap).
  EXPECT_EQ(flat.samples.size(), 3u * 4u * 1u);
  EXPECT_EQ(flat.stable, grid.num_samples());
  EXPECT_DOUBLE_EQ(flat.s_min, 1e-3 * 0.2);  // a flat neighbourhood: r = 1 / s_min, not infinite
  for (const double r : flat.r) EXPECT_DOUBLE_EQ(r, 1.0 / (1e-3 * 0.2));
  for (const auto s : flat.samples) {
    const auto i = grid.Index(s);
    EXPECT_TRUE(i.m >= 1 && i.m <= 3 && i.j == 1);
  }
  // One unstable sample spoils all 27 stencils that hold it (it sits at k = 0, so wrapping reaches k = 3 too).
  const grasp::GridIndex bad{0, 2, 0, 1};
  qualities.q[grid.Linear(bad)] = -1;
  const RobustSamples spoiled = ComputeRobustness(grid, qualities, 1e-3);
  for (const auto s : spoiled.samples) {
    const auto i = grid.Index(s);
    const bool near_m = std::abs(i.m - 2) <= 1, near_j = std::abs(i.j - 1) <= 1;
    const bool near_k = i.k == 0 || i.k == 1 || i.k == 3;
    EXPECT_FALSE(near_m && near_j && near_k) << i.m << " " << i.k << " " << i.j;
  }
  EXPECT_EQ(spoiled.samples.size(), flat.samples.size() - 3u * 3u * 1u);
  // Varying q: r is 1 / the sample standard deviation of the 27 (N − 1).
  for (std::int64_t s = 0; s < grid.num_samples(); ++s) qualities.q[s] = 0.1 + 0.01 * grid.Index(s).m;
  const RobustSamples ramp = ComputeRobustness(grid, qualities, 1e-3);
  const double values[27] = {0.1,  0.1,  0.1,  0.1,  0.1,  0.1,  0.1,  0.1,  0.1,  0.11, 0.11, 0.11, 0.11, 0.11,
                             0.11, 0.11, 0.11, 0.11, 0.12, 0.12, 0.12, 0.12, 0.12, 0.12, 0.12, 0.12, 0.12};
  EXPECT_NEAR(ramp.r.front(), 1.0 / SampleStandardDeviation(values, 27), 1e-9);
  EXPECT_NEAR(SampleStandardDeviation(values, 27), 0.01 * std::sqrt(18.0 / 26.0), 1e-15);
}

TEST(Robustness, QualityNormalisation) {
  EXPECT_DOUBLE_EQ(OverallQuality(0.1, 50, 0.2, 100, 2.0), 0.25 * 0.5);
  EXPECT_EQ(OverallQuality(-1, 50, 0.2, 100, 2.0), -1);
}

// A small grid that still has robust grasps: 5 positions × 25 × 14 orientations.
GenerateOptions SmallOptions() {
  GenerateOptions o;
  o.step = 0.005;
  o.angle_step = 0.25;
  return o;
}

mesh::TriangleMesh Bar() { return CentredBox(0.03, 0.1, 0.02); }
mesh::Wireframe BarAxis() { return mesh::Wireframe({{Eigen::Vector3d(0, -0.01, 0), Eigen::Vector3d(0, 0.01, 0)}}); }

TEST(Generate, BoxGraspsAreStableRankedAndThreadIndependent) {
  const auto box = Bar();
  const mesh::Wireframe wire = BarAxis();
  const auto gripper = gripper::Gripper::Default();
  SetNumThreads(1);
  const GraspSet one = GenerateGrasps(box, wire, gripper, SmallOptions());
  SetNumThreads(2);
  const GraspSet two = GenerateGrasps(box, wire, gripper, SmallOptions());
  SetNumThreads(0);
  EXPECT_EQ(io::GraspSetToJson(one), io::GraspSetToJson(two));  // byte-identical for 1 and 2 threads

  const Funnel& f = one.funnel;
  EXPECT_GT(f.samples, 0);
  EXPECT_LE(f.feasible, f.samples);
  EXPECT_LE(f.stable, f.feasible);
  EXPECT_LE(f.robust, f.stable);
  ASSERT_GT(f.robust, 0);
  EXPECT_EQ(static_cast<std::int64_t>(one.grasps.size()), f.robust);
  // The best grasp pinches straight across the 30 mm (pinch ≈ ±x, approach ≈ ±z), the most stable way.
  EXPECT_GT(std::abs(one.grasps.front().X_PG.linear().col(0).x()), 0.9);
  for (size_t i = 0; i < one.grasps.size(); ++i) {
    const Grasp& g = one.grasps[i];
    EXPECT_EQ(g.id, static_cast<int>(i));
    EXPECT_GT(g.q, 0);
    EXPECT_GT(g.points.rows(), 1);
    EXPECT_LE(g.Q, 1.0 + 1e-12);
    if (i > 0) EXPECT_GE(one.grasps[i - 1].Q, g.Q);
  }
  EXPECT_EQ(one.part_hash, ContentHash(box));
}

TEST(GraspSetJson, RoundTripAndBadFiles) {
  const auto box = Bar();
  const mesh::Wireframe wire = BarAxis();
  GraspSet set = GenerateGrasps(box, wire, gripper::Gripper::Default(), SmallOptions());
  set.part_name = "box";
  testing::ScratchDir dir;
  io::SaveGraspSet(set, dir.file("g.json"));
  const GraspSet back = io::LoadGraspSet(dir.file("g.json"));
  // Everything reads back exactly but the poses, which pass through a quaternion (last-bit rounding).
  ASSERT_EQ(back.grasps.size(), set.grasps.size());
  EXPECT_EQ(back.part_hash, set.part_hash);
  EXPECT_EQ(back.funnel.robust, set.funnel.robust);
  EXPECT_EQ(back.parameters.q_max, set.parameters.q_max);
  for (size_t i = 0; i < set.grasps.size(); ++i) {
    EXPECT_EQ(back.grasps[i].q, set.grasps[i].q);
    EXPECT_EQ(back.grasps[i].Q, set.grasps[i].Q);
    EXPECT_EQ(back.grasps[i].points, set.grasps[i].points);
    EXPECT_EQ(*back.grasps[i].grid, *set.grasps[i].grid);
    EXPECT_LT((back.grasps[i].X_PG.matrix() - set.grasps[i].X_PG.matrix()).cwiseAbs().maxCoeff(), 1e-15);
  }
  EXPECT_EQ(back.Top(3).grasps.size(), std::min<size_t>(3, set.grasps.size()));
  EXPECT_EQ(back.TopFraction(0.5).grasps.size(), static_cast<size_t>(std::ceil(0.5 * set.grasps.size())));
  BESTPICK_EXPECT_THROWS_MESSAGE(back.Top(-1), InputError, "eta must be >= 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(back.TopFraction(1.5), InputError, "fraction must be in");

  const std::string text = io::GraspSetToJson(set);
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
  };
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GraspSetFromJson(replaced("\"version\": 1", "\"version\": 2"), "g.json"),
                                 InputError, "g.json: version: expected 1");
  BESTPICK_EXPECT_THROWS_MESSAGE(
      io::GraspSetFromJson(replaced("\"rho\":", "\"rhox\":"), "g.json"), InputError,
      "g.json: parameters.rho: expected a length > 0 and at most 1000 m, got nothing \\(the field is missing\\)");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GraspSetFromJson(text.substr(0, text.size() / 2), "g.json"), InputError,
                                 "g.json: line [0-9]+, column [0-9]+: ");
  // A quaternion scaled by 2 is not a rotation a grasp file can hold.
  std::string bad = text;
  const auto q = bad.find("\"quaternion\"", bad.find("\"grasps\": ["));
  const auto open = bad.find('[', q), close = bad.find(']', q);
  bad.replace(open, close - open + 1, "[0, 0, 0, 2]");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::GraspSetFromJson(bad, "g.json"), InputError,
                                 "g.json: grasps\\[0\\].pose.quaternion: expected a quaternion of unit norm");
  BESTPICK_EXPECT_THROWS_MESSAGE(io::LoadGraspSet(dir.file("none.json")), InputError, "none.json: no such file");
}

TEST(Generate, EvaluateGivenPosesAgainstReference) {
  const auto box = Bar();
  const mesh::Wireframe wire = BarAxis();
  const auto gripper = gripper::Gripper::Default();
  const GraspSet reference = GenerateGrasps(box, wire, gripper, SmallOptions());
  ASSERT_FALSE(reference.grasps.empty());
  Eigen::Isometry3d across = Eigen::Isometry3d::Identity();  // pinch x across 40 mm, approach z from below
  Eigen::Isometry3d outside = Eigen::Isometry3d::Identity();
  outside.translation() = Eigen::Vector3d(0.3, 0, 0);
  const GraspSet evaluated = EvaluateGrasps(
      box, gripper, {{"across", across}, {"outside", outside}, {"best", reference.grasps[0].X_PG}}, reference);
  ASSERT_EQ(evaluated.grasps.size(), 3u);
  EXPECT_GT(evaluated.grasps[0].q, 0);
  EXPECT_GT(evaluated.grasps[0].Q, 0);
  EXPECT_EQ(evaluated.grasps[1].Q, -1);                              // nothing between the fingers
  EXPECT_NEAR(evaluated.grasps[2].q, reference.grasps[0].q, 1e-12);  // same code, same q
  // A reference grasp's pose a rounding away (as a JSON round trip leaves it) is that grasp: exactly its pose and
  // its ratings (the grid's r, which the pose-only stencil does not always reproduce); a pose a micrometre away is a
  // pose of its own.
  for (const size_t k : {size_t{0}, reference.grasps.size() / 2, reference.grasps.size() - 1}) {
    const Grasp& g = reference.grasps[k];
    Eigen::Isometry3d rounded = g.X_PG, moved = g.X_PG;
    rounded.matrix()(0, 1) = std::nextafter(rounded.matrix()(0, 1), 1.0);
    rounded.translation().y() += 1e-17;
    moved.translation().y() += 1e-6;
    const GraspSet again = EvaluateGrasps(box, gripper, {{"rounded", rounded}, {"moved", moved}}, reference);
    EXPECT_TRUE(again.grasps[0].X_PG.matrix() == g.X_PG.matrix()) << "grasp " << k;
    EXPECT_EQ(again.grasps[0].q, g.q) << "grasp " << k;
    EXPECT_EQ(again.grasps[0].r, g.r) << "grasp " << k;
    EXPECT_EQ(again.grasps[0].Q, g.Q) << "grasp " << k;
    EXPECT_EQ(again.grasps[0].robust, g.robust) << "grasp " << k;
    EXPECT_EQ(again.grasps[0].name, "rounded");
    EXPECT_TRUE(again.grasps[1].X_PG.matrix() == moved.matrix()) << "grasp " << k;
    EXPECT_EQ(again.funnel.robust, 1 + static_cast<int>(again.grasps[1].robust));
  }
  // Without a reference: normalised over the given grasps themselves.
  GenerateOptions own;
  own.angle_step = 0.25;
  const GraspSet alone = EvaluateGrasps(box, gripper, {{"across", across}, {"outside", outside}}, own);
  EXPECT_NEAR(alone.grasps[0].q, evaluated.grasps[0].q, 1e-12);
  EXPECT_DOUBLE_EQ(alone.grasps[0].Q, 1.0);  // the only stable grasp is its own best in q and in r
  EXPECT_EQ(alone.grasps[1].Q, -1);
  // Angle step 0: automatic, the Δθ that generation with the automatic wire-frame chooses (one default for both).
  own.angle_step = 0;
  const GraspSet automatic = EvaluateGrasps(box, gripper, {{"x", across}}, own);
  const GraspSet generated = GenerateGrasps(box, gripper, own);
  EXPECT_GT(automatic.parameters.delta_theta, 0);
  EXPECT_DOUBLE_EQ(automatic.parameters.delta_theta, generated.parameters.delta_theta);
  EXPECT_DOUBLE_EQ(automatic.parameters.r_avg, generated.parameters.r_avg);
  const auto other = CentredBox(0.03, 0.1, 0.021);
  BESTPICK_EXPECT_THROWS_MESSAGE(EvaluateGrasps(other, gripper, {{"x", across}}, reference), InputError,
                                 "for another part");
  BESTPICK_EXPECT_THROWS_MESSAGE(EvaluateGrasps(box, gripper::Gripper::Parallel({}), {{"x", across}}, reference),
                                 InputError, "for another gripper");
}

// The demo con-rod at the paper's parameters: twins that are both robust have exactly the same q, r and Q (one
// shared evaluation, an order-independent r), and the best grasps approach from both faces of the part.
TEST(Generate, TwinsShareQualitiesAndTheTopApproachesFromBothSides) {
  const mesh::TriangleMesh part = mesh::MakeConrod();
  const GraspSet set = GenerateGrasps(part, mesh::ConrodWireframe(), gripper::Gripper::Default());
  const grasp::SamplingGrid grid(mesh::ConrodWireframe(), set.parameters.step, set.parameters.delta_theta);
  ASSERT_EQ(grid.n_theta(), set.parameters.n_theta);
  ASSERT_EQ(grid.n_theta() % 4, 0);
  std::map<std::int64_t, const Grasp*> by_sample;
  for (const Grasp& g : set.grasps) by_sample[grid.Linear(*g.grid)] = &g;
  int pairs = 0;
  for (const Grasp& g : set.grasps) {
    if (!grid.IsCanonical(*g.grid)) continue;
    const auto twin = by_sample.find(grid.Linear(grid.Twin(*g.grid)));
    if (twin == by_sample.end()) continue;
    ++pairs;
    EXPECT_EQ(twin->second->q, g.q);
    EXPECT_EQ(twin->second->r, g.r);
    EXPECT_EQ(twin->second->Q, g.Q);
    // The same contacts, seen from the other side.
    ASSERT_EQ(twin->second->points.rows(), g.points.rows());
    for (Eigen::Index i = 0; i < g.points.rows(); ++i) {
      bool found = false;
      for (Eigen::Index k = 0; k < g.points.rows(); ++k)
        found |= twin->second->points.row(k) == g.points.row(i) && twin->second->normals.row(k) == g.normals.row(i);
      EXPECT_TRUE(found);
    }
  }
  EXPECT_GT(pairs, 10);
  // The con-rod lies in z = 0: the top 10 % must hold grasps approaching from +z (down onto its top face) and from −z.
  const GraspSet top = set.TopFraction(0.1);
  int from_above = 0, from_below = 0;
  for (const Grasp& g : top.grasps) {
    const double z = g.X_PG.linear().col(2).z();
    from_above += z < -0.5;
    from_below += z > 0.5;
  }
  EXPECT_GT(from_above, 0);
  EXPECT_GT(from_below, 0);
}

TEST(Generate, RejectsOpenPartAndBadOptions) {
  const auto box = CentredBox(0.04, 0.1, 0.03);
  const mesh::TriangleMesh open(box.vertices(), box.faces().topRows(10));
  const mesh::Wireframe wire({{Eigen::Vector3d(0, -0.04, 0), Eigen::Vector3d(0, 0.04, 0)}});
  // An open mesh is repaired for the offline stage, and the set says so.
  const GraspSet repaired = GenerateGrasps(open, wire, gripper::Gripper::Default());
  ASSERT_EQ(repaired.analysis.preparation.size(), 1u);
  EXPECT_NE(repaired.analysis.preparation[0].find("filled 1 hole"), std::string::npos);
  EXPECT_EQ(repaired.part_hash, ContentHash(open));  // the hash of the mesh as given, which later stages see
  EXPECT_GT(repaired.funnel.robust, 0);
  GenerateOptions o;
  o.step = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(box, wire, gripper::Gripper::Default(), o), InputError,
                                 "step: expected 0.1 mm to 1000 mm, got -1000 mm");
  o = {};
  o.mu = NAN;
  BESTPICK_EXPECT_THROWS_MESSAGE(GenerateGrasps(box, wire, gripper::Gripper::Default(), o), InputError,
                                 "mu: expected 0 to 10, got nan");
}

}  // namespace
}  // namespace bestpick::quality
