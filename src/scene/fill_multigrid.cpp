// The fast fill: conjugate gradients on the holes' Dirichlet problem, preconditioned by one geometric multigrid
// V-cycle. Every coarser level is a 5-point problem on a grid of half the size: its cells are the 2 × 2 blocks
// holding at least one unknown, its operator the Galerkin product of piecewise-constant aggregation (exact on any
// hole shape, and still 5-point) scaled by kCoarseScale. Red-black Gauss-Seidel smooths (red then black before the
// coarse correction, black then red after, so the V-cycle is symmetric positive definite, as CG needs).
//
// The finest level keeps the image layout: its vectors hold rows × cols values, zero off the unknowns, so the
// stencil reads its neighbours at fixed offsets, without an index table or a branch; CG iterates on the map itself,
// whose fixed pixels are the Dirichlet data. The coarse levels read neighbour tables whose missing entries point to
// a zero slot, so their stencil has no branch either. Passes are fused where the data allows (the first smoothing
// sweep starts from e = 0 without zeroing, residual and restriction are one pass, A p with p · q, the x and r
// updates with the stop test): the solver is bound by memory traffic, not arithmetic. Every loop is a gather, every
// sum runs over fixed blocks in a fixed order: the result does not depend on the threads.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "bestpick/core/error.hpp"
#include "scene/fill_internal.hpp"

namespace bestpick::scene::internal {
namespace {

constexpr int kNone = -1;
constexpr int kParallelMin = 20000;  // smaller loops run on one thread: the fork would cost more than the work
constexpr int kDirectMax = 64;       // a level this small is solved by a dense Cholesky factorisation
// On smooth errors the aggregation's coarse correction is about half what it should be; over-correcting it by
// 1 / kCoarseScale is the classic cure (Braess; Notay). 0.5–0.7 measured best on blob holes (24 → 14 iterations
// with kSweeps = 2).
constexpr double kCoarseScale = 0.6;
constexpr int kSweeps = 2;       // red-black Gauss-Seidel sweeps before and after the coarse correction
constexpr int kDotBlock = 4096;  // the fixed blocks of the deterministic sums

// One grid of the hierarchy. Its unknowns are numbered red ((r + c) even) first, then black, row-major in each. On
// the finest level (unit) A is 4 I − neighbours and the vectors are indexed by cell; on the others by unknown.
struct Level {
  int rows = 0, cols = 0;
  bool unit = false;
  std::vector<int> index;  // rows × cols → unknown or kNone
  std::vector<int> cell;   // unknown → r · cols + c
  int num_red = 0;
  // Not on the finest level: the up, down, left, right unknowns, size() where there is none (a slot of the
  // vectors that stays 0, so the stencil needs no branch), and their couplings −A(i, j) (0 where there is none).
  std::vector<std::array<int, 4>> nbr;
  std::vector<std::array<double, 4>> weight;
  std::vector<double> diag;                   // A(i, i) (not on the finest level)
  std::vector<int> parent;                    // unknown → unknown of the next coarser level
  std::vector<std::array<int, 4>> children;   // unknown → its aggregate's unknowns of the finer level, or kNone
  std::vector<double> e, b;  // the V-cycle's solution and right-hand side, size() + 1 (not on the finest level)
  int size() const { return static_cast<int>(cell.size()); }
  // Where unknown i's value sits in this level's vectors.
  int at(int i) const { return unit ? cell[i] : i; }
  int vector_size() const { return unit ? rows * cols : size(); }
  // The unknown next to unknown i in direction d (up, down, left, right), or kNone.
  int neighbour(int i, int d) const {
    if (!unit) return nbr[i][d] == size() ? kNone : nbr[i][d];
    const int offset[4] = {-cols, cols, -1, 1};  // finest unknowns are interior: the 4 neighbours exist
    return index[cell[i] + offset[d]];
  }
  double coupling(int i, int d) const { return unit ? 1.0 : weight[i][d]; }
  double diagonal(int i) const { return unit ? 4.0 : diag[i]; }
};

// Numbers the cells of level.rows × level.cols where active(r, c) holds, red then black; rows in parallel from a
// prefix sum of their counts, so the numbering is the sequential one.
template <typename Active>
void NumberCells(Level& level, const Active& active) {
  const int rows = level.rows, cols = level.cols;
  level.index.assign(static_cast<size_t>(rows) * cols, kNone);
  std::vector<int> count(2 * static_cast<size_t>(rows), 0);  // count[2r + colour]
#pragma omp parallel for schedule(static) if (rows * cols > kParallelMin)
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (active(r, c)) ++count[2 * r + ((r + c) & 1)];
    }
  }
  std::vector<int> start_red(rows + 1, 0), start_black(rows + 1, 0);
  for (int r = 0; r < rows; ++r) {
    start_red[r + 1] = start_red[r] + count[2 * r];
    start_black[r + 1] = start_black[r] + count[2 * r + 1];
  }
  level.num_red = start_red[rows];
  level.cell.resize(static_cast<size_t>(start_red[rows]) + start_black[rows]);
#pragma omp parallel for schedule(static) if (rows * cols > kParallelMin)
  for (int r = 0; r < rows; ++r) {
    int red = start_red[r], black = level.num_red + start_black[r];
    for (int c = 0; c < cols; ++c) {
      if (!active(r, c)) continue;
      const int i = ((r + c) & 1) ? black++ : red++;
      level.index[static_cast<size_t>(r) * cols + c] = i;
      level.cell[i] = r * cols + c;
    }
  }
  if (level.unit) return;
  const int n = level.size();
  level.nbr.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    const int r = level.cell[i] / cols, c = level.cell[i] % cols;
    auto at = [&](int rr, int cc) {
      const int j = rr < 0 || cc < 0 || rr >= rows || cc >= cols ? kNone : level.index[static_cast<size_t>(rr) * cols + cc];
      return j == kNone ? n : j;
    };
    level.nbr[i] = {at(r - 1, c), at(r + 1, c), at(r, c - 1), at(r, c + 1)};
  }
}

