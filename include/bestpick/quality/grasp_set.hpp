#pragma once
/// \file
/// A set of evaluated grasps on one part with one gripper: the ranked robust set {G_FULL} of the generator, or a
/// given set evaluated alike (the nominal grasps {N}).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/grasp/sampling_grid.hpp"
#include "bestpick/quality/epsilon.hpp"
#include "bestpick/quality/generate_options.hpp"
#include "bestpick/quality/grasp_set_analysis.hpp"

namespace bestpick::quality {

/// One grasp: the gripper pose in the part frame, its contacts and its qualities.
struct Grasp {
  int id = 0;                                              ///< its place in the file (0 = best for a generated set)
  std::string name;                                        ///< empty for a generated grasp; a label for a given one
  std::optional<grasp::GridIndex> grid;                    ///< where it lies on the sampling grid (generated grasps)
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();  ///< pHg
  ContactMatrix points;                                    ///< contact points, part frame [m]
  ContactMatrix normals;                                   ///< their outward unit surface normals
  bool feasible = true;                                    ///< the open gripper clears the part
  double q = -1;                                           ///< Ferrari–Canny epsilon quality, −1 when not force-closed
  double r = 0;                                            ///< robustness 1 / max(s, s_min)
  double Q = -1;                                           ///< overall quality q̂^γ · r̂, −1 when not robust
  /// Feasible, stable and all 26 stencil neighbours feasible and stable: every generated grasp; a given grasp
  /// (EvaluateGrasps) that is not has Q = −1 but keeps its q and r (r over the stencil, failing neighbours q = 0).
  bool robust = true;
};

/// Everything that decided the grasps: inputs, derived grid steps, normalisation.
struct GraspParameters : GenerationParameters {
  double r_avg = 0;                       ///< mean surface distance to the wire-frame [m]
  double delta_theta = 0, delta_phi = 0;  ///< grid steps [rad]
  int n_theta = 0, n_phi = 0;
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< part frame [m]
  double rho = 0;                                            ///< torque radius [m]
  double s_min = 0;                                          ///< the floor of the standard deviation used
  double q_max = 0, r_max = 0;                               ///< normalisation of Q (over the robust set)
};

/// The grasp funnel of Table 4.2: how many samples survive each test.
struct Funnel {
  std::int64_t samples = 0;
  std::int64_t feasible = 0;
  std::int64_t stable = 0;  ///< stable and feasible
  std::int64_t robust = 0;
};

/// A ranked set of grasps (best first) with its provenance.
struct GraspSet {
  std::string part_hash;     ///< ContentHash() of the part mesh
  std::string gripper_hash;  ///< ContentHash() of the gripper
  std::string part_name, gripper_name;
  std::string part_path;        ///< where the part was loaded from (as given; may be empty), for tools that redraw it
  std::string part_unit = "m";  ///< the unit it was loaded with
  GraspParameters parameters;
  Funnel funnel;
  GraspSetAnalysis analysis;  ///< repairs, wire-frame, coverage, resting poses (generated sets)
  std::vector<Grasp> grasps;

  /// The first eta grasps (all of them when eta >= size). \throws InputError for eta < 0
  GraspSet Top(int eta) const;
  /// The first ⌈f · size⌉ grasps, f in [0, 1]. \throws InputError otherwise
  GraspSet TopFraction(double fraction) const;
};

}  // namespace bestpick::quality
