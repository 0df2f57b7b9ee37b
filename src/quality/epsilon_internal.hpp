#pragma once
// Private pieces of the epsilon quality (docs/design-decisions.md, "The epsilon quality's fast path"): the shared
// tolerances and tests, the qhull reference and the expanding polytope. Both implementations see the same wrench
// set, the same rank test and the same tolerances.

#include <array>
#include <cstdio>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "bestpick/quality/epsilon.hpp"

namespace bestpick::quality::internal {

using Wrench = Eigen::Matrix<double, 6, 1>;
using WrenchesRef = Eigen::Ref<const WrenchMatrix>;

/// The origin counts as strictly inside only beyond kBoundaryTolerance × scale of every facet (scale = the largest
/// wrench norm); the rank test uses the same bound, so a thin set is -1 for the same reason as a boundary case.
inline constexpr double kBoundaryTolerance = 1e-9;
/// The expanding polytope stops when the support point lies within kSupportTolerance × scale of the nearest facet;
/// q is then exact to that absolute bound (it is also the visibility tolerance of the incremental hull).
inline constexpr double kSupportTolerance = 1e-12;

/// Wrenches closer than kDuplicateTolerance × scale (in every coordinate) count as one: both paths drop the copies
/// (a near-duplicate makes qhull fail with a wide-facet error); q moves by at most that bound.
inline constexpr double kDuplicateTolerance = 1e-10;

/// Copies into `out` the columns of `w` without near-duplicates (the first of each cluster in the order of the
/// first coordinate, then by index; kept in index order). Returns false, leaving `out` alone, when there are none.
/// `order` is scratch.
bool RemoveDuplicates(const WrenchesRef& w, double radius, std::vector<int>* order, WrenchMatrix* out);

/// The largest column norm of `w` (0 for an empty set).
double WrenchScale(const WrenchesRef& w);

/// True when the affine rank of the columns of `w` is 6: the smallest singular value of the centred set exceeds
/// `tolerance`. (The hull lies in a slab of half-width σ_min, so q <= σ_min: a thin set cannot be force-closed.)
/// `qr` is scratch.
bool HasFullAffineRank(const WrenchesRef& w, double tolerance,
                       Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>>* qr,
                       Eigen::Matrix<double, Eigen::Dynamic, 6>* centred);

/// The reference: a full 6-D hull with reentrant qhull (option Qt), silent (errors go to /dev/null), one context
/// per instance. Call only with a set that passed HasFullAffineRank().
class QhullEpsilon {
 public:
  QhullEpsilon();
  ~QhullEpsilon();
  QhullEpsilon(const QhullEpsilon&) = delete;
  QhullEpsilon& operator=(const QhullEpsilon&) = delete;
  /// min over facets of −offset if every one exceeds `tolerance`, else -1; -1 too on a qhull precision error.
  /// \throws Error on any other qhull failure
  double Evaluate(const WrenchesRef& w, double tolerance);

 private:
  struct Context;
  Context* context_;
  std::vector<double> points_;
};

/// Outcome of ExpandingPolytope::Run().
enum class PolytopeOutcome { kClosed, kNotClosed, kInconsistent };

/// The exact expanding polytope (docs/design-decisions.md, "The epsilon quality's fast path"): an incremental hull
/// P_k ⊂ GWS refined only at its facet nearest the origin until that facet supports every wrench.
class ExpandingPolytope {
 public:
  /// Runs on `w` (full affine rank). On kClosed, *q is the distance of the supporting nearest facet. On
  /// kInconsistent (a numerical inconsistency of the incremental hull) the caller must use the reference.
  PolytopeOutcome Run(const WrenchesRef& w, double scale, double* q);
  /// Wrenches added to the polytope by the last Run() (its initial simplex included).
  int num_points() const { return num_points_; }

 private:
  struct Facet {
    std::array<int, 6> vertex;    // wrench indices
    std::array<int, 6> neighbor;  // neighbor[k]: the facet across the ridge opposite vertex[k]
    Wrench normal;                // outward unit normal
    double offset = 0;            // normal · x = offset on the facet (the signed distance of the origin's plane)
    std::array<int, 6> cone;      // while visible: the new facet over the horizon ridge opposite vertex[k], or -1
    int mark = 0;
    bool alive = true;
  };

  bool InitialSimplex(const WrenchesRef& w, double scale, std::array<int, 7>* simplex);
  bool SetPlane(const WrenchesRef& w, Facet* f) const;
  bool PencilPlane(const WrenchesRef& w, const Facet& seen, const Facet& hidden, const Wrench& p, Facet* f) const;
  bool AddPoint(const WrenchesRef& w, int point, int start);

  std::vector<Facet> facets_;
  std::vector<std::pair<double, int>> heap_;  // (offset, facet), a min-heap with lazy deletion
  std::vector<char> in_hull_;
  std::vector<int> stack_, visible_, created_;
  std::vector<std::pair<int, int>> cone_origin_;  // new facet -> (visible facet, slot) it was built over
  WrenchMatrix residual_;
  Wrench interior_;
  double degenerate_ = 0;  // a facet of smaller height is numerically unusable
  double visibility_ = 0;
  double residual_tolerance_ = 0;
  int stamp_ = 0;
  int num_points_ = 0;
};

/// A separating direction test before any hull: a few Frank–Wolfe steps towards the point of conv(w) nearest the
/// origin; true when some unit u with max_j u·w_j <= tolerance was found (then the origin is not strictly inside).
bool FindSeparatingDirection(const WrenchesRef& w, double tolerance, int max_steps);

}  // namespace bestpick::quality::internal
