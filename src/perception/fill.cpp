#include "bestpick/perception/fill.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "bestpick/core/error.hpp"
#include "perception/fill_internal.hpp"

namespace bestpick::perception {
namespace {

using internal::ImageD;

std::string Num(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", x);
  return text;
}

void Validate(const ImageF& disparity, const Mask& invalid, double b_init, const FillOptions& options) {
  BESTPICK_CHECK_ARG(disparity.size() > 0, "disparity: expected a non-empty map, got " +
                                               std::to_string(disparity.cols()) + " x " +
                                               std::to_string(disparity.rows()));
  BESTPICK_CHECK_ARG(invalid.rows() == disparity.rows() && invalid.cols() == disparity.cols(),
                     "invalid: expected a mask of the disparity's size " + std::to_string(disparity.cols()) + " x " +
                         std::to_string(disparity.rows()) + ", got " + std::to_string(invalid.cols()) + " x " +
                         std::to_string(invalid.rows()));
  BESTPICK_CHECK_ARG(std::isfinite(b_init), "b_init: expected a finite disparity, got " + Num(b_init));
  BESTPICK_CHECK_ARG(options.dx > 0 && options.dx < 1, "dx: expected 0 < dx < 1, got " + Num(options.dx));
  BESTPICK_CHECK_ARG(options.thres_stop > 0, "thres_stop: expected > 0, got " + Num(options.thres_stop));
  BESTPICK_CHECK_ARG(options.tolerance > 0, "tolerance: expected > 0, got " + Num(options.tolerance));
  BESTPICK_CHECK_ARG(options.max_sweeps > 0, "max_sweeps: expected > 0, got " + std::to_string(options.max_sweeps));
  BESTPICK_CHECK_ARG(options.max_iterations > 0,
                     "max_iterations: expected > 0, got " + std::to_string(options.max_iterations));
  // One branch-free pass (a float is finite unless its exponent bits are all set), then the first offending pixel
  // if there is one.
  const Eigen::Index size = disparity.size();
  const float* d = disparity.data();
  const std::uint8_t* m = invalid.data();
  std::uint32_t bad = 0;
  for (Eigen::Index i = 0; i < size; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, d + i, sizeof(bits));
    bad |= static_cast<std::uint32_t>((bits & 0x7f800000u) == 0x7f800000u) & static_cast<std::uint32_t>(m[i] == 0);
  }
  const bool ok = bad == 0;
  if (ok) return;
  for (Eigen::Index r = 0; r < disparity.rows(); ++r) {
    for (Eigen::Index c = 0; c < disparity.cols(); ++c) {
      BESTPICK_CHECK_ARG(invalid(r, c) != 0 || std::isfinite(disparity(r, c)),
                         "disparity: expected finite values at the valid pixels, got " + Num(disparity(r, c)) +
                             " at row " + std::to_string(r) + ", column " + std::to_string(c) + " (mark it invalid)");
    }
  }
}

// max ρ² · |avg4 − D| over the unknowns (ρ² of each one's hole): the maximum-principle bound on the distance from
// the fixed point.
double MaxWeightedDiff(const ImageD& map, const internal::Holes& holes) {
  const int rows = static_cast<int>(map.rows()), cols = static_cast<int>(map.cols());
  double bound = 0;
#pragma omp parallel for reduction(max : bound) schedule(static)
  for (int r = 1; r < rows - 1; ++r) {
    for (int c = 1; c < cols - 1; ++c) {
      const int hole = holes.label[static_cast<size_t>(r) * cols + c];
      if (hole < 0) continue;
      const double avg = 0.25 * (map(r - 1, c) + map(r + 1, c) + map(r, c - 1) + map(r, c + 1));
      bound = std::max(bound, holes.rho2[hole] * std::abs(avg - map(r, c)));
    }
  }
  return bound;
}

// The holes (4-connected components of the unknowns) and the ρ² of each, the factor of the maximum-principle bound:
// 2 h², h the half-extent of the hole's bounding box with its one-pixel rim across its narrower side.
internal::Holes FindHoles(const Mask& unknown) {
  const int rows = static_cast<int>(unknown.rows()), cols = static_cast<int>(unknown.cols());
  // The runs of unknowns of every row, and a union-find over them: a run joins the runs of the row above that
  // overlap it (4-connectivity).
  struct Run {
    int r, c0, c1;  // row, columns [c0, c1)
  };
  std::vector<Run> runs;
  std::vector<int> row_start(rows + 1, 0);
  for (int r = 0; r < rows; ++r) {
    row_start[r] = static_cast<int>(runs.size());
    const std::uint8_t* on = &unknown(r, 0);
    for (int c = 0; c < cols;) {
      if (!on[c]) {
        ++c;
        continue;
      }
      const int c0 = c;
      while (c < cols && on[c]) ++c;
      runs.push_back({r, c0, c});
    }
  }
  row_start[rows] = static_cast<int>(runs.size());
  std::vector<int> parent(runs.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (int r = 1; r < rows; ++r) {
    int above = row_start[r - 1];
    for (int k = row_start[r]; k < row_start[r + 1]; ++k) {
      while (above < row_start[r] && runs[above].c1 <= runs[k].c0) ++above;
      for (int a = above; a < row_start[r] && runs[a].c0 < runs[k].c1; ++a) {
        const int x = find(a), y = find(k);
        if (x != y) parent[std::max(x, y)] = std::min(x, y);
      }
    }
  }
  // Hole ids in the row-major order of their first pixel, their bounding boxes and labels.
  internal::Holes holes;
  holes.label.assign(static_cast<size_t>(rows) * cols, -1);
  std::vector<int> id(runs.size(), -1);
  std::vector<std::array<int, 4>> box;  // r0, r1, c0, c1
  for (size_t k = 0; k < runs.size(); ++k) {
    const Run& run = runs[k];
    int& hole = id[find(static_cast<int>(k))];
    if (hole < 0) {
      hole = static_cast<int>(box.size());
      box.push_back({run.r, run.r, run.c0, run.c1 - 1});
    }
    std::array<int, 4>& b = box[hole];
    b = {std::min(b[0], run.r), std::max(b[1], run.r), std::min(b[2], run.c0), std::max(b[3], run.c1 - 1)};
    std::fill_n(&holes.label[static_cast<size_t>(run.r) * cols + run.c0], run.c1 - run.c0, hole);
  }
  holes.rho2.resize(box.size());
  for (size_t h = 0; h < box.size(); ++h) {
    const std::array<int, 4>& b = box[h];
    holes.rho2[h] = 2 * std::pow(std::min(0.5 * (b[1] - b[0]), 0.5 * (b[3] - b[2])) + 1, 2);
  }
  return holes;
}

// The literal sweep of Figure 3.8 with its intent (docs/sensors.md, "The pile model", step 4): the mask is kept,
// DIFF_max is reset every sweep and compares |diff|. Jacobi with two buffers: every update reads the previous sweep
// only, so the result does not depend on the threads. Like the paper, the sweep that passes the test still applies
// its update.
FillResult PaperSweep(ImageD& map, const Mask& unknown, const FillOptions& options) {
  const int rows = static_cast<int>(map.rows()), cols = static_cast<int>(map.cols());
  const double dx = options.dx;
  ImageD next = map;  // the fixed pixels are equal in both buffers and never written
  FillResult result;
  double diff_max = 0;
  const bool parallel = static_cast<long>(rows) * cols > 20000;  // below, the fork costs more than a sweep
  do {
    diff_max = 0;
#pragma omp parallel for reduction(max : diff_max) schedule(static) if (parallel)
    for (int r = 1; r < rows - 1; ++r) {
      const double* up = &map(r - 1, 0);
      const double* row = &map(r, 0);
      const double* down = &map(r + 1, 0);
      double* out = &next(r, 0);
      const std::uint8_t* hole = &unknown(r, 0);
      for (int c = 1; c < cols - 1; ++c) {
        if (!hole[c]) continue;
        const double diff = 0.25 * (up[c] + down[c] + row[c - 1] + row[c + 1]) - row[c];
        diff_max = std::max(diff_max, std::abs(diff));
        out[c] = row[c] + dx * diff;
      }
    }
    map.swap(next);  // O(1): the buffers trade their storage
    ++result.iterations;
  } while (diff_max > options.thres_stop && result.iterations < options.max_sweeps);
  result.max_diff = diff_max;
  result.converged = diff_max <= options.thres_stop;
  return result;
}

// A start for the fast solver nearer its fixed point than B_init: the same fill on a kCoarse-times coarser map (the
// mean of each block's valid pixels; a block without one is a hole), sampled bilinearly at the holes. Only the
// start changes, not the stop test, so the result keeps its guarantee; CG needs fewer iterations from it.
constexpr int kCoarse = 4;

void CoarseStart(const ImageF& disparity, const Mask& invalid, double b_init, const FillOptions& options,
                 const Mask& unknown, bool parallel, ImageD& map) {
  const int rows = static_cast<int>(disparity.rows()), cols = static_cast<int>(disparity.cols());
  const int R = rows / kCoarse, C = cols / kCoarse;
  if (R < 16 || C < 16) return;
  ImageF coarse(R, C);
  Mask coarse_invalid(R, C);
  std::vector<double> sum(C);
  std::vector<int> count(C);
  for (int r = 0; r < R; ++r) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(count.begin(), count.end(), 0);
    for (int y = r * kCoarse; y < (r + 1) * kCoarse; ++y) {
      const float* in = &disparity(y, 0);
      const std::uint8_t* bad = &invalid(y, 0);
      for (int c = 0; c < C; ++c) {
        for (int x = c * kCoarse; x < (c + 1) * kCoarse; ++x) {
          sum[c] += bad[x] ? 0.0 : in[x];
          count[c] += bad[x] == 0;
        }
      }
    }
    for (int c = 0; c < C; ++c) {
      coarse(r, c) = count[c] ? static_cast<float>(sum[c] / count[c]) : 0.0f;
      coarse_invalid(r, c) = count[c] == 0;
    }
  }
  FillOptions loose = options;
  loose.tolerance = std::max(options.tolerance, 1e-2);  // a start needs no more
  const ImageF filled = FillInvalid(coarse, coarse_invalid, b_init, loose).filled;
  // The columns' samples, once.
  std::vector<int> x0(cols);
  std::vector<double> fx(cols);
  for (int c = 0; c < cols; ++c) {
    const double x = std::clamp((c + 0.5) / kCoarse - 0.5, 0.0, C - 1.0);
    x0[c] = std::min(static_cast<int>(x), C - 2);
    fx[c] = x - x0[c];
  }
#pragma omp parallel for schedule(static) if (parallel)
  for (int r = 1; r < rows - 1; ++r) {
    const double y = std::clamp((r + 0.5) / kCoarse - 0.5, 0.0, R - 1.0);
    const int y0 = std::min(static_cast<int>(y), R - 2);
    const double fy = y - y0;
    const float* top = &filled(y0, 0);
    const float* bottom = &filled(y0 + 1, 0);
    const std::uint8_t* hole = &unknown(r, 0);
    double* out = &map(r, 0);
    for (int c = 1; c < cols - 1; ++c) {
      if (!hole[c]) continue;
      const int x = x0[c];
      const double f = fx[c];
      out[c] = (1 - fy) * ((1 - f) * top[x] + f * top[x + 1]) + fy * ((1 - f) * bottom[x] + f * bottom[x + 1]);
    }
  }
}

}  // namespace

