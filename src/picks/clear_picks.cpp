#include "bestpick/picks/clear_picks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/quality/generate.hpp"
#include "bestpick/quality/pickability.hpp"

namespace bestpick::picks {

void PickOptions::Validate(const std::string& what) const {
  if (eta < kEtaAuto) {
    throw InputError(what + ".eta: expected a number of grasps >= 0 (0 = all) or kEtaAuto (-1, by the budget), got " +
                     std::to_string(eta));
  }
  if (!(sweep_budget > 0 && sweep_budget <= kMaxSweepBudget)) {
    throw InputError(what + ".sweep_budget: expected seconds in (0, 10], got " + std::to_string(sweep_budget));
  }
  if (!(max_stop_short == kStopShortAuto || (max_stop_short >= 0 && max_stop_short <= kMaxStopShort))) {
    throw InputError(what + ".max_stop_short: expected metres in [0, 0.05] or auto, got " +
                     std::to_string(max_stop_short));
  }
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
  if (!(std::isfinite(lift_distance) && lift_distance >= 0 && lift_distance <= 1)) {
    throw InputError(what + ".lift_distance: expected metres in [0, 1], got " + std::to_string(lift_distance));
  }
  if (lift_axis && !(lift_axis->allFinite() && lift_axis->norm() > 0)) {
    throw InputError(what + ".lift_axis: expected a finite non-zero direction");
  }
  if (!(spread == kSpreadAuto || (spread >= 0 && spread <= 0.1))) {
    throw InputError(what + ".spread: expected metres in [0, 0.1] or auto, got " + std::to_string(spread));
  }
  if (!(opening_margin >= 0 && opening_margin <= 0.1)) {
    throw InputError(what + ".opening_margin: expected metres in [0, 0.1], got " + std::to_string(opening_margin));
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

// η of the budget: the largest per-candidate count whose sweep, at its most checks (every level of every pair),
// fits `budget_checks`, each candidate taking at most what it has (a candidate with fewer reachable grasps leaves
// the rest to the others); at least 1, so that each candidate has its best grasp swept.
int EtaOfBudget(const std::vector<int>& reachable, int checks_per_pair, std::int64_t budget_checks) {
  const auto cost = [&](int eta) {
    std::int64_t pairs = 0;
    for (const int n : reachable) pairs += std::min(n, eta);
    return pairs * checks_per_pair;
  };
  int low = 1, high = 1;
  for (const int n : reachable) high = std::max(high, n);
  if (cost(high) <= budget_checks) return high;
  while (high - low > 1) {  // cost(low) fits (or low is 1), cost(high) does not
    const int mid = low + (high - low) / 2;
    (cost(mid) <= budget_checks ? low : high) = mid;
  }
  return low;
}

// The gripper `distance` from cHg: back along its approach (−z of Ψ_g), or along `axis` (camera frame).
Eigen::Isometry3d Moved(const Eigen::Isometry3d& camera_from_gripper, double distance,
                        const std::optional<Eigen::Vector3d>& axis) {
  if (!axis) return camera_from_gripper * Eigen::Translation3d(0, 0, -distance);
  return Eigen::Translation3d(distance * axis->normalized()) * camera_from_gripper;
}

// The grasp's width at its contacts along the closing direction (gripper x), plus the margin, at most `opening`.
double OpeningOf(const quality::Grasp& grasp, double margin, double opening) {
  if (grasp.points.rows() == 0) return opening;
  const Eigen::Vector3d closing = grasp.X_PG.linear().col(0);
  const Eigen::VectorXd along = grasp.points * closing;
  return std::min(opening, along.maxCoeff() - along.minCoeff() + margin);
}

// The `eta` grasps to sweep of `ranked` (indices into the set, ascending: best first): the best ones, or with `spread`
// > 0 the best that are no near-duplicate of a better one chosen (a tool centre point within `spread` metres and an
// approach within 45°: one neighbour would block both), topped up with the best skipped ones.
std::vector<int> ChooseGrasps(const quality::GraspSet& grasps, const std::vector<int>& ranked, int eta, double spread) {
  const size_t count = std::min<size_t>(ranked.size(), static_cast<size_t>(std::max(eta, 0)));
  if (spread <= 0 || count == ranked.size()) return std::vector<int>(ranked.begin(), ranked.begin() + count);
  const double cos_near = std::cos(M_PI / 4);
  std::vector<int> chosen, skipped;
  for (const int g : ranked) {
    if (chosen.size() == count) break;
    const Eigen::Isometry3d& pose = grasps.grasps[g].X_PG;
    bool near = false;
    for (const int c : chosen) {
      const Eigen::Isometry3d& other = grasps.grasps[c].X_PG;
      if ((pose.translation() - other.translation()).norm() < spread &&
          pose.linear().col(2).dot(other.linear().col(2)) > cos_near) {
        near = true;
        break;
      }
    }
    (near ? skipped : chosen).push_back(g);
  }
  for (size_t k = 0; chosen.size() < count && k < skipped.size(); ++k) chosen.push_back(skipped[k]);
  std::sort(chosen.begin(), chosen.end());  // back in rank order: a set's indices are its ranks
  return chosen;
}

// The steps a stop short tries up to `limit`: kStopShortStep apart, the last one `limit` itself.
int StopShortSteps(double limit) { return static_cast<int>(std::ceil(limit / PickOptions::kStopShortStep - 1e-9)); }

std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g mm", metres * 1000);
  return text;
}

std::string Degrees(double radians) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f°", radians * 180 / M_PI);
  return text;
}
}  // namespace

