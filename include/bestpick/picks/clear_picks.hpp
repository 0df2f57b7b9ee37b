#pragma once
/// \file
/// The clear-pick sweep (Procedure 3 of the paper; docs/burial.md, "The clear picks"): every grasp of the set on
/// every candidate, the enlarged gripper against the pile model, the clear picks ranked by Q.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/gripper/gripper.hpp"
#include "bestpick/pile/burial.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::picks {

struct PickOptions {
  /// `eta` chosen by the budget: every grasp that passes the filters when the whole sweep fits `sweep_budget`, and
  /// otherwise the most best grasps per candidate that fit it (the default).
  static constexpr int kEtaAuto = -1;
  /// The rate that turns `sweep_budget` into a number of checks [checks/s]: about what the sweep does on two cores
  /// (bestpick-bench). A fixed figure, never a measurement at run time, so that the same input gives the same
  /// picks on any machine, at any load and on any number of threads.
  static constexpr double kBudgetChecksPerSecond = 1.0e6;
  /// The largest `sweep_budget` [s].
  static constexpr double kMaxSweepBudget = 10.0;
  /// `spread` by η: kBudgetSpread when η is kEtaAuto, 0 (the top η by Q, the paper's choice) for a given η.
  static constexpr double kSpreadAuto = -1;
  /// The spread of kSpreadAuto under kEtaAuto [m]. On 30 stereo piles of 13 con-rods at η = 120 it gave a clear
  /// pick to 1.87 candidates per pile against the top η's 1.37, at the same checks, and to fewer in no pile
  /// (docs/burial.md, "Eta by budget").
  static constexpr double kBudgetSpread = 0.010;
  /// `max_stop_short` by the grasp set: the gripper's tip for a set of pad contacts, 0 for the plane's.
  static constexpr double kStopShortAuto = -1;
  /// The steps [m] by which a gripper that meets something at a grasp's pose backs off to stop short of it.
  static constexpr double kStopShortStep = 0.001;
  /// How much further back than the first clear step a gripper stops short [m], so that its tips keep that much
  /// from what they met, which a measured surface places a millimetre or so off: on the oracle benchmark's
  /// T-brackets, 11 % of the picks stopped at the first clear step met a true part, 4 % with this.
  static constexpr double kStopShortClearance = 0.001;
  /// The largest `max_stop_short` [m].
  static constexpr double kMaxStopShort = 0.05;

