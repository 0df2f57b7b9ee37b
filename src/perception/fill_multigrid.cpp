// The fast fill: conjugate gradients on the holes' Dirichlet problem, preconditioned by one geometric multigrid
// V-cycle. Every coarser level is a 5-point problem on a grid of half the size: its cells are the 2 × 2 blocks
// holding at least one unknown, its operator the Galerkin product of piecewise-constant aggregation (exact on any
// hole shape, and still 5-point) scaled by kCoarseScale. Red-black Gauss-Seidel smooths (red then black before the
// coarse correction, black then red after, so the V-cycle is symmetric positive definite, as CG needs).
//
// The solver is bound by memory traffic, not arithmetic, so every vector is compact: indexed by unknown (red
// ((r + c) even) first, then black, row-major in each), with a neighbour table whose missing entries point to a zero
// slot past the end, so the stencil has no branch; the Dirichlet data enter only through the residual, which is
// read off the map itself. The V-cycle's vectors and coarse operators are float (it is a preconditioner: its
// rounding changes how fast CG converges, not what it converges to); the iterate, the residual and every stop
// test are double. Gauss-Seidel overwrites an unknown without reading it, which saves passes: the residual after
// the pre-smoothing (that ends on black) is zero at the black unknowns, so only the red ones are restricted, and
// the post-smoothing starts on black, so only the red ones take the coarse correction. Every loop is a gather,
// every sum runs over fixed blocks in a fixed order: the result does not depend on the threads.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "bestpick/core/error.hpp"
#include "perception/fill_internal.hpp"

