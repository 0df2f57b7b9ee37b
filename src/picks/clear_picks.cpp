#include "bestpick/picks/clear_picks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/quality/generate.hpp"

namespace bestpick::picks {

void PickOptions::Validate(const std::string& what) const {
  if (eta < 0) throw InputError(what + ".eta: expected a number of grasps >= 0 (0 = all), got " + std::to_string(eta));
  if (margin) {
    if (!(std::isfinite(*margin) && *margin >= 0)) throw InputError(what + ".margin: expected metres >= 0");
  } else {
    if (clearance_levels.empty()) throw InputError(what + ".clearance_levels: expected at least one level");
    for (size_t i = 0; i < clearance_levels.size(); ++i) {
      const int level = clearance_levels[i];
      if (level < 1 || level > 3) {
        throw InputError(what + ".clearance_levels: expected levels 1, 2 or 3, got " + std::to_string(level));
      }
      if (i > 0 && level <= clearance_levels[i - 1]) {
        throw InputError(what + ".clearance_levels: expected ascending levels");
      }
    }
  }
  if (approach_axis) {
    if (!(approach_axis->allFinite() && approach_axis->norm() > 0)) {
      throw InputError(what + ".approach_axis: expected a finite non-zero direction");
    }
    if (!(std::isfinite(approach_half_angle) && approach_half_angle >= 0 && approach_half_angle <= M_PI)) {
      throw InputError(what + ".approach_half_angle: expected radians in [0, pi]");
    }
  }
  if (workspace && (workspace->isEmpty() || !workspace->min().allFinite() || !workspace->max().allFinite())) {
    throw InputError(what + ".workspace: expected a finite, non-empty box");
  }
  for (const int c : candidates) {
    if (c < 0) throw InputError(what + ".candidates: expected instance indices >= 0, got " + std::to_string(c));
  }
  if (!(std::isfinite(pregrasp_distance) && pregrasp_distance >= 0 && pregrasp_distance <= 1)) {
    throw InputError(what + ".pregrasp_distance: expected metres in [0, 1], got " + std::to_string(pregrasp_distance));
  }
  if (!(max_burial >= 0 && max_burial <= 1)) {
    throw InputError(what + ".max_burial: expected a share in [0, 1] (1 = skip none), got " +
                     std::to_string(max_burial));
  }
  burial.Validate(what + ".burial");
}

namespace {
std::string Share(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", x);
  return text;
}
}  // namespace

PickResult PlanPicks(const quality::GraspSet& grasps, const pile::PileModel& pile, const gripper::Gripper& gripper,
                     const PickOptions& options) {
  options.Validate();
  // An empty hash is a set built in memory without provenance (a GraspSet{} filled by hand): nothing to compare.
  // A set read from a file always has a well-formed hash (io::LoadGraspSet refuses an empty or malformed one), so
  // for it these checks always run; a malformed hash given in memory never equals ContentHash() and is refused.
  if (options.check_hashes && !grasps.gripper_hash.empty() && grasps.gripper_hash != quality::ContentHash(gripper)) {
    throw InputError("grasp set: made for gripper " + grasps.gripper_name + " (hash " + grasps.gripper_hash +
                     "), not for this one (" + quality::ContentHash(gripper) + ")");
  }
  if (options.check_hashes && pile.part() && !grasps.part_hash.empty() &&
      grasps.part_hash != pile.part()->content_hash()) {
    throw InputError("grasp set: made for part " + grasps.part_name + " (hash " + grasps.part_hash +
                     "), not for the pile's part (" + pile.part()->content_hash() + ")");
  }
  const int num_instances = pile.num_instances();
  // The instances to plan on, in the order given (the ranking below does not depend on it).
  std::vector<int> candidates = options.candidates;
  if (candidates.empty()) {
    for (int i = 0; i < num_instances; ++i) candidates.push_back(i);
  } else {
    std::vector<char> seen(num_instances, 0);
    for (const int c : candidates) {
      if (c >= num_instances) {
        throw InputError("pick options.candidates: instance " + std::to_string(c) +
                         " does not exist (the pile "
                         "model has " +
                         std::to_string(num_instances) + " instances)");
      }
      if (seen[c]++) throw InputError("pick options.candidates: instance " + std::to_string(c) + " given twice");
    }
  }
  PickResult result;
  // Burial before the sweep: a clear pick on a part pinned under others still fails, so a candidate buried beyond
  // max_burial gets no grasp tested. Measured on every candidate, also without a threshold, for the report.
  const bool can_judge_burial = pile.has_surface() && pile.part() != nullptr;
  if (!can_judge_burial && options.max_burial < 1 && !candidates.empty()) {
    throw InputError(
        "pick options.max_burial: the pile model has no measured surface (a model of known parts) to "
        "judge burial by; expected 1 (skip none)");
  }
  result.burial_per_candidate.assign(num_instances, pile::Burial{});
  result.skipped_per_candidate.assign(num_instances, "");
  std::vector<int> swept;
  // The instances cast on the grid: kept in the model when they were cast beside SGBM, else cast here, one candidate
  // per thread (a candidate's box is too small to share out its rows).
  const std::vector<pile::PartRender>* renders = pile.instance_renders();
  std::vector<pile::PartRender> cast;
  if (can_judge_burial && renders == nullptr) {
    cast.resize(num_instances);
    std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
    for (size_t i = 0; i < candidates.size(); ++i) {
      const int c = candidates[i];
      try {
        cast[c] = pile::RenderPart(*pile.part(), pile.camera_from_parts()[c], pile.surface().camera());
      } catch (...) {
#pragma omp critical(bestpick_burial_failure)
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    renders = &cast;
  }
  for (const int c : candidates) {
    if (can_judge_burial) {
      result.burial_per_candidate[c] = pile::MeasureBurial((*renders)[c], pile.measured_depth(), options.burial);
    }
    const double burial = result.burial_per_candidate[c].burial();
    if (burial > options.max_burial) {  // NaN (nothing measured) is swept
      result.skipped_per_candidate[c] = "burial " + Share(burial) + " above max_burial " + Share(options.max_burial);
      continue;
    }
    swept.push_back(c);
  }
  candidates = std::move(swept);
  // The bodies of every clearance tried, in ascending order (the palm is the same at every level).
  std::vector<std::vector<gripper::Box>> levels;
  std::vector<int> level_numbers;
  if (options.margin) {
    levels.push_back(gripper.Bodies(gripper::Clearance::Margin(*options.margin)));
    level_numbers.push_back(1);
  } else {
    for (const int level : options.clearance_levels) {
      levels.push_back(gripper.Bodies(gripper::Clearance::Level(level)));
      level_numbers.push_back(level);
    }
  }
  const double cos_cone = std::cos(options.approach_half_angle);
  const Eigen::Vector3d axis = options.approach_axis ? options.approach_axis->normalized() : Eigen::Vector3d::UnitZ();
  const bool has_filter = options.approach_axis.has_value() || options.workspace.has_value();
  const auto reachable = [&](int c, int g) {
    const Eigen::Isometry3d camera_from_gripper = pile.camera_from_parts()[c] * grasps.grasps[g].X_PG;
    return !((options.approach_axis && camera_from_gripper.linear().col(2).dot(axis) < cos_cone) ||
             (options.workspace && !options.workspace->contains(camera_from_gripper.translation())));
  };

  // Reachability before η: per candidate, the approach cone and the workspace run over the whole set in rank order
  // and η counts the best grasps that pass them, so a cone cannot leave a candidate with fewer grasps than it could
  // use. Without a filter this is the paper's top η of the set.
  result.clear_per_candidate.assign(num_instances, 0);
  result.filtered_per_candidate.assign(num_instances, 0);
  result.reachable_per_candidate.assign(num_instances, 0);
  const int set_size = static_cast<int>(grasps.grasps.size());
  const int eta = options.eta == 0 ? set_size : std::min(options.eta, set_size);
  std::vector<std::vector<int>> chosen(candidates.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    const int c = candidates[i];
    int& kept = result.reachable_per_candidate[c];
    if (!has_filter) {
      for (int g = 0; g < eta; ++g) chosen[i].push_back(g);
      kept = set_size;
      continue;
    }
    for (int g = 0; g < set_size; ++g) {
      if (!reachable(c, g)) continue;
      ++kept;
      if (static_cast<int>(chosen[i].size()) < eta) chosen[i].push_back(g);
    }
    result.filtered_per_candidate[c] = set_size - kept;
  }
  std::vector<std::pair<int, int>> pairs;  // (candidate, grasp), candidates in order, grasps best first
  for (size_t i = 0; i < candidates.size(); ++i)
    for (const int g : chosen[i]) pairs.emplace_back(candidates[i], g);

  // The pre-grasp pose in the gripper frame: Ψ_g moved back along the approach.
  const Eigen::Isometry3d pregrasp_from_gripper(Eigen::Translation3d(0, 0, options.pregrasp_distance));
  const int num_pairs = static_cast<int>(pairs.size());
  std::vector<int> passed(num_pairs, 0);  // highest index into `levels` passed + 1
  std::vector<std::int64_t> checks(num_pairs, 0);
#pragma omp parallel for schedule(dynamic, 16)
  for (int k = 0; k < num_pairs; ++k) {
    const auto [c, g] = pairs[k];
    const Eigen::Isometry3d camera_from_gripper = pile.camera_from_parts()[c] * grasps.grasps[g].X_PG;
    const Eigen::Isometry3d camera_from_pregrasp = camera_from_gripper * pregrasp_from_gripper.inverse();
    const auto clear_at = [&](const std::vector<gripper::Box>& bodies, const Eigen::Isometry3d& camera_from_g) {
      for (const gripper::Box& body : bodies)
        if (pile.Collides(body.size, camera_from_g * body.X_GB)) return false;
      return true;
    };
    for (size_t l = 0; l < levels.size(); ++l) {
      ++checks[k];
      if (!clear_at(levels[l], camera_from_gripper)) break;
      if (options.pregrasp_distance > 0 && !clear_at(levels[l], camera_from_pregrasp)) break;
      passed[k] = static_cast<int>(l) + 1;
    }
  }

  for (int k = 0; k < num_pairs; ++k) {
    const auto [c, g] = pairs[k];
    result.checks += checks[k];
    if (passed[k] == 0) continue;
    ++result.clear_per_candidate[c];
    const quality::Grasp& grasp = grasps.grasps[g];
    Pick pick;
    pick.candidate = c;
    pick.grasp = g;
    pick.Q = grasp.Q;
    pick.q = grasp.q;
    pick.r = grasp.r;
    pick.camera_from_gripper = pile.camera_from_parts()[c] * grasp.X_PG;
    pick.camera_from_pregrasp = pick.camera_from_gripper * pregrasp_from_gripper.inverse();
    pick.clearance_level = level_numbers[passed[k] - 1];
    result.picks.push_back(pick);
  }
  std::stable_sort(result.picks.begin(), result.picks.end(), [](const Pick& a, const Pick& b) {
    if (a.Q != b.Q) return a.Q > b.Q;
    if (a.candidate != b.candidate) return a.candidate < b.candidate;
    return a.grasp < b.grasp;
  });
  return result;
}

}  // namespace bestpick::picks
