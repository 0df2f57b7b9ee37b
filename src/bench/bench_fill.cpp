// The hole fill: the paper's literal Iterative Averaging sweep (THRES_stop 1e-3, Δx 0.5, as the
// paper stops it) beside the fast multigrid-CG solver in the same run, on 640 × 480 synthetic pile disparities with
// blob holes, and each one's distance from the fixed point (a reference solve at a 1e-9 error bound).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "bench.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/perception/fill.hpp"

namespace bestpick::bench {
namespace {

using perception::FillInvalid;
using perception::FillMethod;
using perception::FillOptions;
using perception::FillResult;
using perception::ImageF;
using perception::Mask;

constexpr double kBInit = 145;  // above the pile's top: the conservative border of the paper

// A pile-like disparity: a bin floor at 80 px with 40 bumps (parts) on it, disparities up to ~140.
ImageF PileSurface(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  ImageF d = ImageF::Constant(rows, cols, 80.0f);
  const double scale = cols / 640.0;
  for (int k = 0; k < 40; ++k) {
    const double cr = u(rng) * rows, cc = u(rng) * cols, s = (15 + 35 * u(rng)) * scale, h = 10 + 25 * u(rng);
    const int r0 = std::max(0, int(cr - 4 * s)), r1 = std::min(rows, int(cr + 4 * s));
    const int c0 = std::max(0, int(cc - 4 * s)), c1 = std::min(cols, int(cc + 4 * s));
    for (int r = r0; r < r1; ++r) {
      for (int c = c0; c < c1; ++c) {
        d(r, c) += static_cast<float>(h * std::exp(-((r - cr) * (r - cr) + (c - cc) * (c - cc)) / (2 * s * s)));
      }
    }
  }
  return d;
}

// Marks an ellipse; returns the pixels newly marked.
long AddEllipse(Mask& m, double cr, double cc, double a, double b) {
  const int rows = static_cast<int>(m.rows()), cols = static_cast<int>(m.cols());
  long added = 0;
  for (int r = std::max(0, int(cr - b)); r < std::min(rows, int(cr + b) + 1); ++r) {
    for (int c = std::max(0, int(cc - a)); c < std::min(cols, int(cc + a) + 1); ++c) {
      if (m(r, c) || std::pow((c - cc) / a, 2) + std::pow((r - cr) / b, 2) > 1) continue;
      m(r, c) = 1;
      ++added;
    }
  }
  return added;
}

// Random elliptic blobs (radii 2–40 px at 640 wide) until `fraction` of the pixels are invalid (real holes are
// blobs: shadows, specular patches, texture-less faces).
Mask BlobHoles(int rows, int cols, double fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Mask m = Mask::Zero(rows, cols);
  const double scale = cols / 640.0;
  for (long marked = 0; marked < fraction * rows * cols;) {
    const double a = (2 + 38 * std::pow(u(rng), 2)) * scale, b = a * (0.4 + 0.6 * u(rng));
    marked += AddEllipse(m, u(rng) * rows, u(rng) * cols, a, b);
  }
  return m;
}

// One hole of ~35 % of the image (a dark region) and small blobs to 42 %.
Mask LargeHole(int rows, int cols, unsigned seed) {
  Mask m = Mask::Zero(rows, cols);
  long marked = AddEllipse(m, 0.55 * rows, 0.45 * cols, 0.36 * cols, 0.37 * rows);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  while (marked < 0.42 * rows * cols) {
    marked += AddEllipse(m, u(rng) * rows, u(rng) * cols, 2 + 10 * u(rng), 2 + 8 * u(rng));
  }
  return m;
}

double MaxDistance(const ImageF& a, const ImageF& b) { return (a - b).cwiseAbs().maxCoeff(); }

double PeakRssMb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb / 1024;
    }
  }
  return 0;
}

