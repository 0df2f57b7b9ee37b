// The fast fill: conjugate gradients on the holes' Dirichlet problem, preconditioned by one geometric multigrid
// V-cycle. Every coarser level is a 5-point problem on a grid of half the size: its cells are the 2 × 2 blocks
// holding at least one unknown, its operator the Galerkin product of piecewise-constant aggregation (exact on any
// hole shape, and still 5-point) scaled by kCoarseScale. Red-black Gauss-Seidel smooths (red then black before the
// coarse correction, black then red after, so the V-cycle is symmetric positive definite, as CG needs).
//
// The finest level keeps the image layout: its vectors hold rows × cols values, zero off the unknowns, so the
// stencil reads its neighbours at fixed offsets, without an index table or a branch (3× faster than the gathers of
// the coarse levels). Every loop is a gather, every sum runs over fixed blocks in a fixed order: the result does not
// depend on the threads.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>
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
  std::vector<std::array<int, 4>> nbr;        // up, down, left, right unknown or kNone (not on the finest level)
  std::vector<std::array<double, 4>> weight;  // couplings −A(i, j) (not on the finest level)
  std::vector<double> diag;                   // A(i, i) (not on the finest level)
  std::vector<int> parent;                    // unknown → unknown of the next coarser level
  std::vector<double> e, b, res;              // the V-cycle's solution, right-hand side and residual
  int size() const { return static_cast<int>(cell.size()); }
  // Where unknown i's value sits in this level's vectors.
  int at(int i) const { return unit ? cell[i] : i; }
  int vector_size() const { return unit ? rows * cols : size(); }
  // The unknown next to unknown i in direction d (up, down, left, right), or kNone.
  int neighbour(int i, int d) const {
    if (!unit) return nbr[i][d];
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
      return rr < 0 || cc < 0 || rr >= rows || cc >= cols ? kNone : level.index[static_cast<size_t>(rr) * cols + cc];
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
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int k = 0; k < n; ++k) {
    const int r = coarse.cell[k] / coarse.cols, c = coarse.cell[k] % coarse.cols;
    double diag = 0;
    std::array<double, 4> weight = {0, 0, 0, 0};
    for (int child = 0; child < 4; ++child) {
      const int i = FineUnknown(fine, 2 * r + child / 2, 2 * c + child % 2);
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
  double s = 0;
  for (int d = 0; d < 4; ++d) {
    const int j = level.nbr[i][d];
    if (j != kNone) s += level.weight[i][d] * x[j];
  }
  return s;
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

void Relax(const Level& level, const double* b, double* e, bool red_first) {
  level.unit ? RelaxImpl<true>(level, b, e, red_first) : RelaxImpl<false>(level, b, e, red_first);
}

// out = b − A x, or out = A x when b is null.
template <bool kUnit>
void ResidualImpl(const Level& level, const double* b, const double* x, double* out) {
  const int n = level.size();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    const int p = At<kUnit>(level, i);
    const double ax = Diagonal<kUnit>(level, i) * x[p] - NeighbourSum<kUnit>(level, i, x);
    out[p] = b ? b[p] - ax : ax;
  }
}

void Residual(const Level& level, const double* b, const double* x, double* out) {
  level.unit ? ResidualImpl<true>(level, b, x, out) : ResidualImpl<false>(level, b, x, out);
}

// coarse.b = Pᵀ fine.res: the sum of the children's residuals, gathered per coarse cell.
void Restrict(const Level& fine, Level& coarse) {
  const int n = coarse.size();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int k = 0; k < n; ++k) {
    const int r = coarse.cell[k] / coarse.cols, c = coarse.cell[k] % coarse.cols;
    double s = 0;
    for (int child = 0; child < 4; ++child) {
      const int i = FineUnknown(fine, 2 * r + child / 2, 2 * c + child % 2);
      if (i != kNone) s += fine.res[fine.unit ? fine.cell[i] : i];
    }
    coarse.b[k] = s;
  }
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
      level.res.assign(level.vector_size(), 0.0);  // zero off the unknowns, once
      if (l > 0) level.e.resize(level.size()), level.b.resize(level.size());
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

  // e ≈ A⁻¹ b on the finest level by one V-cycle from e = 0 (image layout, zero off the unknowns).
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
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int i = 0; i < n; ++i) e[level.at(i)] = 0;
    for (int s = 0; s < kSweeps; ++s) Relax(level, b, e, true);
    Residual(level, b, e, level.res.data());
    Level& coarse = levels_[l + 1];
    Restrict(level, coarse);
    Cycle(l + 1, coarse.b.data(), coarse.e.data());
    Prolong(coarse, level, e);
    for (int s = 0; s < kSweeps; ++s) Relax(level, b, e, false);
  }

  std::vector<Level> levels_;
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
};