// The fine unknown at fine grid cell (r, c), kNone outside the grid or at a fixed cell.
int FineUnknown(const Level& fine, int r, int c) {
  return r >= fine.rows || c >= fine.cols ? kNone : fine.index[static_cast<size_t>(r) * fine.cols + c];
}

// The 2 × 2 aggregates of `fine` as the next level, with A_c = kCoarseScale · Pᵀ A P.
Level Coarsen(Level& fine) {
  Level coarse;
  coarse.rows = (fine.rows + 1) / 2;
  coarse.cols = (fine.cols + 1) / 2;
  NumberCells(coarse, [&](int r, int c) {
    return FineUnknown(fine, 2 * r, 2 * c) != kNone || FineUnknown(fine, 2 * r, 2 * c + 1) != kNone ||
           FineUnknown(fine, 2 * r + 1, 2 * c) != kNone || FineUnknown(fine, 2 * r + 1, 2 * c + 1) != kNone;
  });
  const int n_fine = fine.size(), n = coarse.size();
  fine.parent.resize(n_fine);
#pragma omp parallel for schedule(static) if (n_fine > kParallelMin)
  for (int i = 0; i < n_fine; ++i) {
    const int r = fine.cell[i] / fine.cols, c = fine.cell[i] % fine.cols;
    fine.parent[i] = coarse.index[static_cast<size_t>(r / 2) * coarse.cols + c / 2];
  }
  coarse.diag.resize(n);
  coarse.weight.resize(n);
  coarse.children.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int k = 0; k < n; ++k) {
    const int r = coarse.cell[k] / coarse.cols, c = coarse.cell[k] % coarse.cols;
    double diag = 0;
    std::array<double, 4> weight = {0, 0, 0, 0};
    for (int child = 0; child < 4; ++child) {
      const int i = FineUnknown(fine, 2 * r + child / 2, 2 * c + child % 2);
      coarse.children[k][child] = i;
      if (i == kNone) continue;
      diag += fine.diagonal(i);
      for (int d = 0; d < 4; ++d) {
        const int j = fine.neighbour(i, d);
        if (j == kNone) continue;
        // A fine neighbour in direction d lies in this aggregate or in the coarse neighbour in direction d.
        if (fine.parent[j] == k) {
          diag -= fine.coupling(i, d);
        } else {
          weight[d] += fine.coupling(i, d);
        }
      }
    }
    coarse.diag[k] = kCoarseScale * diag;
    for (double& w : weight) w *= kCoarseScale;
    coarse.weight[k] = weight;
  }
  return coarse;
}

// The kernels are instantiated for the finest level (kUnit: image layout, unit couplings) and the coarse ones, so
// that the inner loops carry no test of the level's kind.
template <bool kUnit>
inline int At(const Level& level, int i) {
  return kUnit ? level.cell[i] : i;
}

template <bool kUnit>
inline double Diagonal(const Level& level, int i) {
  return kUnit ? 4.0 : level.diag[i];
}

// Σ_j −A(i, j) x_j over unknown i's neighbours (on the finest level x is zero off the unknowns).
template <bool kUnit>
inline double NeighbourSum(const Level& level, int i, const double* x) {
  if (kUnit) {
    const int c = level.cell[i], cols = level.cols;
    return x[c - cols] + x[c + cols] + x[c - 1] + x[c + 1];
  }
  const std::array<int, 4>& j = level.nbr[i];
  const std::array<double, 4>& w = level.weight[i];
  return w[0] * x[j[0]] + w[1] * x[j[1]] + w[2] * x[j[2]] + w[3] * x[j[3]];
}

