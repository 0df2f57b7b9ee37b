#pragma once
/// \file
/// The Ferrari–Canny L1 epsilon quality q of a grasp (docs/concepts.md, "The offline stage: the grasp set";
/// GraspIt! convention), with two implementations behind one function: an exact expanding polytope (the
/// production path) and the full qhull hull (the reference).

#include <memory>

#include <Eigen/Core>

namespace bestpick::quality {

/// N × 3 row-major contact data (points or normals), part frame.
using ContactMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// A read-only view of N × 3 contact data (no copy for a row-major float64 array).
using ContactMatrixRef = Eigen::Ref<const ContactMatrix>;
/// 6 × M wrenches, one per column: [force; torque / ρ].
using WrenchMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// How EpsilonQuality() computes q; both give the same value (relative difference ≤ 1e-9).
enum class EpsilonMethod {
  kFast,   ///< rank test, separating-direction test, then an exact expanding polytope (production path)
  kQhull,  ///< rank test, then the full 6-D hull with qhull (reference)
};

/// Options of EpsilonQuality().
struct EpsilonOptions {
  int cone_edges = 8;                           ///< edges m of the linearised friction cone, >= 3
  double mu = 0.5;                              ///< Coulomb friction coefficient, finite, >= 0
  EpsilonMethod method = EpsilonMethod::kFast;  ///< the implementation
};

/// Counts of how an EpsilonEvaluator settled its calls (diagnostics and the benchmark).
struct EpsilonStats {
  long evaluations = 0;      ///< calls of Evaluate() / EvaluateWrenches()
  long too_few = 0;          ///< q = -1 for fewer than 2 contacts (or fewer than 7 wrenches)
  long rank_deficient = 0;   ///< q = -1 from the rank test (affine rank of the wrenches < 6 within tolerance)
  long separated = 0;        ///< q = -1 from a separating direction found before any hull (fast path only)
  long deduplicated = 0;     ///< calls whose wrenches had near-duplicates (within 1e-10 × scale), merged first
  long polytopes = 0;        ///< expanding-polytope runs (fast path)
  long polytope_points = 0;  ///< wrenches those runs added to their polytopes, in total
  long qhull_hulls = 0;      ///< full qhull hulls (reference path, or the fast path's fallback)
  long fallbacks = 0;        ///< fast-path runs that met a numerical inconsistency and fell back to qhull
};

/// The 6 × (N·m) wrench matrix (docs/concepts.md, "The offline stage: the grasp set"): column i·m + j is
/// w_ij = [f_ij ; (c_i − com) × f_ij / ρ], with f_ij = n_i + μ (cos α_j t1 + sin α_j t2),
/// n_i = −normals.row(i) / |normals.row(i)|, α_j = 2πj/m, t1 = unit(n_i × k) (k = x when |n_i,x| < 0.9, else y),
/// t2 = n_i × t1.
/// \param points  contact points c_i, N × 3, part frame [m]
/// \param normals outward surface normals at the contacts, N × 3, non-zero (normalised here)
/// \param center  centre of mass com, part frame [m]
/// \param rho     torque radius ρ [m], finite, > 0
/// \param options cone_edges and mu (method is ignored)
/// \throws InputError on a shape mismatch, a non-finite value, a zero normal, ρ <= 0, μ < 0 or cone_edges < 3
WrenchMatrix ContactWrenches(const ContactMatrixRef& points, const ContactMatrixRef& normals,
                             const Eigen::Vector3d& center, double rho, const EpsilonOptions& options = {});

/// A reusable evaluator of q holding per-thread scratch (a qhull context, buffers, the polytope) so that hot loops
/// allocate nothing after warm-up. Not thread-safe: use one per thread. Results never depend on the history.
class EpsilonEvaluator {
 public:
  EpsilonEvaluator();
  ~EpsilonEvaluator();
  EpsilonEvaluator(EpsilonEvaluator&&) noexcept;
  EpsilonEvaluator& operator=(EpsilonEvaluator&&) noexcept;
  EpsilonEvaluator(const EpsilonEvaluator&) = delete;
  EpsilonEvaluator& operator=(const EpsilonEvaluator&) = delete;

  /// q of the contacts (see EpsilonQuality()).
  /// \throws InputError as ContactWrenches(); Error on an internal (qhull) failure
  double Evaluate(const ContactMatrixRef& points, const ContactMatrixRef& normals, const Eigen::Vector3d& center,
                  double rho, const EpsilonOptions& options = {});

  /// q of a given wrench set (6 × M): the distance from the origin to the nearest facet of its convex hull when the
  /// origin is strictly inside it (beyond a tolerance of 1e-9 × the largest wrench norm), else -1.
  /// \throws InputError on a non-finite wrench; Error on an internal (qhull) failure
  double EvaluateWrenches(const Eigen::Ref<const WrenchMatrix>& wrenches, EpsilonMethod method = EpsilonMethod::kFast);

  /// How the calls so far were settled.
  const EpsilonStats& stats() const;
  /// Sets all counts of stats() to zero.
  void ResetStats();

 private:
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
};

/// Ferrari–Canny L1 epsilon quality q (docs/concepts.md, "The offline stage: the grasp set"): the distance from
/// the origin to the nearest facet of the convex hull of ContactWrenches() when the origin is strictly inside it;
/// -1 when the grasp is not force-closed (also for fewer than 2 contacts, a wrench set of affine rank < 6, or the
/// origin within 1e-9 × the largest wrench norm of the boundary). Allocates a fresh evaluator: in a hot loop keep
/// one EpsilonEvaluator per thread instead.
/// \param points  contact points, N × 3, part frame [m]
/// \param normals OUTWARD surface normals at the contacts, N × 3, non-zero (normalised here)
/// \param center  centre of mass, part frame [m]
/// \param rho     torque radius [m], finite, > 0 (the largest distance from com to a mesh vertex; docs/concepts.md,
///                "Symbols")
/// \return q > 0, or -1
/// \throws InputError on a shape mismatch, a non-finite value, a zero normal, ρ <= 0, μ < 0 or cone_edges < 3
double EpsilonQuality(const ContactMatrixRef& points, const ContactMatrixRef& normals, const Eigen::Vector3d& center,
                      double rho, const EpsilonOptions& options = {});

}  // namespace bestpick::quality