void BenchFill(const BenchOptions& options) {
  const int rows = 480, cols = 640;
  const int paper_cap = options.quick ? 2000 : 1000000;
  const int repeats = options.quick ? 3 : 7;
  PrintLine("hole fill 640 x 480, b_init 145, paper: dx 0.5, thres_stop 1e-3" +
            std::string(options.quick ? " (--quick: capped at 2000 sweeps, far from its own stop)" : ""));
  FillOptions fast;
  FillOptions reference;
  reference.tolerance = 1e-9;
  FillOptions paper;
  paper.method = FillMethod::kPaper;
  paper.max_sweeps = paper_cap;

  struct Case {
    const char* name;
    Mask holes;
  };
  const Case cases[] = {{"25 % blobs", BlobHoles(rows, cols, 0.25, 1)},
                        {"45 % blobs", BlobHoles(rows, cols, 0.45, 2)},
                        {"one large hole, 42 %", LargeHole(rows, cols, 3)}};
  const ImageF disparity = PileSurface(rows, cols, 7);
  for (const Case& c : cases) {
    const FillResult ref = FillInvalid(disparity, c.holes, kBInit, reference);
    FillResult paper_result, fast_result;
    const double t_paper = MedianSeconds([&] { paper_result = FillInvalid(disparity, c.holes, kBInit, paper); }, 1);
    const double t_fast = MedianSeconds([&] { fast_result = FillInvalid(disparity, c.holes, kBInit, fast); }, repeats);
    const double range = kBInit - disparity.minCoeff();
    PrintRow(std::string("fill ") + c.name + ": paper sweep", t_paper,
             Format("%.0f sweeps, %.3g px from the fixed point", paper_result.iterations,
                    MaxDistance(paper_result.filled, ref.filled)) +
                 (paper_result.converged ? "" : " (capped)"));
    PrintRow(std::string("fill ") + c.name + ": fast (multigrid CG)", t_fast,
             Format("%.0f iterations, %.2g px from the fixed point (bound %.2g), ", fast_result.iterations,
                    MaxDistance(fast_result.filled, ref.filled), fast_result.error_bound) +
                 Format("%.0fx faster, range %.0f px", t_paper / t_fast, range));
    // The load check: the sweep's first kProbe sweeps on one thread, scaled to its full count. On a quiet 2-core
    // machine the 2-thread sweep takes about half of it; on a busy one its per-sweep barrier costs far more (a
    // thread waits for a core), which the single-threaded fast fill does not pay, and the ratio above grows.
    constexpr int kProbe = 500;
    FillOptions probe = paper;
    probe.max_sweeps = std::min(kProbe, paper_result.iterations);
    SetNumThreads(1);
    const double t_probe = MedianSeconds([&] { FillInvalid(disparity, c.holes, kBInit, probe); }, 1) *
                           paper_result.iterations / probe.max_sweeps;
    SetNumThreads(0);
    PrintRow(std::string("fill ") + c.name + ": paper sweep, 1 thread", t_probe,
             Format("its first %.0f sweeps, scaled; the fast fill is %.0fx faster than half of it; the 2-thread "
                    "sweep took %.2fx as long",
                    probe.max_sweeps, 0.5 * t_probe / t_fast, t_paper / t_probe));
  }

  // Threads: the fast fill on 1 thread (the same bits; below 500,000 unknowns it runs on one thread anyway).
  const Mask holes = BlobHoles(rows, cols, 0.45, 2);
  SetNumThreads(1);
  const double t1 = MedianSeconds([&] { FillInvalid(disparity, holes, kBInit, fast); }, repeats);
  SetNumThreads(0);
  PrintRow("fill 45 % blobs: fast, 1 thread", t1, "one thread below 500,000 unknowns, whatever the setting");

  // A full-resolution industrial map (2064 × 1544, a BOP-style depth map), 40 % blob holes.
  const ImageF big = PileSurface(1544, 2064, 9);
  const Mask big_holes = BlobHoles(1544, 2064, 0.40, 4);
  const double rss_before = PeakRssMb();
  FillResult big_result;
  const double t_big =
      MedianSeconds([&] { big_result = FillInvalid(big, big_holes, kBInit, fast); }, options.quick ? 1 : 3);
  PrintRow("fill 2064 x 1544, 40 % blobs: fast", t_big,
           Format("%.0f iterations, error bound %.2g px, peak RSS +%.0f MB", big_result.iterations,
                  big_result.error_bound, PeakRssMb() - rss_before));
}

}  // namespace

BESTPICK_BENCHMARK("fill", BenchFill);

}  // namespace bestpick::bench