FillResult FillInvalid(const ImageF& disparity, const Mask& invalid, double b_init, const FillOptions& options) {
  Validate(disparity, invalid, b_init, options);
  const int rows = static_cast<int>(disparity.rows()), cols = static_cast<int>(disparity.cols());

  // The start map of Figure 3.8: border and holes at B_init; the unknowns are the invalid interior pixels.
  ImageD map(rows, cols);
  Mask unknown(rows, cols);
  double lo = b_init, hi = b_init;  // the range of the Dirichlet data
  long unknowns = 0;
  for (int r = 0; r < rows; ++r) {
    const float* in = &disparity(r, 0);
    const std::uint8_t* bad = &invalid(r, 0);
    double* out = &map(r, 0);
    std::uint8_t* hole = &unknown(r, 0);
    if (r == 0 || r == rows - 1) {
      std::fill(out, out + cols, b_init);
      std::fill(hole, hole + cols, std::uint8_t{0});
      continue;
    }
    out[0] = out[cols - 1] = b_init;
    hole[0] = hole[cols - 1] = 0;
    for (int c = 1; c < cols - 1; ++c) {
      hole[c] = bad[c] != 0;
      out[c] = bad[c] ? b_init : static_cast<double>(in[c]);
      unknowns += bad[c] != 0;
      lo = std::min(lo, out[c]), hi = std::max(hi, out[c]);  // b_init at the holes: in [lo, hi] already
    }
  }
  // Maximum principle: with φ(p) = (h² − t²)/2, t the offset of p from the centre of the hole's bounding box across
  // its narrower side and h that side's half-extent with the rim, φ ≥ 0 on the hole and its rim and 4φ − Σφ = 1 at
  // every pixel, so |D − D*| ≤ max φ · max |Σ − 4D| = 2h² · max |avg4 − D| (ρ² = 2h²; the disc holding the box,
  // φ = (ρ² − |p − centre|²)/4, gives ρ² = h² + w², never less). Holes that do not touch are independent problems,
  // so each gets the ρ of its own bounding box: a small hole needs a far looser residual than the largest one.
  const internal::Holes holes = FindHoles(unknown);

  FillResult result;
  if (unknowns == 0) {  // nothing to relax
    result.converged = true;
    result.filled = map.cast<float>();
    return result;
  }
  if (options.method == FillMethod::kPaper) {
    result = PaperSweep(map, unknown, options);
    result.error_bound = MaxWeightedDiff(map, holes);
    result.filled = map.cast<float>();
    return result;
  }
  const double target = options.tolerance * (hi - lo);
  const bool parallel = unknowns > internal::kParallelUnknowns;
  CoarseStart(disparity, invalid, b_init, options, unknown, parallel, map);
  const internal::HarmonicSolve solve =
      internal::SolveHarmonic(map, unknown, holes, target, options.max_iterations, parallel);
  result.iterations = solve.iterations;
  result.max_diff = solve.max_diff;
  result.error_bound = solve.error_bound;
  result.converged = solve.converged;
  result.filled = map.cast<float>();
  return result;
}

}  // namespace bestpick::perception
