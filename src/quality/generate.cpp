#include "bestpick/quality/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <numeric>

#include <omp.h>

#include "bestpick/core/content_hash.hpp"
#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/core/units.hpp"
#include "bestpick/grasp/cross_section.hpp"
#include "bestpick/grasp/feasibility.hpp"
#include "bestpick/grasp/pad_contacts.hpp"
#include "bestpick/gripper/content_hash.hpp"
#include "bestpick/mesh/auto_wireframe.hpp"
#include "bestpick/mesh/content_hash.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/mesh/plausibility.hpp"
#include "bestpick/mesh/resting_poses.hpp"
#include "bestpick/mesh/solid_preparation.hpp"
#include "bestpick/mesh/topology.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "bestpick/quality/coverage.hpp"
#include "bestpick/quality/pickability.hpp"
#include "bestpick/quality/robustness.hpp"

namespace bestpick::quality {

namespace {

// Refuses a wire-frame segment that lies so far from the part that no grasp along it can touch it: farther from the
// part's bounding box than the gripper's contact region reaches from the grasp frame's origin.
void CheckWireframeNearPart(const mesh::Wireframe& wireframe, const mesh::TriangleMesh& part,
                            const gripper::Gripper& gripper) {
  const gripper::ParallelGripperParams& g = gripper.params();
  const double reach = Eigen::Vector3d(g.opening / 2, g.finger_width / 2, g.finger_length).norm();
  const Eigen::AlignedBox3d box = part.bounds();
  for (int i = 0; i < wireframe.num_segments(); ++i) {
    const mesh::Segment& s = wireframe.segments()[i];
    // The distance to a box is convex along the segment: a golden-section search finds its minimum.
    auto distance = [&](double t) { return box.exteriorDistance(s.a + t * (s.b - s.a)); };
    double lo = 0, hi = 1;
    for (int iteration = 0; iteration < 80; ++iteration) {
      const double m1 = hi - 0.6180339887498949 * (hi - lo), m2 = lo + 0.6180339887498949 * (hi - lo);
      if (distance(m1) <= distance(m2)) {
        hi = m2;
      } else {
        lo = m1;
      }
    }
    const double nearest = std::min({distance(0), distance(1), distance((lo + hi) / 2)});
    if (nearest > reach)
      throw InputError("wire-frame: segment " + std::to_string(i) + " lies " + FormatLength(nearest) +
                       " from the part, beyond the " + FormatLength(reach) +
                       " the gripper reaches: is the wire-frame in the part's frame and unit?");
  }
}

// The inputs of a run as the grasp set records them (the derived fields are filled in later).
GraspParameters ParametersOf(const GenerateOptions& options) {
  GraspParameters p;
  static_cast<GenerationParameters&>(p) = options;
  return p;
}

// The part as every evaluation needs it (mesh::PartModel: surface, solid, their trees, centre of mass, ρ) with the
// gripper's feasibility test on its solid.
struct RatedPart {
  const mesh::PartModel& model;
  grasp::FeasibilityChecker checker;

  RatedPart(const mesh::PartModel& part, const gripper::Gripper& gripper) : model(part), checker(part, gripper) {}
};

// The space the pads sweep when the fingers close (the pad contact model).
grasp::PadFootprint PadOf(const gripper::Gripper& gripper) {
  const gripper::ParallelGripperParams& g = gripper.params();
  grasp::PadFootprint pad;
  pad.half_width = g.opening / 2;
  pad.half_pad_width = g.finger_width / 2;
  pad.z_max = g.tip;
  pad.z_min = g.tip - g.finger_length;
  return pad;
}

// Per-thread evaluation of poses: feasibility, contacts, q. Owns its scratch buffers.
class PoseEvaluator {
 public:
  PoseEvaluator(const RatedPart& part, const gripper::Gripper& gripper, const GenerateOptions& options)
      : part_(part),
        checker_(part.checker),
        half_extents_(gripper.psi_half_extents()),
        pad_(PadOf(gripper)),
        model_(options.contact_model) {
    contact_options_.epsilon = options.epsilon;
    contact_options_.spacing = options.contact_spacing;
    epsilon_options_.cone_edges = options.cone_edges;
    epsilon_options_.mu = options.mu;
    epsilon_options_.method = options.method;
  }

