#pragma once
// How much of CGAL's exhaustive hole triangulation a repair may spend. CGAL's triangulate_hole searches the
// triangulations within the 3-D Delaunay triangulation of the hole's boundary first (fast: 2 ms for 400 edges) and,
// when that search space holds none, falls back to the search over all triangulations: O(n³) time and O(n²) memory
// in the hole's n edges. Measured with CGAL 5.5 on one core: 0.1 s at 200 edges, 0.76 s at 400, so about 12 s at
// 1,000 and half an hour at 5,000. The fallback is allowed for holes of at most kMaxCubicHoleEdges edges (about a
// second each) and until the holes it was allowed for sum to kCubicHoleBudget edges³ (about 5 s); a hole past
// either stays open when the Delaunay search fails, and the solid is then closed by the wrap.

#include <cstdint>

namespace bestpick::mesh::internal {

constexpr int kMaxCubicHoleEdges = 400;
constexpr double kCubicHoleBudget = 5.0 * kMaxCubicHoleEdges * kMaxCubicHoleEdges * kMaxCubicHoleEdges;

class CubicHoleBudget {
 public:
  /// Whether the exhaustive search may be used for a hole of `edges` edges; charges the budget when it may.
  bool Allow(int edges) {
    if (edges > kMaxCubicHoleEdges) return false;
    const double cost = static_cast<double>(edges) * edges * edges;
    if (spent_ + cost > kCubicHoleBudget) return false;
    spent_ += cost;
    return true;
  }

 private:
  double spent_ = 0;
};

}  // namespace bestpick::mesh::internal