  /// The best η grasps per candidate that pass the approach cone and the workspace; 0 = every grasp that passes;
  /// kEtaAuto = by `sweep_budget`. The paper swept its top 120 (its experiments still do), because its sweep took
  /// minutes; this one checks about a million placements a second.
  int eta = kEtaAuto;
  /// With kEtaAuto: the sweep's budget [s], in (0, 10], counted in checks at kBudgetChecksPerSecond, each pair of a
  /// candidate and a grasp costing its most checks (one per clearance level, for the grasp and for its pre-grasp
  /// and lift when they are asked for). A budget too small for one grasp per candidate still sweeps each
  /// candidate's best. The default fits the demo pile's whole set (2328 grasps × 3 candidates × 3 levels).
  double sweep_budget = 0.030;
  /// When η leaves grasps out: 0 sweeps the best η; > 0 the best η that are no near-duplicate of a better one
  /// chosen, a tool centre point within `spread` metres and an approach within 45° (one neighbour would block
  /// both), topped up with the best skipped ones. In [0, 0.1], or kSpreadAuto (the default); the same count of
  /// checks either way.
  double spread = kSpreadAuto;
  /// How far the gripper may stop short of a grasp [m]: when the first clearance level meets something at the
  /// grasp's pose (a plate lying flat puts the fingertips into what it lies on), the gripper backs off along its
  /// approach in steps of kStopShortStep, and kStopShortClearance beyond the first step at which that level is
  /// clear is the pick's pose (Pick::stop_short) when that level is clear there too, as long as every contact stays
  /// on the pads: a contact at z of Ψ_g stays on them while z + stop <= the gripper's tip. The grasp keeps its
  /// ratings (the pads still touch where they did; they may touch more). In [0, kMaxStopShort], or kStopShortAuto
  /// (the default): the tip for a set of pad contacts, which touch wherever the pads meet the part (what the
  /// resting-pose analysis of a set assumes), 0 for the plane's, whose contacts lie in the plane of the grasp only.
  /// Each step tried is a check.
  double max_stop_short = kStopShortAuto;
  /// Clearance levels of Table 4.6, tested in ascending order (a pick clear at a level is clear at every lower one:
  /// each level's fingers contain the lower levels'). The first one decides whether a pick is clear at all.
  std::vector<int> clearance_levels = {1, 2, 3};
  /// Instead of the levels: one absolute margin [m] on every side of each finger (nullopt = use the levels).
  std::optional<double> margin;
  /// Optional filter: the approach direction (gripper z, camera frame) within `approach_half_angle` of this axis.
  std::optional<Eigen::Vector3d> approach_axis;
  double approach_half_angle = 0.0;  ///< [rad], in [0, π]
  /// Optional filter: the tool centre point inside this box (camera frame).
  std::optional<Eigen::AlignedBox3d> workspace;
  /// The instances of the pile model to plan picks on (indices into its instances, each at most once, in any
  /// order); empty = every instance (the candidates of a scene). Every instance is an obstacle whether it is a
  /// candidate or not, the candidate's own one included: a feasible grasp's open fingers do not touch its part
  /// (the offline feasibility test), so at clearance level 1 the own instance blocks nothing the grasp set did not
  /// already exclude, while the enlarged fingers of levels 2 and 3 must clear the target part too, as the paper's
  /// pile model with the candidates' instances in it demands.
  ///
  /// Section 4.2.1 of the paper (simulated piles, PileModel::FromParts()) plans on the last 15 parts dropped of
  /// 25, against the floor, the bin and every other part, with clearance level 1 alone (unity scale factors, no
  /// buffer): that experiment reproduces the earlier work [9], which had no clearance computation (the paper adds
  /// clearance only in Section 4.2.2, "this approach did not provide an explicit computation of clearance"), and
  /// its poses are exact, so there is no pose or stereo error for a buffer to absorb.
  std::vector<int> candidates;
  /// The pre-grasp: the gripper this far back along its approach (−z of Ψ_g) [m], where the robot stops before it
  /// moves in; 0 = none. It is checked like the grasp, at the same levels: a pick's level is the highest at which
  /// both are clear, and a pick whose pre-grasp collides at the first level is no pick.
  double pregrasp_distance = 0.0;
  /// The lift: the gripper this far from the grasp [m], where the robot takes the part out; 0 = none. Back along
  /// the approach, or along `lift_axis` (a camera-frame direction, e.g. the world's up) when it is given. It is
  /// checked like the pre-grasp, the gripper's bodies at the same levels (the part it carries is not checked).
  double lift_distance = 0.0;
  std::optional<Eigen::Vector3d> lift_axis;
  /// The opening to command before the approach: the grasp's width at its contacts (along the closing direction)
  /// plus this margin [m], at most the gripper's full opening. In [0, 0.1].
  double opening_margin = 0.010;
  /// Whether a grasp set made for another part or gripper (its content hashes differ from theirs) is refused. The
  /// explicit way to use one anyway, e.g. a part exported again with the same geometry in another vertex order.
  bool check_hashes = true;
  /// Candidates whose burial (pile::MeasureBurial(), the share of the measured silhouette something nearer the
  /// camera covers) exceeds this are skipped: no grasp of theirs is swept, and the result says why. In [0, 1];
  /// 1 = none skipped. A candidate whose burial cannot be judged (no measured pixel in its silhouette) is swept.
  double max_burial = 1.0;
  /// How the burial is measured (its depth tolerance).
  pile::BurialOptions burial;

  /// \throws InputError naming the field: η < 0 other than kEtaAuto, a budget outside (0, 10 s], max_stop_short
  /// outside [0, 0.05 m] other than kStopShortAuto, an unknown level,
  /// levels not ascending, a negative margin, a bad
  ///         cone, an empty workspace, a pre-grasp distance outside [0, 1 m], max_burial outside [0, 1] or a bad
  ///         burial tolerance
  void Validate(const std::string& what = "pick options") const;
};

/// One clear pick: a candidate, a grasp on it, where the gripper goes, and how much clearance it has.
struct Pick {
  int candidate = 0;  ///< index into the pile model's part instances (the scene's candidates, in order), also
                      ///< when PickOptions::candidates picks a subset
  int grasp = 0;      ///< index into the grasp set (its rank in {G_FULL})
  double Q = 0, q = 0, r = 0;
  /// cHg = cHp · pHg, moved `stop_short` back along the approach when the gripper stops short
  Eigen::Isometry3d camera_from_gripper = Eigen::Isometry3d::Identity();
  /// [m] how far the gripper stops short of the grasp's pose, backed off along its approach (PickOptions::
  /// max_stop_short); 0: at the pose.
  double stop_short = 0;
  /// The pre-grasp: cHg moved PickOptions::pregrasp_distance back along the approach (cHg without one).
  Eigen::Isometry3d camera_from_pregrasp = Eigen::Isometry3d::Identity();
  /// The lift: cHg moved PickOptions::lift_distance back along the approach or along lift_axis (cHg without one).
  Eigen::Isometry3d camera_from_lift = Eigen::Isometry3d::Identity();
  /// The opening to command before the approach [m]: the width at the contacts plus PickOptions::opening_margin,
  /// at most the gripper's full opening.
  double opening = 0;
  /// The highest clearance level of `clearance_levels` at which the gripper is clear (with `margin`: 1).
  int clearance_level = 0;
};

