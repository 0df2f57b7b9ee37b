#pragma once
/// \file
/// How much of a part's surface a grasp set reaches, and where it does not: a set confined to one corner of the part
/// shows at once as a low covered fraction and a large uncovered region.

#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/quality/grasp_set.hpp"

namespace bestpick::quality {

/// Options of ComputeCoverage().
struct CoverageOptions {
  double distance = 0;  ///< D [m], finite and > 0; 0: 10 % of the part's bounding-box diagonal
  int samples = 5000;   ///< surface samples, in [100, 10'000'000]
};

// UncoveredRegion and Coverage, the results, are in grasp_set_analysis.hpp: a grasp set records its coverage.

/// The share of the part's surface that lies within D of a grasp's grip, and the regions that do not.
///
/// Grip: the segment between the centroid of a grasp's contacts on the +x finger and the centroid of those on the
/// −x finger. A contact's side is the sign of (point − grasp centre) · x axis of pHg (0 counts as +x); a grasp with
/// one side empty uses its grasp centre (the origin of pHg) for that end, one without contacts is the point at its
/// centre. A point of the surface is covered when it lies within D (Euclidean) of some grip.
///
/// Estimate: `samples` area-uniform surface points, the same for a given mesh every time (nothing else matters: not
/// the grasps or their order, nor the run). Each triangle gets a share of the samples by its area (systematic
/// allocation along the cumulative area: counts within 1 of proportional), spread over it by a Fibonacci lattice
/// mapped area-uniformly; every sample stands for 1/samples of the area. Only samples near the border of the covered
/// set are uncertain, so the error falls faster than 1/√samples: measured on a bar at 5000 samples, 0.05–0.08 %
/// rms and at most 0.22 % absolute (1000 samples: 0.4 % rms, 20,000: 0.02 %).
///
/// Regions: single-linkage clusters of the uncovered samples, linked when closer than max(D, 2 √(area / samples))
/// (the second term keeps neighbouring samples linked when D is small). Regions of less than 2 % of the area are
/// not reported. Order: area descending, ties by the region's first sample in sampling order.
///
/// Cost: O(samples + grips × the cells of a uniform grid over the samples that each grip's D-neighbourhood meets),
/// single-threaded; about 5 ms for 5000 samples and 20,000 grasps on one core.
///
/// \param part the part's surface, part frame [m] (need not be closed; zero-area triangles get no samples)
/// \param grasps in the part frame (Grasp::X_PG, Grasp::points); every grasp counts, whatever its Q
/// \throws InputError for a part without area, D not finite or < 0, samples outside [100, 10'000'000], or a grasp
///         whose pose or contacts are not finite
Coverage ComputeCoverage(const mesh::TriangleMesh& part, const std::vector<Grasp>& grasps,
                         const CoverageOptions& options = {});

}  // namespace bestpick::quality
