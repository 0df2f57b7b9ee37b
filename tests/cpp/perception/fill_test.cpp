// The hole fill: a plane is filled with itself, the fast solver against the literal sweep run to convergence and
// against a direct sparse solve, the fixed point on one huge hole, the border and valid pixels, thread-count
// independence, bad input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/SparseCholesky>

#include "bestpick/core/error.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/perception/fill.hpp"

namespace bestpick::perception {
// The test speaks the modules around this one.
namespace {

constexpr double kBInit = 140;

FillOptions Paper(double thres_stop, int max_sweeps = 10000000) {
  FillOptions options;
  options.method = FillMethod::kPaper;
  options.thres_stop = thres_stop;
  options.max_sweeps = max_sweeps;
  return options;
}

// A smooth, pile-like disparity surface in 80..130.
ImageF Surface(int rows, int cols) {
  ImageF d(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = static_cast<double>(c) / cols, y = static_cast<double>(r) / rows;
      d(r, c) = static_cast<float>(100 + 20 * std::sin(7 * x + 1) * std::cos(5 * y) + 10 * x);
    }
  }
  return d;
}

// Random discs (holes are blobs) plus a sprinkle of single pixels.
Mask RandomBlobs(int rows, int cols, int discs, double max_radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Mask m = Mask::Zero(rows, cols);
  for (int k = 0; k < discs; ++k) {
    const double cr = u(rng) * rows, cc = u(rng) * cols, rad = 1 + u(rng) * max_radius;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        if (std::hypot(r - cr, c - cc) <= rad) m(r, c) = 1;
      }
    }
  }
  for (int k = 0; k < rows * cols / 50; ++k) m(rng() % rows, rng() % cols) = 1;
  return m;
}

// The fixed point by a direct sparse factorisation (the reference), with the same Dirichlet data as FillInvalid.
Eigen::MatrixXd DirectFill(const ImageF& disparity, const Mask& invalid, double b_init) {
  const int rows = static_cast<int>(disparity.rows()), cols = static_cast<int>(disparity.cols());
  Eigen::MatrixXd map = disparity.cast<double>();
  Eigen::MatrixXi index = Eigen::MatrixXi::Constant(rows, cols, -1);
  int n = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const bool border = r == 0 || c == 0 || r == rows - 1 || c == cols - 1;
      if (border || invalid(r, c)) map(r, c) = b_init;
      if (!border && invalid(r, c)) index(r, c) = n++;
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int r = 1; r < rows - 1; ++r) {
    for (int c = 1; c < cols - 1; ++c) {
      const int i = index(r, c);
      if (i < 0) continue;
      entries.emplace_back(i, i, 4.0);
      const int nr[4] = {r - 1, r + 1, r, r}, nc[4] = {c, c, c - 1, c + 1};
      for (int d = 0; d < 4; ++d) {
        const int j = index(nr[d], nc[d]);
        if (j >= 0) {
          entries.emplace_back(i, j, -1.0);
        } else {
          rhs[i] += map(nr[d], nc[d]);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
  const Eigen::VectorXd x = ldlt.solve(rhs);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (index(r, c) >= 0) map(r, c) = x[index(r, c)];
    }
  }
  return map;
}

double MaxAbsDiff(const ImageF& a, const Eigen::MatrixXd& b) { return (a.cast<double>() - b).cwiseAbs().maxCoeff(); }

// max |avg4 − D| over the invalid interior pixels, in double.
double MaxLaplacianResidual(const ImageF& d, const Mask& invalid) {
  double m = 0;
  for (int r = 1; r < d.rows() - 1; ++r) {
    for (int c = 1; c < d.cols() - 1; ++c) {
      if (!invalid(r, c)) continue;
      const double avg = 0.25 * (double(d(r - 1, c)) + d(r + 1, c) + d(r, c - 1) + d(r, c + 1));
      m = std::max(m, std::abs(avg - d(r, c)));
    }
  }
  return m;
}

// A plane with an elliptic hole well inside the image (its rim is valid plane pixels, not the B_init border).
void PlaneWithHole(int rows, int cols, ImageF& plane, Mask& hole) {
  plane.resize(rows, cols);
  hole = Mask::Zero(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      plane(r, c) = static_cast<float>(90 + 0.3 * r - 0.2 * c);
      if (std::pow((r - rows / 2.0) / (0.35 * rows), 2) + std::pow((c - cols / 2.0) / (0.4 * cols), 2) < 1) {
        hole(r, c) = 1;
      }
    }
  }
}

