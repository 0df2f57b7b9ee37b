#include "bestpick/mesh/topology.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace bestpick::mesh {

namespace {

// A directed edge of a face, keyed by its sorted vertex pair so that both directions sort together.
struct EdgeUse {
  std::int32_t low, high;
  bool forward;  // traversed low -> high
  bool operator<(const EdgeUse& o) const { return low != o.low ? low < o.low : high < o.high; }
};

}  // namespace

TopologyReport AnalyzeTopology(const TriangleMesh& mesh) {
  TopologyReport report;
  const Faces& faces = mesh.faces();
  std::vector<EdgeUse> uses;
  uses.reserve(3 * static_cast<size_t>(mesh.num_faces()));
  std::vector<std::array<std::int32_t, 3>> sorted_faces;
  sorted_faces.reserve(mesh.num_faces());

  const Eigen::Vector3d origin =
      mesh.empty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(mesh.bounds().center());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const std::int32_t a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    if (a == b || b == c || a == c || mesh.face_area(f) == 0) ++report.degenerate_faces;
    std::array<std::int32_t, 3> key{a, b, c};
    std::sort(key.begin(), key.end());
    sorted_faces.push_back(key);
    const std::int32_t corners[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const std::int32_t u = corners[k], v = corners[(k + 1) % 3];
      if (u == v) continue;
      uses.push_back({std::min(u, v), std::max(u, v), u < v});
    }
    // Relative to the bounding-box centre for accuracy far from the origin.
    const Eigen::Vector3d p0 = mesh.corner(f, 0) - origin, p1 = mesh.corner(f, 1) - origin,
                          p2 = mesh.corner(f, 2) - origin;
    report.signed_volume += p0.dot(p1.cross(p2)) / 6.0;
  }

  std::sort(sorted_faces.begin(), sorted_faces.end());
  for (size_t i = 1; i < sorted_faces.size(); ++i)
    if (sorted_faces[i] == sorted_faces[i - 1]) ++report.duplicate_faces;

  std::sort(uses.begin(), uses.end());
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    int forward = 0;
    while (j < uses.size() && uses[j].low == uses[i].low && uses[j].high == uses[i].high) forward += uses[j++].forward;
    const int count = static_cast<int>(j - i);
    ++report.num_edges;
    if (count == 1) ++report.boundary_edges;
    if (count > 2) ++report.non_manifold_edges;
    if (count == 2 && forward != 1) ++report.inconsistent_edges;
    i = j;
  }
  return report;
}

std::string TopologyReport::Summary() const {
  std::string s = is_closed() ? "closed" : "open (" + std::to_string(boundary_edges) + " boundary edges)";
  if (non_manifold_edges) s += ", " + std::to_string(non_manifold_edges) + " non-manifold edges";
  s += is_oriented() ? ", oriented" : ", not consistently oriented";
  if (is_closed() && is_oriented() && signed_volume < 0) s += " (normals point inwards)";
  if (degenerate_faces) s += ", " + std::to_string(degenerate_faces) + " degenerate faces";
  if (duplicate_faces) s += ", " + std::to_string(duplicate_faces) + " duplicate faces";
  return s;
}

}  // namespace bestpick::mesh
