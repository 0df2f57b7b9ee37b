// The epsilon quality (see docs/design-decisions.md, "The epsilon quality's fast path"; its timings:
// docs/performance.md, "The epsilon quality"): the fast expanding polytope beside the full qhull hull, on the same
// sets in the same run, with the largest relative difference of q between them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bestpick/quality/epsilon.hpp"

namespace bestpick::bench {
namespace {

using quality::ContactMatrix;

struct ContactSet {
  ContactMatrix points, normals;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double rho = 1;
};

// A parallel-jaw grasp of the box [-a, a] across its ±x faces: n/2 contacts per finger pad, scattered over a
// 20 mm × 20 mm patch, with normals tilted by up to `tilt` (a meshed, slightly curved face).
ContactSet BoxPinch(int n, double tilt, std::mt19937& rng) {
  const Eigen::Vector3d a(0.03, 0.025, 0.05);
  std::uniform_real_distribution<double> patch(-0.01, 0.01), wobble(-tilt, tilt);
  ContactSet s{ContactMatrix(n, 3), ContactMatrix(n, 3), Eigen::Vector3d(0.001, -0.002, 0.004), a.norm()};
  for (int i = 0; i < n; ++i) {
    const double side = i < n / 2 ? 1.0 : -1.0;
    s.points.row(i) << side * a.x(), patch(rng), patch(rng);
    s.normals.row(i) << side, wobble(rng), wobble(rng);
  }
  return s;
}

// A cylinder (radius 15 mm, axis z) pinched across a diameter: the contacts lie on the two lines of the section in
// the finger pads (collinear per finger), normals radial with a small tilt.
ContactSet CylinderPinch(int n, std::mt19937& rng) {
  const double radius = 0.015, length = 0.08;
  std::uniform_real_distribution<double> along(-0.012, 0.012), angle(-0.05, 0.05);
  ContactSet s{ContactMatrix(n, 3), ContactMatrix(n, 3), Eigen::Vector3d(0, 0, 0.003), std::hypot(radius, length / 2)};
  for (int i = 0; i < n; ++i) {
    const double theta = (i < n / 2 ? 0.0 : M_PI) + angle(rng);
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0);
    s.points.row(i) = (radius * radial + Eigen::Vector3d(0, 0, along(rng))).transpose();
    s.normals.row(i) = radial.transpose();
  }
  return s;
}

// Random contacts on a sphere (radius 40 mm) with their normals: mostly force-closed for many contacts.
ContactSet SphereContacts(int n, std::mt19937& rng) {
  std::normal_distribution<double> gauss;
  ContactSet s{ContactMatrix(n, 3), ContactMatrix(n, 3), Eigen::Vector3d(0.002, 0.001, -0.003), 0.045};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    s.points.row(i) = 0.04 * d.transpose();
    s.normals.row(i) = d.transpose();
  }
  return s;
}

// Random contacts on one half of a sphere (all normals with z > 0): never force-closed.
ContactSet OneSided(int n, std::mt19937& rng) {
  ContactSet s = SphereContacts(n, rng);
  for (int i = 0; i < n; ++i) {
    s.normals(i, 2) = std::abs(s.normals(i, 2)) + 0.1;
    s.normals.row(i).normalize();
    s.points.row(i) = 0.04 * s.normals.row(i);
  }
  return s;
}

void BenchQuality(const BenchOptions& options) {
  std::mt19937 rng(7);
  const int fast_repeats = options.quick ? 3 : 15;
  const int qhull_repeats = options.quick ? 1 : 3;
  quality::EpsilonOptions fast;
  quality::EpsilonOptions qhull;
  qhull.method = quality::EpsilonMethod::kQhull;
  quality::EpsilonEvaluator evaluator;
  double worst_difference = 0;
  long total_not_closed = 0, total_settled = 0;
  PrintLine("sets per size: 4 box pinches, 2 cylinder pinches, 3 random sphere sets, 1 one-sided set; 8 edges, mu 0.5");
  for (const int n : {2, 4, 6, 10, 16, 20}) {
    std::vector<ContactSet> sets;
    for (int k = 0; k < 4; ++k) sets.push_back(BoxPinch(n, k == 0 ? 0.0 : 0.05, rng));
    for (int k = 0; k < 2; ++k) sets.push_back(CylinderPinch(n, rng));
    for (int k = 0; k < 3; ++k) sets.push_back(SphereContacts(n, rng));
    sets.push_back(OneSided(n, rng));

    std::vector<double> q_fast(sets.size()), q_qhull(sets.size());
    const double t_qhull =
        MedianSeconds(
            [&] {
              for (size_t i = 0; i < sets.size(); ++i)
                q_qhull[i] = evaluator.Evaluate(sets[i].points, sets[i].normals, sets[i].center, sets[i].rho, qhull);
            },
            qhull_repeats) /
        sets.size();
    evaluator.ResetStats();
    const double t_fast =
        MedianSeconds(
            [&] {
              for (size_t i = 0; i < sets.size(); ++i)
                q_fast[i] = evaluator.Evaluate(sets[i].points, sets[i].normals, sets[i].center, sets[i].rho, fast);
            },
            fast_repeats) /
        sets.size();
    const quality::EpsilonStats stats = evaluator.stats();

    int closed = 0, not_closed = 0, disagree = 0;
    double difference = 0;
    for (size_t i = 0; i < sets.size(); ++i) {
      if (q_qhull[i] > 0)
        ++closed;
      else
        ++not_closed;
      if ((q_qhull[i] > 0) != (q_fast[i] > 0)) {
        ++disagree;
      } else if (q_qhull[i] > 0) {
        difference = std::max(difference, std::abs(q_fast[i] - q_qhull[i]) / q_qhull[i]);
      }
    }
    worst_difference = std::max(worst_difference, difference);
    // Per repetition, the non-closed sets settled by the rank test or a separating direction (no hull at all).
    const long settled = (stats.rank_deficient + stats.separated + stats.too_few) / fast_repeats;
    total_not_closed += not_closed;
    total_settled += settled;
    char note[200];
    std::snprintf(note, sizeof(note), "%d closed, %d not", closed, not_closed);
    const std::string size = std::to_string(n) + " contacts (" + std::to_string(8 * n) + " wrenches)";
    PrintRow("qhull full hull, " + size, t_qhull, note);
    std::snprintf(note, sizeof(note),
                  "x%.1f faster, max rel diff %.1e, %d sign disagreements, %ld/%d non-closed "
                  "settled before any hull, %.1f points/polytope, %ld fallbacks",
                  t_qhull / t_fast, difference, disagree, settled, not_closed,
                  stats.polytopes ? double(stats.polytope_points) / stats.polytopes : 0.0,
                  stats.fallbacks / fast_repeats);
    PrintRow("fast expanding polytope, " + size, t_fast, note);
  }
  char line[200];
  std::snprintf(line, sizeof(line),
                "epsilon: max relative difference fast vs qhull %.2e; %ld of %ld non-closed sets "
                "settled before any hull",
                worst_difference, total_settled, total_not_closed);
  PrintLine(line);
}

BESTPICK_BENCHMARK("quality", BenchQuality);

}  // namespace
}  // namespace bestpick::bench