TEST(FillTest, FastFillsPlaneHoleWithPlane) {
  ImageF plane;
  Mask hole;
  PlaneWithHole(120, 160, plane, hole);
  ImageF damaged = plane;
  for (int r = 0; r < plane.rows(); ++r) {
    for (int c = 0; c < plane.cols(); ++c) {
      if (hole(r, c)) damaged(r, c) = std::numeric_limits<float>::quiet_NaN();  // NaN in a hole is fine
    }
  }
  const FillResult result = FillInvalid(damaged, hole, kBInit);
  EXPECT_TRUE(result.converged);
  double err = 0;
  for (int r = 1; r < plane.rows() - 1; ++r) {
    for (int c = 1; c < plane.cols() - 1; ++c) err = std::max(err, double(std::abs(result.filled(r, c) - plane(r, c))));
  }
  // The range of the Dirichlet data is about kBInit − 50; tolerance 1e-4 of it, plus float rounding.
  EXPECT_LT(err, 1e-4 * (kBInit - 50) + 1e-4);
  EXPECT_LE(err, result.error_bound + 1e-4);
}

TEST(FillTest, PaperFillsPlaneHoleWithPlaneWhenRunToConvergence) {
  ImageF plane;
  Mask hole;
  PlaneWithHole(30, 36, plane, hole);
  const FillResult result = FillInvalid(plane, hole, kBInit, Paper(1e-10));
  EXPECT_TRUE(result.converged);
  EXPECT_GT(result.iterations, 100);
  for (int r = 1; r < plane.rows() - 1; ++r) {
    for (int c = 1; c < plane.cols() - 1; ++c) EXPECT_NEAR(result.filled(r, c), plane(r, c), 1e-4);
  }
}

TEST(FillTest, FastAgreesWithConvergedPaperSweepOnRandomMasks) {
  const ImageF d = Surface(30, 40);
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Mask invalid = RandomBlobs(30, 40, 2 + seed, 2 + seed, seed);
    const FillResult paper = FillInvalid(d, invalid, kBInit, Paper(1e-11));
    const FillResult fast = FillInvalid(d, invalid, kBInit);
    ASSERT_TRUE(paper.converged);
    ASSERT_TRUE(fast.converged);
    const double range = kBInit - d.minCoeff();
    EXPECT_LT((fast.filled - paper.filled).cwiseAbs().maxCoeff(), 1e-4 * range) << "seed " << seed;
  }
}

TEST(FillTest, FastMatchesDirectSolveOnRandomMasks) {
  const ImageF d = Surface(150, 200);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Mask invalid = RandomBlobs(150, 200, 10 * seed, 25, 100 + seed);
    const FillResult fast = FillInvalid(d, invalid, kBInit);
    ASSERT_TRUE(fast.converged);
    const double err = MaxAbsDiff(fast.filled, DirectFill(d, invalid, kBInit));
    EXPECT_LT(err, 1e-3 * (kBInit - d.minCoeff())) << "seed " << seed;
    EXPECT_LE(err, fast.error_bound + 1e-4) << "seed " << seed;
  }
}

TEST(FillTest, FastErrorBoundHoldsWhenStoppedEarly) {
  // Dense, merged blobs and a loose tolerance: CG stops after a few iterations, far from the fixed point, and the
  // reported bound must still hold (it is what the stop test trusts).
  const ImageF d = Surface(120, 160);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Mask invalid = RandomBlobs(120, 160, 40, 14, 200 + seed);
    for (const double tolerance : {3e-2, 3e-3}) {
      FillOptions options;
      options.tolerance = tolerance;
      const FillResult fast = FillInvalid(d, invalid, kBInit, options);
      ASSERT_TRUE(fast.converged);
      const double err = MaxAbsDiff(fast.filled, DirectFill(d, invalid, kBInit));
      EXPECT_LE(err, fast.error_bound + 1e-4) << "seed " << seed << ", tolerance " << tolerance;
      EXPECT_LE(fast.error_bound, tolerance * (kBInit - d.minCoeff())) << "seed " << seed;
    }
  }
}

