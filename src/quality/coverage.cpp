#include "bestpick/quality/coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>

#include "bestpick/core/error.hpp"
#include "core/short_number_internal.hpp"

namespace bestpick::quality {

namespace {

constexpr int kMinSamples = 100;
constexpr int kMaxSamples = 10'000'000;
constexpr double kMinRegionFraction = 0.02;
constexpr double kAutoDistanceFraction = 0.1;  // of the bounding-box diagonal
constexpr int kMaxGridCells = 1 << 21;

// Area-uniform, deterministic surface samples (the scheme documented with ComputeCoverage()).
std::vector<Eigen::Vector3d> SampleSurface(const mesh::TriangleMesh& part, int count, double area) {
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(count);
  const double per_area = count / area;
  const double golden = 0.6180339887498949;  // (√5 − 1) / 2: the Fibonacci lattice's second coordinate
  double cumulative = 0;
  long long before = 0;  // samples given to the triangles so far: round(cumulative area × per_area)
  for (int f = 0; f < part.num_faces(); ++f) {
    cumulative += part.face_area(f);
    // The last triangle takes what rounding of the running sum left: exactly `count` in all.
    const long long upto =
        f + 1 == part.num_faces() ? count : std::min<long long>(count, std::llround(cumulative * per_area));
    const int n = static_cast<int>(upto - before);
    before = upto;
    const Eigen::Vector3d a = part.corner(f, 0), b = part.corner(f, 1), c = part.corner(f, 2);
    for (int k = 0; k < n; ++k) {
      // A Fibonacci lattice in the unit square, mapped to the triangle by the area-preserving square-root warp.
      const double u = (k + 0.5) / n;
      const double v = std::fmod((k + 0.5) * golden, 1.0);
      const double r = std::sqrt(u);
      samples.push_back((1 - r) * a + r * (1 - v) * b + r * v * c);
    }
  }
  return samples;
}

struct Grip {
  Eigen::Vector3d a, ab;  // the segment a → a + ab
  double length2 = 0;
};

Grip GripOf(const Grasp& grasp) {
  const Eigen::Vector3d centre = grasp.X_PG.translation();
  const Eigen::Vector3d x = grasp.X_PG.linear().col(0);
  Eigen::Vector3d sum[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int n[2] = {0, 0};
  for (Eigen::Index i = 0; i < grasp.points.rows(); ++i) {
    const Eigen::Vector3d p = grasp.points.row(i).transpose();
    const int side = (p - centre).dot(x) >= 0 ? 0 : 1;
    sum[side] += p;
    ++n[side];
  }
  const Eigen::Vector3d plus = n[0] ? Eigen::Vector3d(sum[0] / n[0]) : centre;
  const Eigen::Vector3d minus = n[1] ? Eigen::Vector3d(sum[1] / n[1]) : centre;
  Grip grip;
  grip.a = minus;
  grip.ab = plus - minus;
  grip.length2 = grip.ab.squaredNorm();
  return grip;
}

double SquaredDistance(const Eigen::Vector3d& p, const Grip& grip) {
  const Eigen::Vector3d ap = p - grip.a;
  const double t = grip.length2 > 0 ? std::clamp(ap.dot(grip.ab) / grip.length2, 0.0, 1.0) : 0.0;
  return (ap - t * grip.ab).squaredNorm();
}

// A dense uniform grid over a box, its cells `cell` wide (widened when there would be too many).
class UniformGrid {
 public:
  UniformGrid(const Eigen::AlignedBox3d& box, double cell) : origin_(box.min()), cell_(cell) {
    const Eigen::Vector3d extent = box.sizes();
    while (true) {
      double cells = 1;
      for (int k = 0; k < 3; ++k) {
        dims_[k] = std::max(1, static_cast<int>(std::ceil(extent(k) / cell_)));
        cells *= dims_[k];
      }
      if (cells <= kMaxGridCells) break;
      cell_ *= 1.25;
    }
  }
  int num_cells() const { return dims_[0] * dims_[1] * dims_[2]; }
  int Coordinate(double value, int axis) const {
    // Clamped as a double: a far grip end must not overflow the int.
    return static_cast<int>(std::clamp(std::floor((value - origin_(axis)) / cell_), 0.0, dims_[axis] - 1.0));
  }
  int Index(int x, int y, int z) const { return (z * dims_[1] + y) * dims_[0] + x; }
  int IndexOf(const Eigen::Vector3d& p) const {
    return Index(Coordinate(p.x(), 0), Coordinate(p.y(), 1), Coordinate(p.z(), 2));
  }
  /// The cells [first, last] per axis that the box [lo, hi] meets (clamped to the grid).
  void Range(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::array<int, 3>& first,
             std::array<int, 3>& last) const {
    for (int k = 0; k < 3; ++k) {
      first[k] = Coordinate(lo(k), k);
      last[k] = Coordinate(hi(k), k);
    }
  }

  /// Buckets the points: the indices of the points in cell c are order[start[c] .. start[c + 1]), ascending.
  void Bucket(const std::vector<Eigen::Vector3d>& points, std::vector<int>& start, std::vector<int>& order) const {
    start.assign(num_cells() + 1, 0);
    std::vector<int> cell_of(points.size());
    for (size_t i = 0; i < points.size(); ++i) ++start[(cell_of[i] = IndexOf(points[i])) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    order.resize(points.size());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < points.size(); ++i) order[fill[cell_of[i]]++] = static_cast<int>(i);
  }

 private:
  Eigen::Vector3d origin_;
  double cell_;
  std::array<int, 3> dims_;
};

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Marks the samples within D of some grip. Each grip visits the grid cells its D-neighbourhood box meets and tests
// the samples there that are still uncovered; a covered sample leaves its cell's live list, so a dense set costs
// little more than a walk over cells. The result does not depend on the order of the grasps.
std::vector<char> CoveredSamples(const std::vector<Eigen::Vector3d>& samples, const Eigen::AlignedBox3d& box,
                                 const std::vector<Grasp>& grasps, double D) {
  const double D2 = D * D;
  const UniformGrid grid(box, D);
  std::vector<int> start, slots;
  grid.Bucket(samples, start, slots);
  std::vector<int> live(grid.num_cells());
  for (int c = 0; c < grid.num_cells(); ++c) live[c] = start[c + 1] - start[c];
  std::vector<char> covered(samples.size(), 0);
  size_t remaining = samples.size();
  for (const Grasp& grasp : grasps) {
    if (remaining == 0) break;
    const Grip grip = GripOf(grasp);
    const Eigen::Vector3d b = grip.a + grip.ab;
    const Eigen::Vector3d lo = grip.a.cwiseMin(b) - Eigen::Vector3d::Constant(D);
    const Eigen::Vector3d hi = grip.a.cwiseMax(b) + Eigen::Vector3d::Constant(D);
    if ((hi.array() < box.min().array()).any() || (lo.array() > box.max().array()).any()) continue;
    std::array<int, 3> first, last;
    grid.Range(lo, hi, first, last);
    for (int z = first[2]; z <= last[2]; ++z)
      for (int y = first[1]; y <= last[1]; ++y)
        for (int x = first[0]; x <= last[0]; ++x) {
          const int c = grid.Index(x, y, z);
          int* slot = slots.data() + start[c];
          for (int k = 0; k < live[c];) {
            if (SquaredDistance(samples[slot[k]], grip) <= D2) {
              covered[slot[k]] = 1;
              slot[k] = slot[--live[c]];
              --remaining;
            } else {
              ++k;
            }
          }
        }
  }
  return covered;
}

// Single-linkage regions of the uncovered samples, largest first, those of at least kMinRegionFraction. Samples in
// one cell of side link / √3 are closer than `link` to each other, so a cell is linked within itself; two cells (at
// most 2 apart per axis) are linked when any pair of their samples is. Union-find over samples with the smaller
// index as the root, so a region's root is its first sample.
std::vector<UncoveredRegion> UncoveredRegions(const std::vector<Eigen::Vector3d>& samples,
                                              const std::vector<char>& covered, const Eigen::AlignedBox3d& box,
                                              double link) {
  const int count = static_cast<int>(samples.size());
  const double link2 = link * link, cell = link / std::sqrt(3.0);
  using Key = std::array<std::int64_t, 3>;
  std::vector<std::pair<Key, int>> keyed;  // (cell, sample), sorted
  for (int s = 0; s < count; ++s) {
    if (covered[s]) continue;
    Key key;
    for (int k = 0; k < 3; ++k) key[k] = static_cast<std::int64_t>(std::floor((samples[s](k) - box.min()(k)) / cell));
    keyed.emplace_back(key, s);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Key> run_keys;  // the occupied cells, sorted, and where their samples start in `keyed`
  std::vector<int> run_start;
  for (size_t i = 0; i < keyed.size(); ++i)
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      run_keys.push_back(keyed[i].first);
      run_start.push_back(static_cast<int>(i));
    }
  run_start.push_back(static_cast<int>(keyed.size()));

  std::vector<int> parent(count);
  std::iota(parent.begin(), parent.end(), 0);
  auto unite = [&parent](int a, int b) {
    a = Find(parent, a);
    b = Find(parent, b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  auto link_cells = [&](int r, int q) {
    if (Find(parent, keyed[run_start[r]].second) == Find(parent, keyed[run_start[q]].second)) return;
    for (int i = run_start[r]; i < run_start[r + 1]; ++i)
      for (int j = run_start[q]; j < run_start[q + 1]; ++j)
        if ((samples[keyed[i].second] - samples[keyed[j].second]).squaredNorm() < link2) {
          unite(keyed[i].second, keyed[j].second);
          return;
        }
  };
  const int num_runs = static_cast<int>(run_keys.size());
  for (int r = 0; r < num_runs; ++r) {
    for (int i = run_start[r] + 1; i < run_start[r + 1]; ++i) unite(keyed[run_start[r]].second, keyed[i].second);
    // The cells after this one within 2 per axis: one search per (x, y) column, then a walk along z.
    const Key& here = run_keys[r];
    for (int dx = 0; dx <= 2; ++dx)
      for (int dy = dx == 0 ? 0 : -2; dy <= 2; ++dy) {
        const Key from{here[0] + dx, here[1] + dy, here[2] + (dx == 0 && dy == 0 ? 1 : -2)};
        for (auto it = std::lower_bound(run_keys.begin(), run_keys.end(), from);
             it != run_keys.end() && (*it)[0] == from[0] && (*it)[1] == from[1] && (*it)[2] <= here[2] + 2; ++it)
          link_cells(r, static_cast<int>(it - run_keys.begin()));
      }
  }

  struct Accumulator {
    int n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::AlignedBox3d bounds;
  };
  std::vector<int> region_of(count, -1);
  std::vector<Accumulator> regions;  // in order of their first sample
  for (int s = 0; s < count; ++s) {
    if (covered[s]) continue;
    const int root = Find(parent, s);  // root <= s: met first at the root itself
    if (region_of[root] < 0) {
      region_of[root] = static_cast<int>(regions.size());
      regions.emplace_back();
    }
    Accumulator& r = regions[region_of[root]];
    ++r.n;
    r.sum += samples[s];
    r.bounds.extend(samples[s]);
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const Accumulator& a, const Accumulator& b) { return a.n > b.n; });  // ties: first sample
  std::vector<UncoveredRegion> out;
  for (const Accumulator& r : regions) {
    if (r.n < kMinRegionFraction * count) break;
    out.push_back({static_cast<double>(r.n) / count, r.sum / r.n, r.bounds});
  }
  return out;
}

}  // namespace

Coverage ComputeCoverage(const mesh::TriangleMesh& part, const std::vector<Grasp>& grasps,
                         const CoverageOptions& options) {
  if (!(std::isfinite(options.distance) && options.distance >= 0))
    throw InputError("coverage: the distance D must be finite and > 0 [m] (or 0 for 10 % of the part's size), got " +
                     bestpick::internal::ShortNumber(options.distance));
  if (options.samples < kMinSamples || options.samples > kMaxSamples)
    throw InputError("coverage: the number of samples must be in [100, 10000000], got " +
                     std::to_string(options.samples));
  const double area = part.surface_area();
  if (!(area > 0)) throw InputError("coverage: the part has no surface area, expected a mesh with triangles");
  for (size_t g = 0; g < grasps.size(); ++g)
    if (!grasps[g].X_PG.matrix().allFinite() || !grasps[g].points.allFinite())
      throw InputError("coverage: grasp " + std::to_string(g) + " (id " + std::to_string(grasps[g].id) +
                       ") has a pose or contact points that are not finite");

  Coverage result;
  result.num_grasps = static_cast<int>(grasps.size());
  result.distance = options.distance > 0 ? options.distance : kAutoDistanceFraction * part.bounds().diagonal().norm();
  const std::vector<Eigen::Vector3d> samples = SampleSurface(part, options.samples, area);
  Eigen::AlignedBox3d box;
  for (const auto& s : samples) box.extend(s);
  const std::vector<char> covered = CoveredSamples(samples, box, grasps, result.distance);
  const auto num_covered = std::count(covered.begin(), covered.end(), 1);
  result.covered_fraction = static_cast<double>(num_covered) / options.samples;
  // The link's floor keeps neighbouring samples linked when D is below their spacing.
  const double link = std::max(result.distance, 2 * std::sqrt(area / options.samples));
  if (num_covered < options.samples) result.uncovered = UncoveredRegions(samples, covered, box, link);
  return result;
}

}  // namespace bestpick::quality
