#include <algorithm>
#include <limits>
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bestpick/core/error.hpp"
#include "bestpick/picks/clear_picks.hpp"
#include "bindings.hpp"
#include "record.hpp"

namespace py = pybind11;

namespace bestpick::python {

int EtaArg(const py::object& eta) {
  if (eta.is_none()) return 0;
  if (py::isinstance<py::str>(eta)) {
    if (eta.cast<std::string>() == "auto") return picks::PickOptions::kEtaAuto;
    throw InputError("eta: expected 'auto', None (the whole set) or a number of grasps >= 1, got '" +
                     eta.cast<std::string>() + "'");
  }
  return IntArgument(eta, "eta", 1, std::numeric_limits<int>::max());
}

// An option that is "auto" (`automatic`, which a number may not stand for) or metres; PickOptions::Validate
// checks the range, which `expected` names.
static double AutoOrMetresArg(const py::object& value, double automatic, const std::string& expected) {
  if (py::isinstance<py::str>(value)) {
    if (value.cast<std::string>() == "auto") return automatic;
    throw InputError(expected + ", got '" + value.cast<std::string>() + "'");
  }
  if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value)) throw InputError(expected);
  const double metres = value.cast<double>();
  if (metres == automatic) throw InputError(expected);
  return metres;
}

double SpreadArg(const py::object& spread) {
  return AutoOrMetresArg(spread, picks::PickOptions::kSpreadAuto, "spread: expected 'auto' or metres in [0, 0.1]");
}

double StopShortArg(const py::object& stop_short) {
  return AutoOrMetresArg(stop_short, picks::PickOptions::kStopShortAuto,
                         "stop_short: expected 'auto' or metres in [0, 0.05]");
}

picks::PickOptions PickOptionsArg(const py::object& eta, const std::vector<int>& clearance,
                                  const std::optional<double>& margin,
                                  const std::optional<Eigen::Vector3d>& approach_axis, double approach_half_angle,
                                  const std::optional<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>& workspace,
                                  bool check_hashes, double pregrasp_distance, double max_burial,
                                  double burial_tolerance, double sweep_budget, double lift,
                                  const std::optional<Eigen::Vector3d>& lift_axis, double opening_margin,
                                  const py::object& spread, const py::object& stop_short) {
  picks::PickOptions options;
  options.spread = SpreadArg(spread);
  options.max_stop_short = StopShortArg(stop_short);
  options.eta = EtaArg(eta);
  options.sweep_budget = sweep_budget;
  options.lift_distance = lift;
  options.lift_axis = lift_axis;
  options.opening_margin = opening_margin;
  options.clearance_levels = clearance;
  options.check_hashes = check_hashes;
  options.margin = margin;
  options.approach_axis = approach_axis;
  options.approach_half_angle = approach_half_angle;
  options.pregrasp_distance = pregrasp_distance;
  options.max_burial = max_burial;
  options.burial.tolerance = burial_tolerance;
  if (workspace) {
    options.workspace = Eigen::AlignedBox3d(workspace->row(0).transpose(), workspace->row(1).transpose());
  }
  return options;
}