  bool Feasible(const Eigen::Isometry3d& X_PG) const { return checker_.IsFeasible(X_PG); }

  /// Whether some pose given to Quality() had the part between its fingers (a non-empty section).
  bool touched() const { return touched_; }

  /// The contacts of a pose; `hull_only` keeps just those that span the wrench space (the same q, less work).
  const std::vector<grasp::Contact>& Contacts(const Eigen::Isometry3d& X_PG, bool hull_only) {
    if (model_ == ContactModel::kPad) {
      contacts_ = grasp::ComputePadContacts(part_.model.surface_bvh(), X_PG, pad_, contact_options_.epsilon, scratch_);
    } else {
      grasp::ComputeCrossSection(part_.model.surface_bvh(), X_PG, half_extents_, section_, scratch_);
      contact_options_.hull_only = hull_only;
      contacts_ = grasp::ComputeContacts(section_, X_PG, contact_options_);
    }
    return contacts_;
  }

  /// q of a pose whatever its feasibility (−1 when not force-closed).
  double Quality(const Eigen::Isometry3d& X_PG) {
    if (Contacts(X_PG, /*hull_only=*/true).empty()) return -1;
    touched_ = true;
    if (contacts_.size() < 2) return -1;
    const std::vector<grasp::Contact>& contacts = grasp::WrenchSpanningContacts(contacts_, reduced_);
    points_.resize(static_cast<Eigen::Index>(contacts.size()), 3);
    normals_.resize(static_cast<Eigen::Index>(contacts.size()), 3);
    for (size_t i = 0; i < contacts.size(); ++i) {
      points_.row(static_cast<Eigen::Index>(i)) = contacts[i].point_P.transpose();
      normals_.row(static_cast<Eigen::Index>(i)) = contacts[i].normal_P.transpose();
    }
    return epsilon_.Evaluate(points_, normals_, part_.model.center_of_mass(), part_.model.rho(), epsilon_options_);
  }

  /// q of the pose (−1 when not stable), or −1 with feasible = false.
  double Evaluate(const Eigen::Isometry3d& X_PG, bool* feasible) {
    *feasible = Feasible(X_PG);
    return *feasible ? Quality(X_PG) : -1;
  }