// Gauss-Seidel on unknowns [begin, end), all of one colour: their neighbours are of the other one.
template <bool kUnit>
void RelaxColour(const Level& level, const double* b, double* e, int begin, int end) {
#pragma omp parallel for schedule(static) if (end - begin > kParallelMin)
  for (int i = begin; i < end; ++i) {
    const int p = At<kUnit>(level, i);
    e[p] = (b[p] + NeighbourSum<kUnit>(level, i, e)) / Diagonal<kUnit>(level, i);
  }
}

template <bool kUnit>
void RelaxImpl(const Level& level, const double* b, double* e, bool red_first) {
  const int n = level.size(), m = level.num_red;
  if (red_first) {
    RelaxColour<kUnit>(level, b, e, 0, m);
    RelaxColour<kUnit>(level, b, e, m, n);
  } else {
    RelaxColour<kUnit>(level, b, e, m, n);
    RelaxColour<kUnit>(level, b, e, 0, m);
  }
}

// The first red-black sweep from e = 0, with no zeroing pass: the red update reads only black neighbours, all
// zero, so it is b / diag; the black update then reads only the red values just written.
template <bool kUnit>
void RelaxFromZeroImpl(const Level& level, const double* b, double* e) {
  const int m = level.num_red;
#pragma omp parallel for schedule(static) if (m > kParallelMin)
  for (int i = 0; i < m; ++i) {
    const int p = At<kUnit>(level, i);
    e[p] = b[p] / Diagonal<kUnit>(level, i);
  }
  RelaxColour<kUnit>(level, b, e, m, level.size());
}

void Relax(const Level& level, const double* b, double* e, bool red_first) {
  level.unit ? RelaxImpl<true>(level, b, e, red_first) : RelaxImpl<false>(level, b, e, red_first);
}

void RelaxFromZero(const Level& level, const double* b, double* e) {
  level.unit ? RelaxFromZeroImpl<true>(level, b, e) : RelaxFromZeroImpl<false>(level, b, e);
}

// coarse.b = Pᵀ (b − A e): the children's residuals, computed where they are summed (no residual vector, one pass
// fewer), gathered per coarse cell in a fixed order.
template <bool kUnit>
void RestrictResidualImpl(const Level& fine, const double* b, const double* e, Level& coarse) {
  const int n = coarse.size();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int k = 0; k < n; ++k) {
    double s = 0;
    for (const int i : coarse.children[k]) {
      if (i == kNone) continue;
      const int p = At<kUnit>(fine, i);
      s += b[p] - (Diagonal<kUnit>(fine, i) * e[p] - NeighbourSum<kUnit>(fine, i, e));
    }
    coarse.b[k] = s;
  }
}

void RestrictResidual(const Level& fine, const double* b, const double* e, Level& coarse) {
  fine.unit ? RestrictResidualImpl<true>(fine, b, e, coarse) : RestrictResidualImpl<false>(fine, b, e, coarse);
}

// e_fine += P e_coarse: every fine unknown takes its aggregate's correction.
void Prolong(const Level& coarse, const Level& fine, double* e) {
  const int n = fine.size();
  if (fine.unit) {
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int i = 0; i < n; ++i) e[fine.cell[i]] += coarse.e[fine.parent[i]];
  } else {
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int i = 0; i < n; ++i) e[i] += coarse.e[fine.parent[i]];
  }
}

