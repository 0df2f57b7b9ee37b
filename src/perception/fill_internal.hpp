#pragma once
// Private to the hole fill: the fast solver of the Iterative Averaging fixed point (fill_multigrid.cpp).

#include <vector>

#include "bestpick/perception/image.hpp"

namespace bestpick::perception::internal {

using ImageD = Image<double>;

struct HarmonicSolve {
  int iterations = 0;
  double max_diff = 0;     ///< max |avg4 − D| over the unknowns of the returned map
  double error_bound = 0;  ///< max ρ² · |avg4 − D| over the unknowns of the returned map
  bool converged = false;
};

/// The holes: 4-connected components of the unknowns, independent Dirichlet problems.
struct Holes {
  std::vector<int> label;  ///< rows × cols, row-major: the pixel's hole, or −1 off the unknowns
  /// per hole: ρ² = 2 h², h the half-extent of its bounding box and rim across the box's narrower side
  std::vector<double> rho2;
};

/// A solve with fewer unknowns runs on one thread. Its passes take 50–300 µs each, ~25 of them per iteration: on
/// the 2-core machine a second thread gained little even before the vectors were compact, and with other work
/// beside it (OpenMP's spinning waits on a busy core) a 640 × 480 solve took 3–30× longer on 2 threads than on 1.
constexpr int kParallelUnknowns = 500000;

/// Solves 4 D(p) = Σ D(4 neighbours of p) at every pixel with unknown(p) != 0, the other pixels of `map` being the
/// Dirichlet data; `map` holds the start values at the unknowns on entry and the solution on return. Stops when
/// max ρ²(p) · |avg4 − D|(p) ≤ bound_target or after max_iterations (ρ² of p's hole: the maximum-principle factor).
/// `parallel`: the loops may fork (large solves). Precondition: no unknown on the border.
HarmonicSolve SolveHarmonic(ImageD& map, const Mask& unknown, const Holes& holes, double bound_target,
                            int max_iterations, bool parallel);

}  // namespace bestpick::perception::internal
