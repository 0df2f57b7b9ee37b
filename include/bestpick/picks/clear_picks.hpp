#pragma once
/// \file
/// The clear-pick sweep (Procedure 3 of the paper; docs/burial.md, "The clear picks"): every grasp of the set on
/// every candidate, the enlarged gripper against the pile model, the clear picks ranked by Q.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/gripper/gripper.hpp"
#include "bestpick/pile/burial.hpp"
#include "bestpick/pile/pile_model.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::picks {

struct PickOptions {
  /// The best η grasps per candidate that pass the approach cone and the workspace (the paper's top 120 of the set
  /// when there is no filter, as in its experiments); 0 = every grasp that passes.
  int eta = 120;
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
  /// Whether a grasp set made for another part or gripper (its content hashes differ from theirs) is refused. The
  /// explicit way to use one anyway, e.g. a part exported again with the same geometry in another vertex order.
  bool check_hashes = true;
  /// Candidates whose burial (pile::MeasureBurial(), the share of the measured silhouette something nearer the
  /// camera covers) exceeds this are skipped: no grasp of theirs is swept, and the result says why. In [0, 1];
  /// 1 = none skipped. A candidate whose burial cannot be judged (no measured pixel in its silhouette) is swept.
  double max_burial = 1.0;
  /// How the burial is measured (its depth tolerance).
  pile::BurialOptions burial;

  /// \throws InputError naming the field: η < 0, an unknown level, levels not ascending, a negative margin, a bad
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
  Eigen::Isometry3d camera_from_gripper = Eigen::Isometry3d::Identity();  ///< cHg = cHp · pHg
  /// The pre-grasp: cHg moved PickOptions::pregrasp_distance back along the approach (cHg without one).
  Eigen::Isometry3d camera_from_pregrasp = Eigen::Isometry3d::Identity();
  /// The highest clearance level of `clearance_levels` at which the gripper is clear (with `margin`: 1).
  int clearance_level = 0;
};

struct PickResult {
  std::vector<Pick> picks;  ///< ranked: Q descending, then candidate, then grasp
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
};

/// The sweep. The candidates' burial first (on a model with a surface), then OpenMP over (candidate, grasp) pairs;
/// the ranking and every count are the same for any number of threads. No candidate: no pick.
/// \throws InputError for bad options (also a candidate index outside the pile model's instances, or one given
///         twice; max_burial < 1 on a model without a surface, which has no measured depth to judge burial by),
///         or a grasp set made for another part (the pile's) or another gripper (their content hashes differ)
PickResult PlanPicks(const quality::GraspSet& grasps, const pile::PileModel& pile, const gripper::Gripper& gripper,
                     const PickOptions& options = {});

}  // namespace bestpick::picks