class Multigrid {
 public:
  explicit Multigrid(const Mask& unknown) {
    levels_.emplace_back();
    Level& finest = levels_.back();
    finest.rows = static_cast<int>(unknown.rows());
    finest.cols = static_cast<int>(unknown.cols());
    finest.unit = true;
    NumberCells(finest, [&](int r, int c) { return unknown(r, c) != 0; });
    while (levels_.back().size() > kDirectMax && (levels_.back().rows > 1 || levels_.back().cols > 1)) {
      Level coarse = Coarsen(levels_.back());
      levels_.push_back(std::move(coarse));
    }
    for (size_t l = 0; l < levels_.size(); ++l) {
      Level& level = levels_[l];
      if (l > 0) level.e.assign(level.size() + 1, 0.0), level.b.assign(level.size() + 1, 0.0);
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

  // e ≈ A⁻¹ b on the finest level by one V-cycle from e = 0 (image layout; e must be zero off the unknowns, and
  // is only written at them).
  void Apply(const double* b, double* e) { Cycle(0, b, e); }

 private:
  void Cycle(size_t l, const double* b, double* e) {
    Level& level = levels_[l];
    const int n = level.size();
    if (l + 1 == levels_.size()) {
      Eigen::VectorXd rhs(n);
      for (int i = 0; i < n; ++i) rhs[i] = b[level.at(i)];
      const Eigen::VectorXd x = coarsest_.solve(rhs);
      for (int i = 0; i < n; ++i) e[level.at(i)] = x[i];
      return;
    }
    RelaxFromZero(level, b, e);
    for (int s = 1; s < kSweeps; ++s) Relax(level, b, e, true);
    Level& coarse = levels_[l + 1];
    RestrictResidual(level, b, e, coarse);
    Cycle(l + 1, coarse.b.data(), coarse.e.data());
    Prolong(coarse, level, e);
    for (int s = 0; s < kSweeps; ++s) Relax(level, b, e, false);
  }

  std::vector<Level> levels_;
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
};

// Σ over the unknowns of term(i, cell), in fixed blocks summed in order: the same bits for any number of threads.
template <typename Term>
double BlockSum(const Level& level, const Term& term) {
  const int n = level.size();
  const int blocks = (n + kDotBlock - 1) / kDotBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int k = 0; k < blocks; ++k) {
    const int end = std::min(n, (k + 1) * kDotBlock);
    double s = 0;
    for (int i = k * kDotBlock; i < end; ++i) s += term(i, level.cell[i]);
    partial[k] = s;
  }
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

// max |r| and max weight · |r| over the unknowns, r = b − A x read off the map itself (its fixed pixels are the
// Dirichlet data, so b − A x at an unknown is the sum of its four neighbours − 4 · itself). Max is exact in any
// order: the same bits for any threads.
struct ResidualMax {
  double plain = 0, weighted = 0;
};

ResidualMax TrueResidual(const Level& level, const double* map, const std::vector<double>& weight, double* r) {
  const int n = level.size(), cols = level.cols;
  double m = 0, w = 0;
#pragma omp parallel for reduction(max : m, w) schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    const int c = level.cell[i];
    r[c] = map[c - cols] + map[c + cols] + map[c - 1] + map[c + 1] - 4 * map[c];
    m = std::max(m, std::abs(r[c]));
    w = std::max(w, weight[i] * std::abs(r[c]));
  }
  return {m, w};
}

}  // namespace

HarmonicSolve SolveHarmonic(ImageD& map, const Mask& unknown, const Holes& holes, double bound_target,
                            int max_iterations) {
  Multigrid multigrid(unknown);
  const Level& level = multigrid.finest();
  const int n = level.size();
  double* x = map.data();  // CG iterates on the map itself: its fixed pixels carry the Dirichlet data

  // The CG vectors in image layout, zero off the unknowns.
  const size_t size = level.vector_size();
  std::vector<double> r(size, 0.0), z(size, 0.0), p(size, 0.0), q(size, 0.0);
  // The maximum-principle factor ρ² of every unknown's hole, by unknown (the stop test reads it every iteration).
  std::vector<double> factor(n);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) factor[i] = holes.rho2[holes.label[level.cell[i]]];

  // |avg4 − D| = |r| / 4 (A = 4 I − neighbours).
  const double r_target = 4 * bound_target;
  HarmonicSolve solve;
  ResidualMax r_max = TrueResidual(level, x, factor, r.data());
  double rz = 0;
  while (r_max.weighted > r_target && solve.iterations < max_iterations) {
    multigrid.Apply(r.data(), z.data());
    const double rz_new = BlockSum(level, [&](int, int c) { return r[c] * z[c]; });
    const double beta = solve.iterations == 0 ? 0.0 : rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int i = 0; i < n; ++i) p[level.cell[i]] = z[level.cell[i]] + beta * p[level.cell[i]];
    // q = A p and p · q in one pass.
    const int cols = level.cols;
    const double pq = BlockSum(level, [&](int, int c) {
      q[c] = 4 * p[c] - (p[c - cols] + p[c + cols] + p[c - 1] + p[c + 1]);
      return p[c] * q[c];
    });
    const double alpha = rz / pq;
    // x += α p, r −= α q and the stop test's maxima in one pass.
    double m = 0, w = 0;
#pragma omp parallel for reduction(max : m, w) schedule(static) if (n > kParallelMin)
    for (int i = 0; i < n; ++i) {
      const int c = level.cell[i];
      x[c] += alpha * p[c];
      r[c] -= alpha * q[c];
      m = std::max(m, std::abs(r[c]));
      w = std::max(w, factor[i] * std::abs(r[c]));
    }
    r_max = {m, w};
    ++solve.iterations;
    // Confirm on the true residual: the recurrence drifts from it by rounding.
    if (r_max.weighted <= r_target) r_max = TrueResidual(level, x, factor, r.data());
  }
  solve.max_diff = r_max.plain / 4;
  solve.error_bound = r_max.weighted / 4;
  solve.converged = r_max.weighted <= r_target;
  return solve;
}

}  // namespace bestpick::scene::internal