TEST(FillTest, FastErrorBoundHoldsOnHolesThatMergeBelow) {
  // A comb whose teeth are separate runs of pixels until its back joins them, beside holes that touch only
  // diagonally (separate holes): the bound holds, stopped early, for the fast fill and the sweep. (The bound is so
  // pessimistic on thin shapes that this does not tell a wrong hole labelling apart; fill.cpp's labelling was
  // checked against the flood fill it replaced.)
  const int rows = 90, cols = 120;
  const ImageF d = Surface(rows, cols);
  Mask invalid = Mask::Zero(rows, cols);
  for (int r = 5; r < 60; ++r) {
    for (int c = 5; c < 100; c += 6) invalid(r, c) = invalid(r, c + 1) = invalid(r, c + 2) = 1;  // the teeth
  }
  for (int c = 5; c < 103; ++c) invalid(60, c) = invalid(61, c) = 1;  // the comb's back, joining them
  for (int k = 0; k < 20; ++k) invalid(65 + k, 5 + k) = 1;            // a diagonal: 20 one-pixel holes
  const Eigen::MatrixXd fixed_point = DirectFill(d, invalid, kBInit);
  for (const int max_iterations : {1, 2, 4}) {
    FillOptions options;
    options.max_iterations = max_iterations;
    const FillResult fast = FillInvalid(d, invalid, kBInit, options);
    EXPECT_LE(MaxAbsDiff(fast.filled, fixed_point), fast.error_bound + 1e-4) << max_iterations << " iterations";
  }
  for (const int sweeps : {20, 200}) {
    const FillResult paper = FillInvalid(d, invalid, kBInit, Paper(1e-9, sweeps));
    EXPECT_LE(MaxAbsDiff(paper.filled, fixed_point), paper.error_bound + 1e-4) << sweeps << " sweeps";
  }
}

TEST(FillTest, ErrorBoundHoldsAndIsNearlyTightOnALongStrip) {
  // A strip 6 pixels high and 150 long, part-way through the sweep: the error is its slowest mode across the strip,
  // where the bound 2 h² · max |avg4 − D| (h = 3.5, half the height with the rim) is within ~25 % of the truth.
  const int rows = 40, cols = 200;
  const ImageF d = Surface(rows, cols);
  Mask invalid = Mask::Zero(rows, cols);
  for (int r = 17; r < 23; ++r) {
    for (int c = 25; c < 175; ++c) invalid(r, c) = 1;
  }
  const Eigen::MatrixXd fixed_point = DirectFill(d, invalid, kBInit);
  for (const int sweeps : {30, 60}) {
    const FillResult paper = FillInvalid(d, invalid, kBInit, Paper(1e-12, sweeps));
    const double err = MaxAbsDiff(paper.filled, fixed_point);
    EXPECT_LE(err, paper.error_bound) << sweeps << " sweeps";
    EXPECT_GT(err, 0.5 * paper.error_bound) << sweeps << " sweeps";
  }
}

TEST(FillTest, FastReachesFixedPointOnOneHugeHole) {
  // A hole over the whole interior but a few valid pixels: the Jacobi sweep's worst case.
  const int rows = 150, cols = 200;
  const ImageF d = Surface(rows, cols);
  Mask invalid = Mask::Ones(rows, cols);
  for (int r = 30; r < rows; r += 60) {
    for (int c = 40; c < cols; c += 70) invalid(r, c) = 0;
  }
  const FillResult fast = FillInvalid(d, invalid, kBInit);
  ASSERT_TRUE(fast.converged);
  EXPECT_LT(fast.iterations, 40);
  const double range = kBInit - d.minCoeff();
  // The discrete Laplacian vanishes up to float rounding of the output...
  EXPECT_LT(MaxLaplacianResidual(fast.filled, invalid), 2e-5);
  // ... and the map is the fixed point.
  EXPECT_LT(MaxAbsDiff(fast.filled, DirectFill(d, invalid, kBInit)), 1e-3 * range);
  // The paper's stop test, met long before the fixed point (one thread: thousands of short sweeps).
  SetNumThreads(1);
  const FillResult paper = FillInvalid(d, invalid, kBInit, Paper(1e-3));
  SetNumThreads(0);
  EXPECT_TRUE(paper.converged);
  EXPECT_GT((paper.filled - fast.filled).cwiseAbs().maxCoeff(), 10 * 1e-3 * range);
}

TEST(FillTest, BorderIsBInitAndValidPixelsUntouched) {
  const ImageF d = Surface(50, 70);
  const Mask invalid = RandomBlobs(50, 70, 8, 6, 7);
  for (const FillMethod method : {FillMethod::kFast, FillMethod::kPaper}) {
    FillOptions options;
    options.method = method;
    const FillResult result = FillInvalid(d, invalid, kBInit, options);
    for (int r = 0; r < d.rows(); ++r) {
      for (int c = 0; c < d.cols(); ++c) {
        const bool border = r == 0 || c == 0 || r == d.rows() - 1 || c == d.cols() - 1;
        if (border) {
          EXPECT_EQ(result.filled(r, c), float(kBInit));
        } else if (!invalid(r, c)) {
          EXPECT_EQ(result.filled(r, c), d(r, c));
        } else {
          EXPECT_TRUE(std::isfinite(result.filled(r, c)));
        }
      }
    }
  }
}