namespace bestpick::perception::internal {
namespace {

using Real = float;  // the V-cycle's storage

constexpr int kNone = -1;
constexpr int kParallelMin = 20000;  // smaller loops run on one thread: the fork would cost more than the work
constexpr int kDirectMax = 64;       // a level this small is solved by a dense Cholesky factorisation
// On smooth errors the aggregation's coarse correction is about half what it should be; over-correcting it by
// 1 / kCoarseScale is the classic cure (Braess; Notay). 0.5–0.7 measured best on blob holes (24 → 14 iterations
// with 2 sweeps on every level).
constexpr double kCoarseScale = 0.6;
// Red-black Gauss-Seidel sweeps before and after the coarse correction, on the finest level and the others: one on
// the finest takes 1–2 iterations more than two (10–12 instead of 8–11 on 640 × 480) but each is cheaper, 5–10 %
// less time in all.
constexpr int kSweepsFine = 1;
constexpr int kSweepsCoarse = 2;
constexpr int kDotBlock = 4096;  // the fixed blocks of the deterministic sums

// One grid of the hierarchy. On the finest level (unit) A is 4 I − neighbours; on the others its diagonal and
// couplings are stored.
struct Level {
  int rows = 0, cols = 0;
  bool unit = false;
  bool parallel = false;   // the solve may fork (see kParallelUnknowns)
  std::vector<int> index;  // rows × cols → unknown or kNone (the set-up only)
  std::vector<int> cell;   // unknown → r · cols + c
  int num_red = 0;
  std::vector<int> row_red, row_black;  // rows + 1: the first red, black unknown of every row (the set-up only)
  // The up, down, left, right unknowns, size() where there is none (a slot of the vectors that stays 0).
  std::vector<std::array<int, 4>> nbr;
  // Not on the finest level: the couplings −A(i, j) (0 where there is none), A(i, i) and its inverse.
  std::vector<std::array<Real, 4>> weight;
  std::vector<double> diag;
  std::vector<Real> inv_diag;
  std::vector<int> parent;  // red unknown → unknown of the next coarser level
  // Unknown → the red unknowns of its aggregate on the finer level ((2r, 2c) and (2r + 1, 2c + 1)), or kNone.
  std::vector<std::array<int, 2>> red_children;
  std::vector<Real> e, b;  // the V-cycle's solution and right-hand side, size() + 1 (not on the finest level)
  int size() const { return static_cast<int>(cell.size()); }
  // The unknown next to unknown i in direction d (up, down, left, right), or kNone.
  int neighbour(int i, int d) const { return nbr[i][d] == size() ? kNone : nbr[i][d]; }
  double coupling(int i, int d) const { return unit ? 1.0 : weight[i][d]; }
  double diagonal(int i) const { return unit ? 4.0 : diag[i]; }
};

// Numbers the cells of level.rows × level.cols where active(r, c) holds, red then black, and fills the neighbour
// table; rows in parallel from a prefix sum of their counts, so the numbering is the sequential one.
template <typename Active>
void NumberCells(Level& level, const Active& active) {
  const int rows = level.rows, cols = level.cols;
  const bool parallel = level.parallel && rows * cols > kParallelMin;
  level.index.resize(static_cast<size_t>(rows) * cols);
  std::vector<int> count(2 * static_cast<size_t>(rows), 0);  // count[2r + colour]
#pragma omp parallel for schedule(static) if (parallel)
  for (int r = 0; r < rows; ++r) {
    int* index = &level.index[static_cast<size_t>(r) * cols];
    int n[2] = {0, 0};
    for (int c = 0; c < cols; ++c) {
      const bool on = active(r, c);
      index[c] = on ? 0 : kNone;
      n[(r + c) & 1] += on;
    }
    count[2 * r] = n[0], count[2 * r + 1] = n[1];
  }
  std::vector<int>& start_red = level.row_red;
  std::vector<int>& start_black = level.row_black;
  start_red.assign(rows + 1, 0), start_black.assign(rows + 1, 0);
  for (int r = 0; r < rows; ++r) {
    start_red[r + 1] = start_red[r] + count[2 * r];
    start_black[r + 1] = start_black[r] + count[2 * r + 1];
  }
  level.num_red = start_red[rows];
  for (int& start : start_black) start += level.num_red;
  const int n = start_black[rows];
  level.cell.resize(n);
#pragma omp parallel for schedule(static) if (parallel)
  for (int r = 0; r < rows; ++r) {
    int red = start_red[r], black = start_black[r];
    int* index = &level.index[static_cast<size_t>(r) * cols];
    for (int c = 0; c < cols; ++c) {
      if (index[c] == kNone) continue;
      const int i = ((r + c) & 1) ? black++ : red++;
      index[c] = i;
      level.cell[i] = r * cols + c;
    }
  }
  // The neighbour table, row by row: a row's unknowns of each colour are consecutive.
  level.nbr.resize(n);
#pragma omp parallel for schedule(static) if (parallel)
  for (int r = 0; r < rows; ++r) {
    const int* row = &level.index[static_cast<size_t>(r) * cols];
    const int* up = r > 0 ? row - cols : nullptr;
    const int* down = r + 1 < rows ? row + cols : nullptr;
    auto at = [n](const int* line, int c) { return line == nullptr || line[c] == kNone ? n : line[c]; };
    for (const auto& range :
         {std::make_pair(start_red[r], start_red[r + 1]), std::make_pair(start_black[r], start_black[r + 1])}) {
      for (int i = range.first; i < range.second; ++i) {
        const int c = level.cell[i] - r * cols;
        level.nbr[i] = {at(up, c), at(down, c), c > 0 ? at(row, c - 1) : n, c + 1 < cols ? at(row, c + 1) : n};
      }
    }
  }
}

// The fine unknown at fine grid cell (r, c), kNone outside the grid or at a fixed cell.
int FineUnknown(const Level& fine, int r, int c) {
  return r >= fine.rows || c >= fine.cols ? kNone : fine.index[static_cast<size_t>(r) * fine.cols + c];
}

// The 2 × 2 aggregates of `fine` as the next level, with A_c = kCoarseScale · Pᵀ A P.
Level Coarsen(Level& fine) {
  Level coarse;
  coarse.parallel = fine.parallel;
  coarse.rows = (fine.rows + 1) / 2;
  coarse.cols = (fine.cols + 1) / 2;
  NumberCells(coarse, [&](int r, int c) {
    return FineUnknown(fine, 2 * r, 2 * c) != kNone || FineUnknown(fine, 2 * r, 2 * c + 1) != kNone ||
           FineUnknown(fine, 2 * r + 1, 2 * c) != kNone || FineUnknown(fine, 2 * r + 1, 2 * c + 1) != kNone;
  });
  const int n_red = fine.num_red, n = coarse.size();
  fine.parent.resize(n_red);
#pragma omp parallel for schedule(static) if (fine.parallel && n_red > kParallelMin)
  for (int r = 0; r < fine.rows; ++r) {
    const int* coarse_row = &coarse.index[static_cast<size_t>(r / 2) * coarse.cols];
    for (int i = fine.row_red[r]; i < fine.row_red[r + 1]; ++i) {
      fine.parent[i] = coarse_row[(fine.cell[i] - r * fine.cols) / 2];
    }
  }
  coarse.diag.resize(n);
  coarse.inv_diag.resize(n);
  coarse.weight.resize(n);
  coarse.red_children.resize(n);
  // The couplings of fine unknown i in direction d (0 where there is none, or no unknown) and its diagonal.
  const int n_fine = fine.size();
  auto coupling = [&](int i, int d) -> double {
    if (i == kNone) return 0;
    return fine.unit ? (fine.nbr[i][d] != n_fine ? 1.0 : 0.0) : fine.weight[i][d];
  };
  auto diagonal = [&](int i) -> double { return i == kNone ? 0 : fine.unit ? 4.0 : fine.diag[i]; };
  enum { kUp, kDown, kLeft, kRight };
#pragma omp parallel for schedule(static) if (fine.parallel && n > kParallelMin)
  for (int r = 0; r < coarse.rows; ++r) {
    for (const auto& range : {std::make_pair(coarse.row_red[r], coarse.row_red[r + 1]),
                              std::make_pair(coarse.row_black[r], coarse.row_black[r + 1])}) {
      for (int k = range.first; k < range.second; ++k) {
        const int c = coarse.cell[k] - r * coarse.cols;
        // The aggregate's fine unknowns: top left, top right, bottom left, bottom right.
        const int tl = FineUnknown(fine, 2 * r, 2 * c), tr = FineUnknown(fine, 2 * r, 2 * c + 1);
        const int bl = FineUnknown(fine, 2 * r + 1, 2 * c), br = FineUnknown(fine, 2 * r + 1, 2 * c + 1);
        coarse.red_children[k] = {tl, br};
        // A fine coupling leads out of the aggregate (to the coarse neighbour on that side) or inside it.
        const double weight[4] = {coupling(tl, kUp) + coupling(tr, kUp), coupling(bl, kDown) + coupling(br, kDown),
                                  coupling(tl, kLeft) + coupling(bl, kLeft),
                                  coupling(tr, kRight) + coupling(br, kRight)};
        const double inside =
            ((coupling(tl, kRight) + coupling(tr, kLeft)) + (coupling(bl, kRight) + coupling(br, kLeft))) +
            ((coupling(tl, kDown) + coupling(bl, kUp)) + (coupling(tr, kDown) + coupling(br, kUp)));
        const double diag = (diagonal(tl) + diagonal(tr)) + (diagonal(bl) + diagonal(br)) - inside;
        coarse.diag[k] = kCoarseScale * diag;
        coarse.inv_diag[k] = static_cast<Real>(1 / coarse.diag[k]);
        for (int d = 0; d < 4; ++d) coarse.weight[k][d] = static_cast<Real>(kCoarseScale * weight[d]);
      }
    }
  }
  return coarse;
}

// The kernels are instantiated for the finest level (kUnit: unit couplings, its right-hand side the double
// residual) and the coarse ones, so that the inner loops carry no test of the level's kind.

// (b + Σ_j −A(i, j) e_j) / A(i, i): the Gauss-Seidel update of unknown i.
template <bool kUnit, typename B>
inline Real Update(const Level& level, int i, const B* b, const Real* e) {
  const std::array<int, 4>& j = level.nbr[i];
  if (kUnit) return Real(0.25) * (b[i] + ((e[j[0]] + e[j[1]]) + (e[j[2]] + e[j[3]])));
  const std::array<Real, 4>& w = level.weight[i];
  return (b[i] + ((w[0] * e[j[0]] + w[1] * e[j[1]]) + (w[2] * e[j[2]] + w[3] * e[j[3]]))) * level.inv_diag[i];
}

// Gauss-Seidel on unknowns [begin, end), all of one colour: their neighbours are of the other one.
template <bool kUnit, typename B>
void RelaxColour(const Level& level, const B* b, Real* e, int begin, int end) {
#pragma omp parallel for schedule(static) if (level.parallel && end - begin > kParallelMin)
  for (int i = begin; i < end; ++i) e[i] = Update<kUnit>(level, i, b, e);
}

// Pre-smoothing from e = 0: kSweeps red-black sweeps, the first one with no zeroing pass (the red update reads only
// black neighbours, all zero, so it is b / diag; the black update then reads only the red values just written).
template <bool kUnit, typename B>
void PreSmooth(const Level& level, const B* b, Real* e) {
  constexpr int kSweeps = kUnit ? kSweepsFine : kSweepsCoarse;
  const int n = level.size(), m = level.num_red;
#pragma omp parallel for schedule(static) if (level.parallel && m > kParallelMin)
  for (int i = 0; i < m; ++i) {
    e[i] = kUnit ? Real(0.25) * b[i] : b[i] * level.inv_diag[i];
  }
  RelaxColour<kUnit>(level, b, e, m, n);
  for (int s = 1; s < kSweeps; ++s) {
    RelaxColour<kUnit>(level, b, e, 0, m);
    RelaxColour<kUnit>(level, b, e, m, n);
  }
}

// Post-smoothing: kSweeps black-red sweeps.
template <bool kUnit, typename B>
void PostSmooth(const Level& level, const B* b, Real* e) {
  constexpr int kSweeps = kUnit ? kSweepsFine : kSweepsCoarse;
  const int n = level.size(), m = level.num_red;
  for (int s = 0; s < kSweeps; ++s) {
    RelaxColour<kUnit>(level, b, e, m, n);
    RelaxColour<kUnit>(level, b, e, 0, m);
  }
}

// coarse.b = Pᵀ (b − A e) after the pre-smoothing: the black residuals are zero (the last sweep set them so), the
// red ones are computed where they are summed (no residual vector), gathered per coarse cell in a fixed order.
template <bool kUnit, typename B>
void RestrictResidual(const Level& fine, const B* b, const Real* e, Level& coarse) {
  const int n = coarse.size();
#pragma omp parallel for schedule(static) if (fine.parallel && n > kParallelMin)
  for (int k = 0; k < n; ++k) {
    Real s = 0;
    for (const int i : coarse.red_children[k]) {
      if (i == kNone) continue;
      const Real diag = kUnit ? Real(4) : static_cast<Real>(fine.diag[i]);
      const Real update =
          kUnit ? b[i] + ((e[fine.nbr[i][0]] + e[fine.nbr[i][1]]) + (e[fine.nbr[i][2]] + e[fine.nbr[i][3]]))
                : b[i] + ((fine.weight[i][0] * e[fine.nbr[i][0]] + fine.weight[i][1] * e[fine.nbr[i][1]]) +
                          (fine.weight[i][2] * e[fine.nbr[i][2]] + fine.weight[i][3] * e[fine.nbr[i][3]]));
      s += update - diag * e[i];
    }
    coarse.b[k] = s;
  }
}

// e_fine += P e_coarse at the red unknowns (the post-smoothing overwrites the black ones first).
void Prolong(const Level& coarse, const Level& fine, Real* e) {
  const int m = fine.num_red;
#pragma omp parallel for schedule(static) if (fine.parallel && m > kParallelMin)
  for (int i = 0; i < m; ++i) e[i] += coarse.e[fine.parent[i]];
}

class Multigrid {
 public:
  Multigrid(const Mask& unknown, bool parallel) {
    levels_.emplace_back();
    Level& finest = levels_.back();
    finest.parallel = parallel;
    finest.rows = static_cast<int>(unknown.rows());
    finest.cols = static_cast<int>(unknown.cols());
    finest.unit = true;
    NumberCells(finest, [&](int r, int c) { return unknown(r, c) != 0; });
    while (levels_.back().size() > kDirectMax && (levels_.back().rows > 1 || levels_.back().cols > 1)) {
      Level coarse = Coarsen(levels_.back());
      levels_.back().index = {};  // the set-up of the next level was their last use
      levels_.back().row_red = {}, levels_.back().row_black = {};
      levels_.push_back(std::move(coarse));
    }
    for (size_t l = 1; l < levels_.size(); ++l) {
      Level& level = levels_[l];
      level.e.assign(level.size() + 1, 0), level.b.assign(level.size() + 1, 0);
    }
    // The coarsest level: a dense factorisation.
    const Level& last = levels_.back();
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(last.size(), last.size());
    for (int i = 0; i < last.size(); ++i) {
      a(i, i) = last.diagonal(i);
      for (int d = 0; d < 4; ++d) {
        const int j = last.neighbour(i, d);
        if (j != kNone) a(i, j) = -last.coupling(i, d);
      }
    }
    coarsest_.compute(a);
    BESTPICK_DEMAND(coarsest_.info() == Eigen::Success, "the coarsest fill operator is not positive definite");
  }

