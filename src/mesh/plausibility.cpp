#include "bestpick/mesh/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/core/units.hpp"

namespace bestpick::mesh {

namespace {

// The box from the 1st to the 99th percentile of the points on each axis.
Eigen::AlignedBox3d Bulk(const std::vector<Eigen::Vector3d>& points) {
  const std::size_t n = points.size(), k = n / 100;
  std::vector<double> values(n);
  Eigen::AlignedBox3d box;
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < n; ++i) values[i] = points[i][axis];
    std::nth_element(values.begin(), values.begin() + k, values.end());
    box.min()[axis] = values[k];
    std::nth_element(values.begin(), values.begin() + (n - 1 - k), values.end());
    box.max()[axis] = values[n - 1 - k];
  }
  return box;
}

}  // namespace

std::string ImplausiblePartReason(const TriangleMesh& mesh) {
  if (mesh.empty()) return "the part mesh has no triangles";
  const std::vector<Eigen::Vector3d> points = mesh.referenced_vertices();
  const int n = static_cast<int>(points.size());
  if (n >= kMinVerticesForBulk) {
    const Eigen::AlignedBox3d bulk = Bulk(points);
    const double bulk_size = bulk.sizes().maxCoeff();
    const double limit = kFarVertexFactor * std::max(bulk_size, kMinPartSize);
    int far = 0;
    double farthest = 0;
    for (const Eigen::Vector3d& p : points) {
      const double distance = bulk.exteriorDistance(p);
      if (distance > limit) {
        ++far;
        farthest = std::max(farthest, distance);
      }
    }
    if (far > 0)
      return std::to_string(far) + " of the part's " + std::to_string(n) + " vertices lie up to " +
             FormatLength(farthest) + " from the rest, which fit in " + FormatLength(bulk_size) + ": more than " +
             std::to_string(static_cast<int>(kFarVertexFactor)) +
             " times that away, a damaged file (flipped bits?) rather than a part";
  }
  const Eigen::AlignedBox3d box = mesh.bounds();
  const double size = box.sizes().maxCoeff();
  if (!(size >= kMinPartSize && size <= kMaxPartSize))
    return "the part is " + FormatLength(size) + " across, outside the plausible " + FormatLength(kMinPartSize) +
           " to " + FormatLength(kMaxPartSize) + " (is its unit right? a mesh in millimetres needs unit mm)";
  const double offset = box.exteriorDistance(Eigen::Vector3d::Zero());
  if (offset > kMaxPartOffset)
    return "the part lies " + FormatLength(offset) + " from its frame's origin, more than " +
           FormatLength(kMaxPartOffset) + ": move it to its own frame";
  return {};
}

void CheckPartPlausible(const TriangleMesh& mesh) {
  const std::string reason = ImplausiblePartReason(mesh);
  if (!reason.empty()) throw InputError(reason);
}

}  // namespace bestpick::mesh