py::dict PicksDict(const picks::PickResult& result) {
  const py::ssize_t n = static_cast<py::ssize_t>(result.picks.size());
  py::array_t<int> candidate(n), grasp(n), level(n);
  py::array_t<double> Q(n), q(n), r(n), opening(n), stop_short(n), poses({n, py::ssize_t{4}, py::ssize_t{4}}),
      pregrasps({n, py::ssize_t{4}, py::ssize_t{4}}), lifts({n, py::ssize_t{4}, py::ssize_t{4}});
  for (py::ssize_t i = 0; i < n; ++i) {
    const picks::Pick& p = result.picks[i];
    candidate.mutable_at(i) = p.candidate;
    grasp.mutable_at(i) = p.grasp;
    level.mutable_at(i) = p.clearance_level;
    Q.mutable_at(i) = p.Q;
    q.mutable_at(i) = p.q;
    r.mutable_at(i) = p.r;
    opening.mutable_at(i) = p.opening;
    stop_short.mutable_at(i) = p.stop_short;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        poses.mutable_at(i, a, b) = p.camera_from_gripper.matrix()(a, b);
        pregrasps.mutable_at(i, a, b) = p.camera_from_pregrasp.matrix()(a, b);
        lifts.mutable_at(i, a, b) = p.camera_from_lift.matrix()(a, b);
      }
    }
  }
  py::dict out;
  out["candidate"] = candidate;
  out["grasp"] = grasp;
  out["Q"] = Q;
  out["q"] = q;
  out["r"] = r;
  out["camera_from_gripper"] = poses;
  out["camera_from_pregrasp"] = pregrasps;
  out["camera_from_lift"] = lifts;
  out["opening"] = opening;
  out["stop_short"] = stop_short;
  out["clearance_level"] = level;
  out["checks"] = result.checks;
  out["clear_per_candidate"] = result.clear_per_candidate;
  out["filtered_per_candidate"] = result.filtered_per_candidate;
  out["reachable_per_candidate"] = result.reachable_per_candidate;
  // Burial per instance: the shares (NaN where they cannot be judged), the pixel counts they come from, and why a
  // candidate was skipped ('' = swept). Lists like the other per-candidate counts: the arrays are per pick.
  std::vector<double> burial, unmeasured;
  std::vector<int> silhouette, measured, covered;
  for (const pile::Burial& b : result.burial_per_candidate) {
    burial.push_back(b.burial());
    unmeasured.push_back(b.unmeasured());
    silhouette.push_back(b.silhouette);
    measured.push_back(b.measured);
    covered.push_back(b.covered);
  }
  out["burial_per_candidate"] = burial;
  out["unmeasured_per_candidate"] = unmeasured;
  out["silhouette_per_candidate"] = silhouette;
  out["measured_per_candidate"] = measured;
  out["covered_per_candidate"] = covered;
  out["skipped_per_candidate"] = result.skipped_per_candidate;
  // The sweep: η as chosen, whether it swept every reachable grasp, and why each candidate without a pick has none.
  out["eta"] = result.eta;
  out["whole_set"] = result.whole_set;
  out["spread"] = result.spread;
  out["max_stop_short"] = result.max_stop_short;
  out["swept_per_candidate"] = result.swept_per_candidate;
  out["reason_per_candidate"] = result.reason_per_candidate;
  py::list blocked;
  for (const picks::Blockers& b : result.blocked_per_candidate) {
    py::dict instances;
    for (const auto& [instance, count] : b.instances) instances[py::int_(instance)] = count;
    blocked.append(py::dict(py::arg("surface") = b.surface, py::arg("bin") = b.bin, py::arg("instances") = instances,
                            py::arg("pregrasp") = b.pregrasp, py::arg("lift") = b.lift));
  }
  out["blocked_per_candidate"] = blocked;
  return out;
}

pile::StageTimes StagesArg(const std::vector<std::pair<std::string, double>>& stages) {
  return pile::StageTimes(stages.begin(), stages.end());
}