// Σ a b over the unknowns, in fixed blocks summed in order: the same bits for any number of threads.
double Dot(const Level& level, const std::vector<double>& a, const std::vector<double>& b) {
  const int n = level.size();
  const int blocks = (n + kDotBlock - 1) / kDotBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int k = 0; k < blocks; ++k) {
    const int end = std::min(n, (k + 1) * kDotBlock);
    double s = 0;
    for (int i = k * kDotBlock; i < end; ++i) s += a[level.at(i)] * b[level.at(i)];
    partial[k] = s;
  }
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

// max |a| and max weight · |a| over the unknowns (max is exact in any order: the same bits for any threads).
std::pair<double, double> MaxAbs(const Level& level, const std::vector<double>& a, const double* weight) {
  const int n = level.size();
  double m = 0, w = 0;
#pragma omp parallel for reduction(max : m, w) schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    const int c = level.at(i);
    m = std::max(m, std::abs(a[c]));
    w = std::max(w, weight[c] * std::abs(a[c]));
  }
  return {m, w};
}

}  // namespace

HarmonicSolve SolveHarmonic(ImageD& map, const Mask& unknown, const ImageD& weight, double bound_target,
                            int max_iterations) {
  Multigrid multigrid(unknown);
  const Level& level = multigrid.finest();
  const int n = level.size(), cols = level.cols;
  double* data = map.data();

  // The CG vectors in image layout, zero off the unknowns; rhs holds the Dirichlet data next to each unknown.
  const size_t size = level.vector_size();
  std::vector<double> x(size, 0.0), rhs(size, 0.0), r(size, 0.0), z(size, 0.0), p(size, 0.0), q(size, 0.0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    const int cell = level.cell[i];
    const int around[4] = {cell - cols, cell + cols, cell - 1, cell + 1};
    double s = 0;
    for (int d = 0; d < 4; ++d) {
      if (!unknown.data()[around[d]]) s += data[around[d]];
    }
    rhs[cell] = s;
    x[cell] = data[cell];
  }
  Residual(level, rhs.data(), x.data(), r.data());

  // |avg4 − D| = |r| / 4 (A = 4 I − neighbours).
  const double r_target = 4 * bound_target;
  HarmonicSolve solve;
  auto [r_max, r_weighted] = MaxAbs(level, r, weight.data());
  double rz = 0;
  while (r_weighted > r_target && solve.iterations < max_iterations) {
    multigrid.Apply(r.data(), z.data());
    const double rz_new = Dot(level, r, z);
    const double beta = solve.iterations == 0 ? 0.0 : rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int i = 0; i < n; ++i) p[level.cell[i]] = z[level.cell[i]] + beta * p[level.cell[i]];
    Residual(level, nullptr, p.data(), q.data());  // q = A p
    const double alpha = rz / Dot(level, p, q);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int i = 0; i < n; ++i) {
      const int c = level.cell[i];
      x[c] += alpha * p[c];
      r[c] -= alpha * q[c];
    }
    ++solve.iterations;
    std::tie(r_max, r_weighted) = MaxAbs(level, r, weight.data());
    if (r_weighted <= r_target) {
      // Confirm on the true residual: the recurrence drifts from it by rounding.
      Residual(level, rhs.data(), x.data(), r.data());
      std::tie(r_max, r_weighted) = MaxAbs(level, r, weight.data());
    }
  }
  solve.max_diff = r_max / 4;
  solve.error_bound = r_weighted / 4;
  solve.converged = r_weighted <= r_target;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) data[level.cell[i]] = x[level.cell[i]];
  return solve;
}

}  // namespace bestpick::scene::internal