  const Level& finest() const { return levels_.front(); }

  // e ≈ A⁻¹ b on the finest level by one V-cycle from e = 0 (compact vectors; e[size()] must be 0).
  void Apply(const Real* b, Real* e) { Cycle(0, b, e); }

 private:
  template <typename B>
  void Cycle(size_t l, const B* b, Real* e) {
    Level& level = levels_[l];
    const int n = level.size();
    if (l + 1 == levels_.size()) {
      Eigen::VectorXd rhs(n);
      for (int i = 0; i < n; ++i) rhs[i] = b[i];
      const Eigen::VectorXd x = coarsest_.solve(rhs);
      for (int i = 0; i < n; ++i) e[i] = static_cast<Real>(x[i]);
      return;
    }
    Level& coarse = levels_[l + 1];
    if (level.unit) {
      PreSmooth<true>(level, b, e);
      RestrictResidual<true>(level, b, e, coarse);
    } else {
      PreSmooth<false>(level, b, e);
      RestrictResidual<false>(level, b, e, coarse);
    }
    Cycle(l + 1, coarse.b.data(), coarse.e.data());
    Prolong(coarse, level, e);
    level.unit ? PostSmooth<true>(level, b, e) : PostSmooth<false>(level, b, e);
  }

  std::vector<Level> levels_;
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
};

// Σ_{i < n} term(i), in fixed blocks summed in order: the same bits for any number of threads.
template <typename Term>
double BlockSum(bool parallel, int n, const Term& term) {
  const int blocks = (n + kDotBlock - 1) / kDotBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static) if (parallel && n > kParallelMin)
  for (int k = 0; k < blocks; ++k) {
    const int end = std::min(n, (k + 1) * kDotBlock);
    double s = 0;
    for (int i = k * kDotBlock; i < end; ++i) s += term(i);
    partial[k] = s;
  }
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

// max |r| and max weight · |r| over the unknowns.
struct ResidualMax {
  double plain = 0, weighted = 0;
};

// r = b − A x read off the map itself (its fixed pixels are the Dirichlet data, so b − A x at an unknown is the sum
// of its four neighbours − 4 · itself), after x is written into it. Max is exact in any order: the same bits for
// any threads.
ResidualMax TrueResidual(const Level& level, const double* x, const std::vector<double>& weight, double* map, double* r,
                         Real* r_real) {
  const int n = level.size(), cols = level.cols;
#pragma omp parallel for schedule(static) if (level.parallel && n > kParallelMin)
  for (int i = 0; i < n; ++i) map[level.cell[i]] = x[i];
  double m = 0, w = 0;
#pragma omp parallel for reduction(max : m, w) schedule(static) if (level.parallel && n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    const int c = level.cell[i];
    r[i] = map[c - cols] + map[c + cols] + map[c - 1] + map[c + 1] - 4 * map[c];
    r_real[i] = static_cast<Real>(r[i]);
    m = std::max(m, std::abs(r[i]));
    w = std::max(w, weight[i] * std::abs(r[i]));
  }
  return {m, w};
}

}  // namespace