TEST(FillTest, NoHoleReturnsTheMapWithItsBorder) {
  const ImageF d = Surface(10, 12);
  const FillResult result = FillInvalid(d, Mask::Zero(10, 12), kBInit);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.filled(0, 5), float(kBInit));
  EXPECT_EQ(result.filled(5, 5), d(5, 5));
  // An all-invalid map: everything becomes B_init.
  const FillResult all = FillInvalid(d, Mask::Ones(10, 12), kBInit);
  EXPECT_LT((all.filled.array() - float(kBInit)).abs().maxCoeff(), 1e-4);
}

TEST(FillTest, SameOutputForOneAndTwoThreads) {
  // Big enough that the paper sweep forks (the fast solve forks from 500,000 unknowns: the next test).
  const ImageF d = Surface(300, 400);
  const Mask invalid = RandomBlobs(300, 400, 60, 30, 11);
  ImageF fast[2], paper[2];
  for (int t = 0; t < 2; ++t) {
    SetNumThreads(t + 1);
    fast[t] = FillInvalid(d, invalid, kBInit).filled;
    paper[t] = FillInvalid(d, invalid, kBInit, Paper(1e-3, 300)).filled;
  }
  SetNumThreads(0);
  EXPECT_TRUE(fast[0] == fast[1]);
  EXPECT_TRUE(paper[0] == paper[1]);
}

TEST(FillTest, SameOutputForOneAndTwoThreadsOnALargeSolve) {
  // Over 500,000 unknowns: the fast solve forks (smaller ones run on one thread).
  const int rows = 720, cols = 720;
  const ImageF d = Surface(rows, cols);
  Mask invalid = Mask::Ones(rows, cols);
  for (int r = 40; r < rows; r += 90) {
    for (int c = 50; c < cols; c += 110) invalid(r, c) = 0;
  }
  FillResult fast[2];
  for (int t = 0; t < 2; ++t) {
    SetNumThreads(t + 1);
    fast[t] = FillInvalid(d, invalid, kBInit);
  }
  SetNumThreads(0);
  ASSERT_TRUE(fast[0].converged);
  EXPECT_EQ(fast[0].iterations, fast[1].iterations);
  EXPECT_TRUE(fast[0].filled == fast[1].filled);
  EXPECT_LE(fast[0].error_bound, 5e-4 * (kBInit - d.minCoeff()));
}

#define EXPECT_INPUT_ERROR(statement, pattern)                                       \
  do {                                                                               \
    try {                                                                            \
      statement;                                                                     \
      ADD_FAILURE() << "no InputError from " #statement;                             \
    } catch (const InputError& e) {                                                  \
      EXPECT_NE(std::string(e.what()).find(pattern), std::string::npos) << e.what(); \
    }                                                                                \
  } while (0)

TEST(FillTest, BadInputThrowsInputError) {
  const ImageF d = Surface(10, 12);
  const Mask m = Mask::Zero(10, 12);
  auto with = [](auto change) {
    FillOptions options;
    change(options);
    return options;
  };
  EXPECT_INPUT_ERROR(FillInvalid(ImageF(), Mask(), kBInit), "disparity");
  EXPECT_INPUT_ERROR(FillInvalid(d, Mask::Zero(12, 10), kBInit), "invalid");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, std::nan("")), "b_init");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, std::numeric_limits<double>::infinity()), "b_init");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.dx = 0; })), "dx");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.dx = 1; })), "dx");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.dx = std::nan(""); })), "dx");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.thres_stop = 0; })), "thres_stop");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.thres_stop = -1; })), "thres_stop");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.tolerance = 0; })), "tolerance");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.max_sweeps = 0; })), "max_sweeps");
  EXPECT_INPUT_ERROR(FillInvalid(d, m, kBInit, with([](FillOptions& o) { o.max_iterations = 0; })), "max_iterations");
  ImageF nan_valid = d;
  nan_valid(4, 5) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_INPUT_ERROR(FillInvalid(nan_valid, m, kBInit), "row 4, column 5");
  Mask nan_marked = m;
  nan_marked(4, 5) = 1;
  EXPECT_NO_THROW(FillInvalid(nan_valid, nan_marked, kBInit));
}

}  // namespace
}  // namespace bestpick::perception