 private:
  const RatedPart& part_;
  const grasp::FeasibilityChecker& checker_;
  Eigen::Vector2d half_extents_;
  grasp::PadFootprint pad_;
  ContactModel model_;
  grasp::ContactOptions contact_options_;
  EpsilonOptions epsilon_options_;
  EpsilonEvaluator epsilon_;
  std::vector<grasp::SectionSegment> section_;
  std::vector<int> scratch_;
  std::vector<grasp::Contact> contacts_, reduced_;
  ContactMatrix points_, normals_;
  bool touched_ = false;
};

// The contacts of a twin seen from its own gripper frame: the same points, the fingers swapped, +x side first.
std::vector<grasp::Contact> Mirrored(std::vector<grasp::Contact> contacts) {
  for (grasp::Contact& c : contacts) c.side = -c.side;
  std::stable_partition(contacts.begin(), contacts.end(), [](const grasp::Contact& c) { return c.side > 0; });
  return contacts;
}

void FillContacts(const std::vector<grasp::Contact>& contacts, Grasp& grasp) {
  grasp.points.resize(static_cast<Eigen::Index>(contacts.size()), 3);
  grasp.normals.resize(static_cast<Eigen::Index>(contacts.size()), 3);
  for (size_t i = 0; i < contacts.size(); ++i) {
    grasp.points.row(static_cast<Eigen::Index>(i)) = contacts[i].point_P.transpose();
    grasp.normals.row(static_cast<Eigen::Index>(i)) = contacts[i].normal_P.transpose();
  }
}

// Runs body(i, evaluator) for i in [0, n) over OpenMP threads, each with its own PoseEvaluator; the first exception
// thrown is rethrown after the loop (an exception must not leave an OpenMP region).
template <typename Body>
bool ParallelOverPoses(std::int64_t n, const RatedPart& part, const gripper::Gripper& gripper,
                       const GenerateOptions& options, ProgressReporter* progress, int poses_per_item,
                       const Body& body) {
  std::exception_ptr failure;
  std::mutex failure_mutex;
  bool touched = false;
#pragma omp parallel reduction(|| : touched)
  {
    PoseEvaluator evaluator(part, gripper, options);
#pragma omp for schedule(dynamic, 32)
    for (std::int64_t i = 0; i < n; ++i) {
      try {
        body(i, evaluator);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      if (progress) progress->Advance(poses_per_item);
    }
    touched = touched || evaluator.touched();
  }
  if (failure) std::rethrow_exception(failure);
  return touched;
}

}  // namespace

std::string ContentHash(const mesh::TriangleMesh& mesh) { return mesh::ComputeContentHash(mesh); }

std::string ContentHash(const gripper::Gripper& gripper) { return gripper::ComputeContentHash(gripper); }

GraspSet GraspSet::Top(int eta) const {
  BESTPICK_CHECK_ARG(eta >= 0, "eta must be >= 0, got " + std::to_string(eta));
  GraspSet out = *this;
  if (static_cast<size_t>(eta) < out.grasps.size()) out.grasps.resize(eta);
  return out;
}

GraspSet GraspSet::TopFraction(double fraction) const {
  BESTPICK_CHECK_ARG(std::isfinite(fraction) && fraction >= 0 && fraction <= 1,
                     "fraction must be in [0, 1], got " + std::to_string(fraction));
  return Top(static_cast<int>(std::ceil(fraction * static_cast<double>(grasps.size()) - 1e-9)));
}

namespace {

// The report of a generated set: its coverage of the part, and what is pickable from above in each resting pose.
// Runs one analysis of the set. The analyses report on a set already made: one that fails on the solid repair
// handed on (a wrapped scan, a hull without volume) is skipped with a warning saying why, and the set is kept.
template <typename Analysis>
void RunAnalysis(const char* name, GraspSet& set, Analysis&& analysis) {
  try {
    analysis();
  } catch (const Error& e) {
    std::string line = std::string(name) + " skipped: " + e.what();
    std::replace(line.begin(), line.end(), '\n', ' ');
    LogWarning(line);
    set.analysis.skipped.push_back(std::move(line));
  }
}

// The resting poses of the part's solid and what is pickable from above in each (GraspSetAnalysis).
void AnalyseRestingPoses(const RatedPart& part, const gripper::Gripper& gripper, GraspSet& set) {
  const std::vector<mesh::RestingPose> poses =
      mesh::ComputeRestingPoses(part.model.solid(), part.model.center_of_mass());
  PickabilityOptions from_above;
  // The pads touch the part wherever they meet it: the gripper may stop short of a thin part's support plane.
  if (set.parameters.contact_model == ContactModel::kPad) from_above.max_lift = gripper.params().tip;
  const std::vector<PosePickability> pickable = PickableFromAbove(set, gripper, poses, from_above);
  std::vector<RestingPoseSummary> summaries;
  for (size_t i = 0; i < poses.size(); ++i) summaries.push_back({poses[i], pickable[i]});
  set.analysis.resting_poses = std::move(summaries);
}

void Analyse(const RatedPart& part, const gripper::Gripper& gripper, GraspSet& set) {
  // A second or two each on a million triangles, reporting nothing themselves.
  ProgressReporter progress("analysing the grasp set", 2);
  set.analysis.skipped.clear();
  RunAnalysis("coverage", set, [&] {
    set.analysis.coverage =
        RunWhileReporting(progress, [&] { return ComputeCoverage(part.model.surface(), set.grasps); });
  });
  progress.Advance();
  set.analysis.resting_poses.clear();
  RunAnalysis("resting poses", set,
              [&] { RunWhileReporting(progress, [&] { AnalyseRestingPoses(part, gripper, set); }); });
}

}  // namespace

GraspSet GenerateGrasps(const mesh::PartModel& model, const mesh::Wireframe& wireframe, const gripper::Gripper& gripper,
                        const GenerateOptions& options) {
  CheckGenerateOptions(options);
  const mesh::TriangleMesh& part_mesh = model.mesh();
  mesh::CheckPartPlausible(part_mesh);
  CheckWireframeNearPart(wireframe, part_mesh, gripper);
  const RatedPart part(model, gripper);
  GraspSet set;
  set.analysis.preparation = model.prepared().actions;
  GraspParameters& p = set.parameters;
  p = ParametersOf(options);
  p.center_of_mass = model.center_of_mass();
  p.rho = model.rho();
  p.r_avg = grasp::MeanSurfaceDistance(model.surface(), wireframe);
  const double angle_step = options.angle_step > 0 ? options.angle_step : options.step / p.r_avg;
  const grasp::SamplingGrid grid(wireframe, options.step, std::min(angle_step, 3.14159265358979323846));
  p.delta_theta = grid.delta_theta();
  p.delta_phi = grid.delta_phi();
  p.n_theta = grid.n_theta();
  p.n_phi = grid.n_phi();
  set.part_hash = model.content_hash();
  set.gripper_hash = ContentHash(gripper);
  set.gripper_name = gripper.name();

  const std::int64_t n = grid.num_samples();
  SampleQualities qualities;
  qualities.feasible.assign(n, 0);
  qualities.q.assign(n, -1.0);
  bool touched = false;
  {
    ProgressReporter progress("generate grasps", n);
    if (options.contact_model == ContactModel::kPlane) {
      // Twins share Ψ_g and so their contacts: one q per pair, feasibility per pose.
      touched = ParallelOverPoses(
          grid.num_canonical(), part, gripper, options, &progress, 2, [&](std::int64_t c, PoseEvaluator& evaluator) {
            const std::int64_t s = grid.CanonicalSample(c);
            const grasp::GridIndex index = grid.Index(s);
            const grasp::GridIndex twin = grid.Twin(index);
            const std::int64_t t = grid.Linear(twin);
            const Eigen::Isometry3d X_PG = grid.Pose(index);
            const bool feasible = evaluator.Feasible(X_PG), twin_feasible = evaluator.Feasible(grid.Pose(twin));
            const double q = feasible || twin_feasible ? evaluator.Quality(X_PG) : -1.0;
            qualities.feasible[s] = feasible;
            qualities.feasible[t] = twin_feasible;
            qualities.q[s] = feasible ? q : -1.0;
            qualities.q[t] = twin_feasible ? q : -1.0;
          });
    } else {
      touched =
          ParallelOverPoses(n, part, gripper, options, &progress, 1, [&](std::int64_t s, PoseEvaluator& evaluator) {
            bool feasible = false;
            qualities.q[s] = evaluator.Evaluate(grid.Pose(grid.Index(s)), &feasible);
            qualities.feasible[s] = feasible;
          });
    }
  }

  const RobustSamples robust = ComputeRobustness(grid, qualities, options.s_min_factor);
  set.funnel.samples = n;
  set.funnel.feasible = std::count(qualities.feasible.begin(), qualities.feasible.end(), 1);
  // Nothing to rank is a user's problem with a reason, not an empty file.
  if (set.funnel.feasible == 0) {
    const Eigen::Vector3d extents = model.solid().bounds().sizes();
    throw InputError(
        "no grasp sample is feasible: the open gripper collides with the part in all " + std::to_string(n) + " poses" +
        (extents.minCoeff() > gripper.opening()
             ? " (the part is " + std::to_string(static_cast<int>(std::lround(1000 * extents.minCoeff()))) +
                   " mm across even along its thinnest axis, wider than the gripper's opening of " +
                   std::to_string(static_cast<int>(std::lround(1000 * gripper.opening()))) + " mm)"
             : std::string("; check that the wire-frame and the part share a frame and unit")));
  }
  if (!touched)
    throw InputError(
        "every cross-section is empty: the grasp planes along the wire-frame never cut the part (is the "
        "wire-frame in the part's frame and unit?)");
  set.funnel.stable = robust.stable;
  set.funnel.robust = static_cast<std::int64_t>(robust.samples.size());
  p.s_min = robust.s_min;
  p.q_max = 0;
  p.r_max = 0;
  for (size_t i = 0; i < robust.samples.size(); ++i) {
    p.q_max = std::max(p.q_max, qualities.q[robust.samples[i]]);
    p.r_max = std::max(p.r_max, robust.r[i]);
  }

  // Rank by Q, ties by grid index (the samples are in grid order already, so a stable sort keeps ties in order).
  std::vector<double> Q(robust.samples.size());
  for (size_t i = 0; i < Q.size(); ++i)
    Q[i] = OverallQuality(qualities.q[robust.samples[i]], robust.r[i], p.q_max, p.r_max, p.gamma);
  std::vector<size_t> order(Q.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return Q[a] > Q[b]; });