int Blockers::total() const {
  int n = surface + bin;
  for (const auto& [instance, count] : instances) n += count;
  return n;
}

std::string NoPickReason(const PickResult& result, int instance, const PickOptions& options,
                         const std::vector<std::string>& labels) {
  const auto at = [instance](const auto& per_candidate) {
    using Value = typename std::decay_t<decltype(per_candidate)>::value_type;
    return instance >= 0 && instance < static_cast<int>(per_candidate.size()) ? per_candidate[instance] : Value{};
  };
  if (!at(result.skipped_per_candidate).empty()) return at(result.skipped_per_candidate);
  if (at(result.clear_per_candidate) > 0) return "";
  if (at(result.reachable_per_candidate) == 0) {
    if (at(result.filtered_per_candidate) == 0) return "the grasp set is empty";
    const bool cone = options.approach_axis.has_value(), box = options.workspace.has_value();
    if (cone && box)
      return "no grasp within the " + Degrees(options.approach_half_angle) + " approach cone and the workspace";
    if (cone) return "no grasp within the " + Degrees(options.approach_half_angle) + " approach cone";
    return "no grasp with its tool centre point inside the workspace";
  }
  const Blockers blocked = at(result.blocked_per_candidate);
  const int first_level = options.margin ? 1 : options.clearance_levels.front();
  std::string text = "every grasp swept collides at " +
                     (options.margin ? std::string("the margin") : "clearance level " + std::to_string(first_level));
  // With a stop short: also backed off, so that the reason does not read as if the pose alone were tried.
  if (result.max_stop_short > 0) text += ", also stopped short (up to " + Millimetres(result.max_stop_short) + ")";
  text += ":";
  const char* separator = " ";
  const auto add = [&](int count, const std::string& what) {
    if (count == 0) return;
    text += separator + std::to_string(count) + " with " + what;
    separator = ", ";
  };
  add(blocked.surface, "the measured surface");
  add(blocked.bin, "the bin");
  for (const auto& [other, count] : blocked.instances) {
    add(count, other < static_cast<int>(labels.size()) ? labels[other] : "instance " + std::to_string(other));
  }
  if (blocked.pregrasp > 0 || blocked.lift > 0) {
    std::string where;
    if (blocked.pregrasp > 0) where = std::to_string(blocked.pregrasp) + " of them at the pre-grasp";
    if (blocked.lift > 0) {
      where += (where.empty() ? "" : ", ") + std::to_string(blocked.lift) + (where.empty() ? " of them" : "") +
               " at the lift";
    }
    text += " (" + where + ")";
  }
  return text;
}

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
  const std::vector<int> planned = candidates;  // the candidates asked for, the skipped ones included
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
  result.swept_per_candidate.assign(num_instances, 0);
  result.blocked_per_candidate.assign(num_instances, Blockers{});
  result.reason_per_candidate.assign(num_instances, "");
  result.filtered_per_candidate.assign(num_instances, 0);
  result.reachable_per_candidate.assign(num_instances, 0);
  const int set_size = static_cast<int>(grasps.grasps.size());
  // Per candidate, its reachable grasps in rank order (without a filter: the whole set, not listed).
  std::vector<std::vector<int>> kept(candidates.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    const int c = candidates[i];
    if (!has_filter) {
      result.reachable_per_candidate[c] = set_size;
      continue;
    }
    for (int g = 0; g < set_size; ++g)
      if (reachable(c, g)) kept[i].push_back(g);
    result.reachable_per_candidate[c] = static_cast<int>(kept[i].size());
    result.filtered_per_candidate[c] = set_size - result.reachable_per_candidate[c];
  }
  std::vector<int> reachable_counts;
  for (const int c : candidates) reachable_counts.push_back(result.reachable_per_candidate[c]);
  int most_reachable = 0;
  for (const int n : reachable_counts) most_reachable = std::max(most_reachable, n);
  result.max_stop_short = options.max_stop_short != PickOptions::kStopShortAuto            ? options.max_stop_short
                          : grasps.parameters.contact_model == quality::ContactModel::kPad ? gripper.params().tip
                                                                                           : 0.0;
  // The most checks a pair can cost: every level, for the grasp and for its pre-grasp and lift when asked for, and
  // every step of a stop short and its clearance.
  const int poses_per_pair = 1 + (options.pregrasp_distance > 0) + (options.lift_distance > 0);
  const double last_step = result.max_stop_short - PickOptions::kStopShortClearance;
  const int checks_per_pair = poses_per_pair * static_cast<int>(options.margin ? 1 : options.clearance_levels.size()) +
                              (last_step > 0 ? StopShortSteps(last_step) + 1 : 0);
  int eta = set_size;
  if (options.eta == PickOptions::kEtaAuto) {
    const auto budget_checks = static_cast<std::int64_t>(options.sweep_budget * PickOptions::kBudgetChecksPerSecond);
    eta = EtaOfBudget(reachable_counts, checks_per_pair, budget_checks);
  } else if (options.eta > 0) {
    eta = std::min(options.eta, set_size);
  }
  result.eta = std::min(eta, most_reachable);
  result.whole_set = eta >= most_reachable;
  result.spread = options.spread != PickOptions::kSpreadAuto ? options.spread
                  : options.eta == PickOptions::kEtaAuto     ? PickOptions::kBudgetSpread
                                                             : 0.0;
  // Without a filter every candidate has the whole set, in rank order, and so the same choice: made once.
  std::vector<int> unfiltered;
  if (!has_filter) {
    std::vector<int> whole_set(set_size);
    for (int g = 0; g < set_size; ++g) whole_set[g] = g;
    unfiltered = ChooseGrasps(grasps, whole_set, eta, result.spread);
  }
  std::vector<std::vector<int>> chosen(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    chosen[i] = has_filter ? ChooseGrasps(grasps, kept[i], eta, result.spread) : unfiltered;
    result.swept_per_candidate[candidates[i]] = static_cast<int>(chosen[i].size());
  }
  std::vector<std::pair<int, int>> pairs;  // (candidate, grasp), candidates in order, grasps best first
  for (size_t i = 0; i < candidates.size(); ++i)
    for (const int g : chosen[i]) pairs.emplace_back(candidates[i], g);

  const int num_pairs = static_cast<int>(pairs.size());
  std::vector<int> passed(num_pairs, 0);  // highest index into `levels` passed + 1
  std::vector<std::int64_t> checks(num_pairs, 0);
  std::vector<double> stop_short(num_pairs, 0.0);
  // What the first level met first, for the pairs that are no pick, and where: 0 the grasp, 1 the pre-grasp, 2 the
  // lift.
  std::vector<pile::Obstacle> first_hit(num_pairs);
  std::vector<char> hit_where(num_pairs, 0);
