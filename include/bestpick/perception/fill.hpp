#pragma once
/// \file
/// The hole fill of disparity maps: the paper's Iterative Averaging (Figure 3.8; docs/sensors.md, "The pile model",
/// step 4) and a fast solver of its fixed point.
///
/// Every border pixel is set to `b_init` and fixed, valid interior pixels are fixed, and the invalid interior
/// pixels relax towards the mean of their four neighbours. The fixed point is the discrete harmonic interpolation
/// of the holes: 4 D(m, n) = D(m−1, n) + D(m+1, n) + D(m, n−1) + D(m, n+1) at every invalid interior pixel, with
/// the valid pixels and the `b_init` border as Dirichlet data.

#include "bestpick/perception/image.hpp"

namespace bestpick::perception {

/// How FillInvalid() computes the fill.
enum class FillMethod {
  /// The fixed point itself: conjugate gradients preconditioned by a geometric multigrid V-cycle on the holes,
  /// started from the same fill on a 4× coarser map and stopped by a max-principle bound on the error (see
  /// FillOptions::tolerance).
  kFast,
  /// The paper's damped Jacobi sweep D' = D + Δx·(avg4 − D), stopped when max |avg4 − D| ≤ THRES_stop. On large
  /// holes it stops far from the fixed point (the reference, and what the paper computed).
  kPaper,
};

/// Options of FillInvalid().
struct FillOptions {
  FillMethod method = FillMethod::kFast;
  double dx = 0.5;           ///< kPaper: the step Δx, in (0, 1)
  double thres_stop = 1e-3;  ///< kPaper: THRES_stop [disparity units], > 0
  int max_sweeps = 1000000;  ///< kPaper: a safety cap on the sweeps, > 0
  /// kFast: the bound on max |D − D*| (D* the fixed point) as a fraction of the range of the Dirichlet data
  /// (max − min of the valid pixels and `b_init`), > 0. The bound is guaranteed by the discrete maximum principle
  /// (FillResult::error_bound); the fill's accuracy target is 1e-3, the default keeps a margin of 2.
  double tolerance = 5e-4;
  int max_iterations = 1000;  ///< kFast: a safety cap on the conjugate-gradient iterations, > 0
};

/// What FillInvalid() returns.
struct FillResult {
  ImageF filled;       ///< the map: border = b_init, valid interior pixels unchanged, holes filled
  int iterations = 0;  ///< kPaper: sweeps; kFast: conjugate-gradient iterations
  /// max |avg4 − D| over the invalid interior pixels: kPaper, the DIFF_max of the last sweep (the paper's stop
  /// test); kFast, that of the returned map. 0 when there is no hole.
  double max_diff = 0;
  /// An upper bound on max |D − D*| of the returned map [disparity units]: the largest, over the holes (4-connected
  /// components of the invalid interior pixels, independent problems), of ρ² · max |avg4 − D| in the hole, by the
  /// discrete maximum principle, ρ² = 2 h², h the half-extent of the hole's bounding box with its rim across the
  /// box's narrower side. Pessimistic (ρ² is ~10⁵ on a hole spanning 640 × 480) but valid whatever the holes.
  /// It is that of the double-precision map before the conversion to float, whose rounding (~1e-7 relative) comes
  /// on top.
  double error_bound = 0;
  bool converged = false;  ///< the stop test passed before the cap (max_sweeps or max_iterations)
};

/// Fills the invalid pixels of a disparity map by Iterative Averaging (docs/sensors.md, "The pile model", step 4).
/// \param disparity an h × w map [pixels of disparity]; invalid pixels may hold anything (NaN too)
/// \param invalid   h × w, nonzero = invalid (e.g. InvalidDisparity())
/// \param b_init    the border value and the holes' start value; a large disparity (near the camera) gives the
///                  paper's conservative estimate of the clear space
/// \return the filled map and how the method stopped; deterministic for any thread count (kFast forks only from
///         500,000 unknowns: below, a second thread gains little and costs a lot on a busy machine)
/// \throws InputError on an empty map, a mask of another size, a non-finite b_init, a non-finite valid pixel,
///         dx ∉ (0, 1), thres_stop ≤ 0, tolerance ≤ 0, max_sweeps or max_iterations ≤ 0
FillResult FillInvalid(const ImageF& disparity, const Mask& invalid, double b_init, const FillOptions& options = {});

}  // namespace bestpick::perception