/// What stopped the swept grasps of a candidate that are no pick: the first obstacle that the gripper of the first
/// clearance level (or its pre-grasp) met, in the order the pile model tests them (PileModel::FirstHit()).
struct Blockers {
  int surface = 0;  ///< the measured pile surface
  int bin = 0;      ///< a box of the bin
  /// (instance, grasps) for each other part instance that was met, instance ascending (the candidate's own
  /// instance too, when the enlarged gripper of a first level above 1 meets it).
  std::vector<std::pair<int, int>> instances;
  int pregrasp = 0;   ///< of all of them, those whose grasp was clear and whose pre-grasp was not
  int lift = 0;       ///< of all of them, those whose grasp and pre-grasp were clear and whose lift was not
  int total() const;  ///< surface + bin + the instances' grasps
};

struct PickResult {
  std::vector<Pick> picks;  ///< ranked: Q descending, then candidate, then grasp
  /// The most grasps swept per candidate: η as given or as the budget chose it, at most what a candidate has.
  int eta = 0;
  /// Whether every candidate had every grasp the filters kept swept (η cut none).
  bool whole_set = false;
  /// The spread the η grasps were chosen with [m] (kSpreadAuto resolved).
  double spread = 0;
  /// How far the gripper could stop short [m] (kStopShortAuto resolved).
  double max_stop_short = 0;
  std::int64_t checks = 0;  ///< gripper placements tested (one per pick and clearance level tried)
  /// Clear picks per instance of the pile model (one entry per instance; 0 for an instance not among
  /// PickOptions::candidates).
  std::vector<int> clear_per_candidate;
  /// Per instance: the grasps of the whole set the approach cone or the workspace removed, and those they kept
  /// (before η; filtered + reachable = the set's size for a candidate, 0 + 0 for an instance that is not one).
  std::vector<int> filtered_per_candidate;
  std::vector<int> reachable_per_candidate;
  /// Per instance: the burial of each candidate at its pose (pile::MeasureBurial()); all counts 0 (burial NaN) for
  /// an instance that is not a candidate, and for every instance of a model without a surface (FromParts()).
  std::vector<pile::Burial> burial_per_candidate;
  /// Per instance: why the candidate was skipped, empty when it was swept (or is not a candidate), e.g. "burial
  /// 0.62 above max_burial 0.30". A skipped candidate has no picks and no reachability counts.
  std::vector<std::string> skipped_per_candidate;
  /// Per instance: the grasps swept (at most η of the reachable ones; 0 for a skipped candidate or another instance).
  std::vector<int> swept_per_candidate;
  /// Per instance: what the swept grasps that are no pick met first.
  std::vector<Blockers> blocked_per_candidate;
  /// Per instance: one line saying why a candidate has no pick (NoPickReason()); empty when it has one or is not a
  /// candidate.
  std::vector<std::string> reason_per_candidate;
};

/// Why candidate `instance` of `result` has no pick, in one line, or "" when it has one: why it was skipped (its
/// burial), that the approach cone or the workspace left it no grasp, that the set is empty, or what every swept
/// grasp collided with, e.g. "every grasp swept collides at clearance level 1: 1411 with the measured surface, 386
/// with the bin, 12 with instance 4" (", also stopped short (up to 5 mm)" after the level when the sweep could stop
/// short). `labels` names the instances (e.g. "candidate 17" for a scene's ids);
/// without one an instance is "instance i".
std::string NoPickReason(const PickResult& result, int instance, const PickOptions& options,
                         const std::vector<std::string>& labels = {});

/// The sweep. The candidates' burial first (on a model with a surface), then η (by the budget with kEtaAuto, from
/// the count of checks, a pair costing its stop-short steps too), then OpenMP over (candidate, grasp) pairs; the
/// ranking, every count and every reason are the same for any number of threads. No candidate: no pick.
/// \throws InputError for bad options (also a candidate index outside the pile model's instances, or one given
///         twice; max_burial < 1 on a model without a surface, which has no measured depth to judge burial by),
///         or a grasp set made for another part (the pile's) or another gripper (their content hashes differ)
PickResult PlanPicks(const quality::GraspSet& grasps, const pile::PileModel& pile, const gripper::Gripper& gripper,
                     const PickOptions& options = {});

}  // namespace bestpick::picks