  set.grasps.resize(order.size());
  ParallelOverPoses(static_cast<std::int64_t>(order.size()), part, gripper, options, nullptr, 1,
                    [&](std::int64_t rank, PoseEvaluator& evaluator) {
                      const size_t i = order[rank];
                      const std::int64_t s = robust.samples[i];
                      Grasp& g = set.grasps[rank];
                      g.id = static_cast<int>(rank);
                      g.grid = grid.Index(s);
                      g.X_PG = grid.Pose(*g.grid);
                      // A twin's contacts are its canonical sample's (the ones its q came from), fingers swapped.
                      const bool shared = options.contact_model == ContactModel::kPlane && !grid.IsCanonical(*g.grid);
                      const auto& contacts =
                          evaluator.Contacts(shared ? grid.Pose(grid.Twin(*g.grid)) : g.X_PG, /*hull_only=*/false);
                      FillContacts(shared ? Mirrored(contacts) : contacts, g);
                      g.q = qualities.q[s];
                      g.r = robust.r[i];
                      g.Q = Q[i];
                    });
  Analyse(part, gripper, set);
  return set;
}

GraspSet GenerateGrasps(const mesh::TriangleMesh& part, const mesh::Wireframe& wireframe,
                        const gripper::Gripper& gripper, const GenerateOptions& options) {
  CheckGenerateOptions(options);
  mesh::CheckPartPlausible(part);  // before the solid is prepared
  return GenerateGrasps(mesh::PartModel(part), wireframe, gripper, options);
}

GraspSet GenerateGrasps(const mesh::TriangleMesh& part, const gripper::Gripper& gripper,
                        const GenerateOptions& options) {
  CheckGenerateOptions(options);
  mesh::CheckPartPlausible(part);
  return GenerateGrasps(mesh::PartModel(part), gripper, options);
}

GraspSet GenerateGrasps(const mesh::PartModel& part, const gripper::Gripper& gripper, const GenerateOptions& options) {
  CheckGenerateOptions(options);
  mesh::CheckPartPlausible(part.mesh());
  mesh::AutoWireframeOptions wire;
  wire.method = options.wireframe_method;
  wire.step = options.step;
  const mesh::AutoWireframe automatic = mesh::ComputeWireframe(part.mesh(), wire);
  GraspSet set = GenerateGrasps(part, automatic.wireframe, gripper, options);
  set.analysis.wireframe = automatic.Describe();
  return set;
}

namespace {

GenerateOptions OptionsOf(const GraspParameters& p) {
  GenerateOptions options;
  static_cast<GenerationParameters&>(options) = p;
  options.angle_step = p.delta_theta;
  return options;
}

// Contacts, q and the standard deviation of q over the pose-only stencil of every pose (Q is left to the caller).
// The funnel's feasible, stable and robust counts of the set's grasps (its samples are the poses given).
void CountFunnel(GraspSet& set) {
  set.funnel.feasible = set.funnel.stable = set.funnel.robust = 0;
  for (const Grasp& g : set.grasps) {
    set.funnel.feasible += g.feasible;
    set.funnel.stable += g.feasible && g.q > 0;
    set.funnel.robust += g.robust;
  }
}

GraspSet EvaluatePoses(const mesh::PartModel& model, const gripper::Gripper& gripper,
                       const std::vector<GraspPose>& poses, const GraspParameters& p, std::vector<double>& spread) {
  const GenerateOptions options = OptionsOf(p);
  CheckGenerateOptions(options);
  mesh::CheckPartPlausible(model.mesh());
  const RatedPart part(model, gripper);
  GraspSet set;
  set.part_hash = model.content_hash();
  set.gripper_hash = ContentHash(gripper);
  set.gripper_name = gripper.name();
  set.parameters = p;
  set.parameters.center_of_mass = model.center_of_mass();
  set.parameters.rho = model.rho();
  set.funnel.samples = static_cast<std::int64_t>(poses.size());
  set.grasps.resize(poses.size());
  spread.assign(poses.size(), 0.0);
  ParallelOverPoses(static_cast<std::int64_t>(poses.size()), part, gripper, options, nullptr, 1,
                    [&](std::int64_t i, PoseEvaluator& evaluator) {
                      Grasp& g = set.grasps[i];
                      g.id = static_cast<int>(i);
                      g.name = poses[i].name;
                      g.X_PG = poses[i].X_PG;
                      g.q = evaluator.Evaluate(g.X_PG, &g.feasible);
                      FillContacts(evaluator.Contacts(g.X_PG, /*hull_only=*/false), g);
                      double stencil[27];
                      int k = 0;
                      bool robust = g.feasible && g.q > 0;
                      for (int dm = -1; dm <= 1; ++dm)
                        for (int dk = -1; dk <= 1; ++dk)
                          for (int dj = -1; dj <= 1; ++dj) {
                            bool feasible = false;
                            const double q = (dm == 0 && dk == 0 && dj == 0)
                                                 ? g.q
                                                 : evaluator.Evaluate(grasp::StencilPose(g.X_PG, dm, dk, dj, p.step,
                                                                                         p.delta_theta, p.delta_phi),
                                                                      &feasible);
                            if (!(dm == 0 && dk == 0 && dj == 0)) robust = robust && feasible && q > 0;
                            stencil[k++] = std::max(q, 0.0);  // no resistance where a neighbour does not hold
                          }
                      spread[i] = SampleStandardDeviation(stencil, 27);
                      g.robust = robust;
                    });
  CountFunnel(set);
  return set;
}

void AssignQualities(GraspSet& set, const std::vector<double>& spread) {
  const GraspParameters& p = set.parameters;
  for (size_t i = 0; i < set.grasps.size(); ++i) {
    Grasp& g = set.grasps[i];
    g.r = 1.0 / std::max(spread[i], std::max(p.s_min, 1e-12));
    // Q ranks robust grasps only (Eq. 3.2 normalises over the robust set): a stable grasp with an unstable or
    // infeasible neighbour is flagged (robust = false) and has Q = −1, like an unstable one.
    g.Q = g.robust && p.q_max > 0 ? OverallQuality(g.q, g.r, p.q_max, p.r_max, p.gamma) : -1.0;
  }
}

}  // namespace

GraspSet EvaluateGrasps(const mesh::TriangleMesh& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GraspSet& reference) {
  mesh::CheckPartPlausible(part);  // before the solid is prepared
  return EvaluateGrasps(mesh::PartModel(part), gripper, poses, reference);
}

GraspSet EvaluateGrasps(const mesh::TriangleMesh& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GenerateOptions& options) {
  mesh::CheckPartPlausible(part);
  return EvaluateGrasps(mesh::PartModel(part), gripper, poses, options);
}

GraspSet EvaluateGrasps(const mesh::PartModel& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GraspSet& reference) {
  const std::string part_hash = part.content_hash(), gripper_hash = ContentHash(gripper);
  if (reference.part_hash != part_hash)
    throw InputError("the reference grasp set is for another part (hash " + reference.part_hash + ", this part " +
                     part_hash + ")");
  if (reference.gripper_hash != gripper_hash)
    throw InputError("the reference grasp set is for another gripper (hash " + reference.gripper_hash +
                     ", this gripper " + gripper_hash + ")");
  std::vector<double> spread;
  GraspSet set = EvaluatePoses(part, gripper, poses, reference.parameters, spread);
  set.part_name = reference.part_name;
  AssignQualities(set, spread);
  // A pose that is a reference grasp's up to rounding is that grasp (the header says why): its pose, contacts and
  // ratings are the generator's, whose r comes from the grid's own neighbours.
  for (size_t i = 0; i < poses.size(); ++i) {
    for (const Grasp& g : reference.grasps) {
      if ((g.X_PG.matrix() - poses[i].X_PG.matrix()).cwiseAbs().maxCoeff() > kSameGraspTolerance) continue;
      Grasp same = g;
      same.id = set.grasps[i].id;
      same.name = set.grasps[i].name;
      set.grasps[i] = std::move(same);
      break;
    }
  }
  CountFunnel(set);
  return set;
}

GraspSet EvaluateGrasps(const mesh::PartModel& part, const gripper::Gripper& gripper,
                        const std::vector<GraspPose>& poses, const GenerateOptions& options) {
  CheckGenerateOptions(options);
  GraspParameters p = ParametersOf(options);
  if (options.angle_step > 0) {
    p.delta_theta = p.delta_phi = options.angle_step;
  } else {
    // Automatic, as generation would choose it: Δd / r_avg along the wire-frame made from the part's shape.
    mesh::AutoWireframeOptions wire;
    wire.method = options.wireframe_method;
    wire.step = options.step;
    const mesh::Wireframe wireframe = mesh::ComputeWireframe(part.mesh(), wire).wireframe;
    p.r_avg = grasp::MeanSurfaceDistance(part.surface(), wireframe);
    const grasp::SamplingGrid grid(wireframe, options.step, std::min(options.step / p.r_avg, 3.14159265358979323846));
    p.delta_theta = grid.delta_theta();
    p.delta_phi = grid.delta_phi();
  }
  std::vector<double> spread;
  GraspSet set = EvaluatePoses(part, gripper, poses, p, spread);
  // Normalise over the set itself: s_min from its stable grasps' median q, q_max and r_max over them.
  std::vector<double> stable;
  for (const Grasp& g : set.grasps)
    if (g.feasible && g.q > 0) stable.push_back(g.q);
  GraspParameters& n = set.parameters;
  if (!stable.empty()) {
    n.s_min = n.s_min_factor * Median(stable);
    for (size_t i = 0; i < set.grasps.size(); ++i) {
      const Grasp& g = set.grasps[i];
      if (!(g.feasible && g.q > 0)) continue;
      n.q_max = std::max(n.q_max, g.q);
      n.r_max = std::max(n.r_max, 1.0 / std::max(spread[i], std::max(n.s_min, 1e-12)));
    }
  }
  AssignQualities(set, spread);
  return set;
}

}  // namespace bestpick::quality