HarmonicSolve SolveHarmonic(ImageD& map, const Mask& unknown, const Holes& holes, double bound_target,
                            int max_iterations, bool parallel) {
  Multigrid multigrid(unknown, parallel);
  const Level& level = multigrid.finest();
  const int n = level.size();

  // The CG vectors, compact; z has the zero slot n that missing neighbours read. The V-cycle reads r in float.
  std::vector<double> x(n), r(n), p(n, 0.0), q(n, 0.0);
  std::vector<Real> r_real(n), z(n + 1, 0);
  // The maximum-principle factor ρ² of every unknown's hole (the stop test reads it every iteration).
  std::vector<double> factor(n);
#pragma omp parallel for schedule(static) if (parallel && n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    x[i] = map.data()[level.cell[i]];
    factor[i] = holes.rho2[holes.label[level.cell[i]]];
  }

  // |avg4 − D| = |r| / 4 (A = 4 I − neighbours).
  const double r_target = 4 * bound_target;
  HarmonicSolve solve;
  ResidualMax r_max = TrueResidual(level, x.data(), factor, map.data(), r.data(), r_real.data());
  double rz = 0;
  bool confirmed = true;  // r_max is that of the true residual
  while (r_max.weighted > r_target && solve.iterations < max_iterations) {
    multigrid.Apply(r_real.data(), z.data());
    const double rz_new = BlockSum(parallel, n, [&](int i) { return r[i] * z[i]; });
    const double beta = solve.iterations == 0 ? 0.0 : rz_new / rz;
    rz = rz_new;
    // p = z + β p, and q = A p by the same recurrence, q = A z + β q (A z reads the float z, half the bytes of
    // p), with p · q, in one pass.
    const double pq = BlockSum(parallel, n, [&](int i) {
      const std::array<int, 4>& j = level.nbr[i];
      p[i] = z[i] + beta * p[i];
      q[i] = (4.0 * z[i] - ((double(z[j[0]]) + z[j[1]]) + (double(z[j[2]]) + z[j[3]]))) + beta * q[i];
      return p[i] * q[i];
    });
    const double alpha = rz / pq;
    // x += α p, r −= α q and the stop test's maxima in one pass.
    double m = 0, w = 0;
#pragma omp parallel for reduction(max : m, w) schedule(static) if (parallel && n > kParallelMin)
    for (int i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      r_real[i] = static_cast<Real>(r[i]);
      m = std::max(m, std::abs(r[i]));
      w = std::max(w, factor[i] * std::abs(r[i]));
    }
    r_max = {m, w};
    confirmed = false;
    ++solve.iterations;
    // Confirm on the true residual: the recurrence drifts from it by rounding.
    if (r_max.weighted <= r_target) {
      r_max = TrueResidual(level, x.data(), factor, map.data(), r.data(), r_real.data());
      confirmed = true;
    }
  }
  // The map holds x, and r_max is its true residual.
  if (!confirmed) r_max = TrueResidual(level, x.data(), factor, map.data(), r.data(), r_real.data());
  solve.max_diff = r_max.plain / 4;
  solve.error_bound = r_max.weighted / 4;
  solve.converged = r_max.weighted <= r_target;
  return solve;
}

}  // namespace bestpick::perception::internal
