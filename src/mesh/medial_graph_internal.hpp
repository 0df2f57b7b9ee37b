#pragma once
// A medial graph (a curve skeleton, or a plate's medial axis) and its simplification into the straight segments
// of a wire-frame. Private: shared by the curve, plate and ring methods of the automatic wire-frame.

#include <vector>

#include <Eigen/Core>

#include "bestpick/mesh/wireframe.hpp"

namespace bestpick::mesh::internal {

/// Points [m, part frame], the part's local radius at each (its half-thickness there) [m], and sorted,
/// duplicate-free neighbour lists without self-loops.
struct MedialGraph {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radius;
  std::vector<std::vector<int>> neighbours;

  /// Appends `other` (its indices shifted).
  void Append(const MedialGraph& other);
};

/// How SimplifyMedialGraph() turns branches into segments.
struct SimplifyOptions {
  /// K > 0: about K segments in all (dead ends and then the shortest branches dropped while more than K
  /// branches remain, then Douglas–Peucker splits until K). 0: as many as the shape needs: every branch is kept and
  /// split while it strays from its chord by more than max(min_deviation, deviation_ratio × the local radius).
  int segments = 0;
  double spur_ratio = 1.5;       ///< dead ends shorter than this × the local radius where they join are noise
  double deviation_ratio = 0.5;  ///< (segments = 0) the chord may stray this share of the local radius
  double min_deviation = 0;      ///< (segments = 0) [m] and at least this far
  double min_length = 0;         ///< [m] no split makes, and no result keeps, a segment shorter than this
  int max_segments = 256;        ///< (segments = 0) a cap on the result
};

/// The graph cut into branches (paths between nodes of degree ≠ 2, and cycles, e.g. around a bore), pruned and
/// replaced by chords (see SimplifyOptions). An open branch becomes a chord between its ends; a cycle starts as a
/// triangle on the points at 0, 1/3 and 2/3 of its arc length from where it joins the rest. When K is given and
/// the cycles' triangles alone need more than K segments, the shortest cycles are opened (their chords at the
/// junction go first). Deterministic: segments ordered longest piece first; an open branch runs from its
/// lexicographically smaller end. Empty when the graph has no edge.
std::vector<Segment> SimplifyMedialGraph(const MedialGraph& graph, const SimplifyOptions& options);

}  // namespace bestpick::mesh::internal