// The dict of plan_picks back as the C++ result, for the one picks.json writer.
picks::PickResult PickResultArg(const py::object& picks) {
  const py::dict d =
      py::isinstance<Record<PicksTag>>(picks) ? picks.cast<const Record<PicksTag>&>().fields : picks.cast<py::dict>();
  const auto column = [&](const char* key) { return d[key].cast<std::vector<double>>(); };
  const std::vector<double> Q = column("Q"), q = column("q"), r = column("r");
  const auto candidate = d["candidate"].cast<std::vector<int>>(), grasp = d["grasp"].cast<std::vector<int>>(),
             level = d["clearance_level"].cast<std::vector<int>>();
  const auto poses = d["camera_from_gripper"].cast<std::vector<Eigen::Matrix4d>>();
  const auto pregrasps = d.contains("camera_from_pregrasp")
                             ? d["camera_from_pregrasp"].cast<std::vector<Eigen::Matrix4d>>()
                             : std::vector<Eigen::Matrix4d>{};
  const auto lifts = d.contains("camera_from_lift") ? d["camera_from_lift"].cast<std::vector<Eigen::Matrix4d>>()
                                                    : std::vector<Eigen::Matrix4d>{};
  const auto openings = d.contains("opening") ? column("opening") : std::vector<double>{};
  const auto stops = d.contains("stop_short") ? column("stop_short") : std::vector<double>{};
  const size_t n = Q.size();
  if (q.size() != n || r.size() != n || candidate.size() != n || grasp.size() != n || level.size() != n ||
      poses.size() != n || (!pregrasps.empty() && pregrasps.size() != n) || (!lifts.empty() && lifts.size() != n) ||
      (!openings.empty() && openings.size() != n) || (!stops.empty() && stops.size() != n))
    throw InputError("picks: expected the dict of plan_picks (its arrays differ in length)");
  picks::PickResult result;
  for (size_t i = 0; i < n; ++i) {
    picks::Pick pick;
    pick.candidate = candidate[i];
    pick.grasp = grasp[i];
    pick.Q = Q[i];
    pick.q = q[i];
    pick.r = r[i];
    pick.clearance_level = level[i];
    pick.camera_from_gripper = Eigen::Isometry3d(poses[i]);
    pick.camera_from_pregrasp = pregrasps.empty() ? pick.camera_from_gripper : Eigen::Isometry3d(pregrasps[i]);
    pick.camera_from_lift = lifts.empty() ? pick.camera_from_gripper : Eigen::Isometry3d(lifts[i]);
    pick.opening = openings.empty() ? 0.0 : openings[i];
    pick.stop_short = stops.empty() ? 0.0 : stops[i];
    result.picks.push_back(pick);
  }
  result.checks = d["checks"].cast<decltype(result.checks)>();
  result.clear_per_candidate = d["clear_per_candidate"].cast<std::vector<int>>();
  result.filtered_per_candidate = d["filtered_per_candidate"].cast<std::vector<int>>();
  if (d.contains("reachable_per_candidate"))
    result.reachable_per_candidate = d["reachable_per_candidate"].cast<std::vector<int>>();
  if (d.contains("silhouette_per_candidate")) {
    const auto silhouette = d["silhouette_per_candidate"].cast<std::vector<int>>(),
               measured = d["measured_per_candidate"].cast<std::vector<int>>(),
               covered = d["covered_per_candidate"].cast<std::vector<int>>();
    if (measured.size() != silhouette.size() || covered.size() != silhouette.size())
      throw InputError("picks: expected the dict of plan_picks (its burial counts differ in length)");
    for (size_t i = 0; i < silhouette.size(); ++i)
      result.burial_per_candidate.push_back(pile::Burial{silhouette[i], measured[i], covered[i]});
  }
  if (d.contains("skipped_per_candidate"))
    result.skipped_per_candidate = d["skipped_per_candidate"].cast<std::vector<std::string>>();
  if (d.contains("eta")) result.eta = d["eta"].cast<int>();
  if (d.contains("whole_set")) result.whole_set = d["whole_set"].cast<bool>();
  if (d.contains("spread")) result.spread = d["spread"].cast<double>();
  if (d.contains("max_stop_short")) result.max_stop_short = d["max_stop_short"].cast<double>();
  if (d.contains("swept_per_candidate")) result.swept_per_candidate = d["swept_per_candidate"].cast<std::vector<int>>();
  if (d.contains("reason_per_candidate"))
    result.reason_per_candidate = d["reason_per_candidate"].cast<std::vector<std::string>>();
  if (d.contains("blocked_per_candidate")) {
    for (const py::handle entry : d["blocked_per_candidate"].cast<py::list>()) {
      const py::dict b = entry.cast<py::dict>();
      picks::Blockers blockers;
      blockers.surface = b["surface"].cast<int>();
      blockers.bin = b["bin"].cast<int>();
      blockers.pregrasp = b["pregrasp"].cast<int>();
      if (b.contains("lift")) blockers.lift = b["lift"].cast<int>();
      for (const auto& [instance, count] : b["instances"].cast<py::dict>())
        blockers.instances.emplace_back(instance.cast<int>(), count.cast<int>());
      std::sort(blockers.instances.begin(), blockers.instances.end());
      result.blocked_per_candidate.push_back(std::move(blockers));
    }
  }
  return result;
}