#pragma omp parallel for schedule(dynamic, 16)
  for (int k = 0; k < num_pairs; ++k) {
    const auto [c, g] = pairs[k];
    const auto hit_at = [&](const std::vector<gripper::Box>& bodies, const Eigen::Isometry3d& camera_from_g) {
      for (const gripper::Box& body : bodies) {
        const pile::Obstacle hit = pile.FirstHit(body.size, camera_from_g * body.X_GB);
        if (hit) return hit;
      }
      return pile::Obstacle{};
    };
    // The grasp's pose, or the first step back from it at which the first level is clear (a stop short).
    const Eigen::Isometry3d at_grasp = pile.camera_from_parts()[c] * grasps.grasps[g].X_PG;
    ++checks[k];
    pile::Obstacle grasp_hit = hit_at(levels[0], at_grasp);
    if (grasp_hit && result.max_stop_short > 0) {
      // The first clear step, then kStopShortClearance further back, within the limit: the tips keep that much
      // from what they met, which a measured surface places a millimetre or so off.
      const double limit =
          std::min(result.max_stop_short, quality::PadBackoffLimit(grasps.grasps[g], gripper.params().tip));
      const double last = limit - PickOptions::kStopShortClearance;
      const int steps = last > 0 ? StopShortSteps(last) : 0;
      for (int s = 1; s <= steps; ++s) {
        const double first_clear = std::min(s * PickOptions::kStopShortStep, last);
        ++checks[k];
        if (hit_at(levels[0], Moved(at_grasp, first_clear, {}))) continue;
        const double stop = first_clear + PickOptions::kStopShortClearance;
        ++checks[k];
        if (!hit_at(levels[0], Moved(at_grasp, stop, {}))) {
          stop_short[k] = stop;
          grasp_hit = {};
        }
        break;
      }
    }
    if (grasp_hit) {  // what it met at the grasp's own pose
      first_hit[k] = grasp_hit;
      continue;
    }
    const Eigen::Isometry3d camera_from_gripper = Moved(at_grasp, stop_short[k], {});
    const Eigen::Isometry3d camera_from_pregrasp = Moved(camera_from_gripper, options.pregrasp_distance, {});
    const Eigen::Isometry3d camera_from_lift = Moved(camera_from_gripper, options.lift_distance, options.lift_axis);
    for (size_t l = 0; l < levels.size(); ++l) {
      pile::Obstacle hit;
      if (l > 0) {
        ++checks[k];
        hit = hit_at(levels[l], camera_from_gripper);
      }
      char where = 0;
      if (!hit && options.pregrasp_distance > 0) {
        hit = hit_at(levels[l], camera_from_pregrasp);
        where = 1;
      }
      if (!hit && options.lift_distance > 0) {
        hit = hit_at(levels[l], camera_from_lift);
        where = 2;
      }
      if (hit) {
        if (l == 0) {
          first_hit[k] = hit;
          hit_where[k] = where;
        }
        break;
      }
      passed[k] = static_cast<int>(l) + 1;
    }
  }

  std::map<std::pair<int, int>, int> instance_hits;  // (candidate, instance) -> grasps, in order
  for (int k = 0; k < num_pairs; ++k) {
    const auto [c, g] = pairs[k];
    result.checks += checks[k];
    if (passed[k] == 0) {
      Blockers& blocked = result.blocked_per_candidate[c];
      const pile::Obstacle& hit = first_hit[k];
      if (hit.kind == pile::Obstacle::Kind::kSurface) ++blocked.surface;
      if (hit.kind == pile::Obstacle::Kind::kBin) ++blocked.bin;
      if (hit.kind == pile::Obstacle::Kind::kInstance) ++instance_hits[{c, hit.instance}];
      blocked.pregrasp += hit_where[k] == 1;
      blocked.lift += hit_where[k] == 2;
      continue;
    }
    ++result.clear_per_candidate[c];
    const quality::Grasp& grasp = grasps.grasps[g];
    Pick pick;
    pick.candidate = c;
    pick.grasp = g;
    pick.Q = grasp.Q;
    pick.q = grasp.q;
    pick.r = grasp.r;
    pick.stop_short = stop_short[k];
    pick.camera_from_gripper = Moved(pile.camera_from_parts()[c] * grasp.X_PG, stop_short[k], {});
    pick.camera_from_pregrasp = Moved(pick.camera_from_gripper, options.pregrasp_distance, {});
    pick.camera_from_lift = Moved(pick.camera_from_gripper, options.lift_distance, options.lift_axis);
    pick.opening = OpeningOf(grasp, options.opening_margin, gripper.opening());
    pick.clearance_level = level_numbers[passed[k] - 1];
    result.picks.push_back(pick);
  }
  for (const auto& [key, count] : instance_hits)
    result.blocked_per_candidate[key.first].instances.push_back({key.second, count});
  std::stable_sort(result.picks.begin(), result.picks.end(), [](const Pick& a, const Pick& b) {
    if (a.Q != b.Q) return a.Q > b.Q;
    if (a.candidate != b.candidate) return a.candidate < b.candidate;
    return a.grasp < b.grasp;
  });
  for (const int c : planned) result.reason_per_candidate[c] = NoPickReason(result, c, options);
  return result;
}

}  // namespace bestpick::picks