void DefinePicks(py::module_& m) {
  BindRecord<PicksTag>(m, "Picks",
                       "The clear picks, ranked: arrays candidate, grasp, Q, q, r, camera_from_gripper, "
                       "clearance_level; checks; clear_per_candidate.");
  m.def(
      "plan_picks",
      [](const quality::GraspSet& grasps, const pile::PileModel& pile, const gripper::Gripper& gripper,
         const py::object& eta, const std::vector<int>& clearance, const std::optional<double>& margin,
         const std::optional<Eigen::Vector3d>& approach_axis, double approach_half_angle,
         const std::optional<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>& workspace,
         const std::optional<std::vector<int>>& candidates, bool check_hashes, double pregrasp, double max_burial,
         double burial_tolerance, double sweep_budget, double lift, const std::optional<Eigen::Vector3d>& lift_axis,
         double opening_margin, const py::object& spread, const py::object& stop_short) {
        picks::PickOptions options = PickOptionsArg(eta, clearance, margin, approach_axis, approach_half_angle,
                                                    workspace, check_hashes, pregrasp, max_burial, burial_tolerance,
                                                    sweep_budget, lift, lift_axis, opening_margin, spread, stop_short);
        if (candidates) {
          if (candidates->empty()) {
            throw InputError("plan_picks: candidates must name at least one instance, or be None for all");
          }
          options.candidates = *candidates;
        }
        picks::PickResult result;
        {
          py::gil_scoped_release release;
          result = picks::PlanPicks(grasps, pile, gripper, options);
        }
        return Record<PicksTag>{PicksDict(result)};
      },
      py::arg("grasp_set"), py::arg("pile_model"), py::arg("gripper"), py::arg("eta") = "auto",
      py::arg("clearance") = picks::PickOptions().clearance_levels, py::arg("margin") = py::none(),
      py::arg("approach_axis") = py::none(), py::arg("approach_half_angle") = picks::PickOptions().approach_half_angle,
      py::arg("workspace") = py::none(), py::arg("candidates") = py::none(), py::arg("check_hashes") = true,
      py::arg("pregrasp") = picks::PickOptions().pregrasp_distance,
      py::arg("max_burial") = picks::PickOptions().max_burial,
      py::arg("burial_tolerance") = picks::PickOptions().burial.tolerance,
      py::arg("sweep_budget") = picks::PickOptions().sweep_budget, py::arg("lift") = picks::PickOptions().lift_distance,
      py::arg("lift_axis") = py::none(), py::arg("opening_margin") = picks::PickOptions().opening_margin,
      py::arg("spread") = "auto", py::arg("stop_short") = "auto",
      "The clear picks of every candidate of the pile model with the top eta grasps ('auto': the whole set when its "
      "sweep fits sweep_budget seconds, counted in checks at SWEEP_CHECKS_PER_SECOND, else the most per candidate "
      "that fit; None: the whole set), ranked by Q (then candidate, then grasp): a dict of arrays (candidate, grasp, "
      "Q, q, r, camera_from_gripper N x 4 x "
      "4, clearance_level = the highest level clear) and the number of pick checks made. Optional filters: the "
      "approach within approach_half_angle of approach_axis (camera frame), the tool centre point inside "
      "workspace = [[xmin, ymin, zmin], [xmax, ymax, zmax]]. check_hashes=False uses a set made for another part "
      "or gripper (refused otherwise). candidates: the instance indices to plan on (None: "
      "every instance); every instance is an obstacle either way, and 'candidate' in the result and the "
      "per-candidate counts (one per instance) are instance indices. Burial (measure_burial, with "
      "burial_tolerance [m]) per candidate: burial_per_candidate (NaN where it cannot be judged), "
      "unmeasured_per_candidate, the pixel counts silhouette/measured/covered_per_candidate; candidates buried "
      "beyond max_burial (in [0, 1], 1 = none) are skipped, skipped_per_candidate says why ('' = swept). The sweep: "
      "eta (the most grasps swept per candidate), whole_set, swept_per_candidate, blocked_per_candidate (per "
      "instance a dict: surface, bin, instances {instance: grasps}, pregrasp: what the first level of each swept "
      "grasp that is no pick met first) and reason_per_candidate (one line for a candidate without a pick, else ''). "
      "For the robot: opening (per pick, the width at the contacts plus opening_margin [m], at most the gripper's "
      "opening), camera_from_pregrasp (pregrasp [m] back along the approach) and camera_from_lift (lift [m] back "
      "along the approach, or along lift_axis, a camera-frame direction), both checked like the grasp. spread [m]: "
      "when eta leaves grasps out, skip near-duplicates of "
      "better grasps chosen (a tool centre point within spread and an approach within 45 degrees); 0: the best eta; "
      "'auto': 10 mm when eta is 'auto', 0 for a given eta (the result's spread says which). stop_short [m]: how far "
      "the gripper may stop short of a grasp whose first level meets something at its pose, backed off along the "
      "approach in 1 mm steps while its contacts stay on the pads; 'auto': the gripper's tip for a set of pad "
      "contacts, 0 for the plane's (max_stop_short in the result; each pick's stop_short, its camera_from_gripper "
      "the stopped pose).");
  m.attr("SWEEP_CHECKS_PER_SECOND") = picks::PickOptions::kBudgetChecksPerSecond;
  m.attr("DEFAULT_SWEEP_BUDGET") = picks::PickOptions().sweep_budget;
  m.attr("BUDGET_SPREAD") = picks::PickOptions::kBudgetSpread;
}

}  // namespace bestpick::python
