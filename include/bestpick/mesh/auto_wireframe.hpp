#pragma once
/// \file
/// A wire-frame for any part, chosen from its shape (beyond the paper, which drew them by hand): the curve
/// skeleton of elongated solids, the medial axis of plates and sheet metal, rings of chords on discs, rings,
/// flanges and pulleys; every solid of a multi-shell mesh gets its own.

#include <string>
#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/mesh/wireframe.hpp"

namespace bestpick::mesh {

/// The most segments the curve method may be asked for per solid (AutoWireframeOptions::segments).
inline constexpr int kMaxSkeletonSegments = 200;

/// How a solid's segments are made.
enum class WireframeMethod {
  kAuto,   ///< chosen per solid from its shape: ring, else plate, else curve
  kCurve,  ///< the mean curvature flow curve skeleton (CGAL), each shell remeshed first; a compact solid whose
           ///< skeleton collapses gets segments along its principal axes instead
  kPlate,  ///< the medial axis (straight skeleton, CGAL) of the outline in the mid-plane, pruned, as chords
  kRing,   ///< chords around the middle of each solid annulus about the axis of rotation, and diameters over the hub
};

/// "auto", "curve", "plate", "ring".
const char* WireframeMethodName(WireframeMethod method);
/// \throws InputError for another name
WireframeMethod ParseWireframeMethod(const std::string& name);

/// Options of ComputeWireframe().
struct AutoWireframeOptions {
  WireframeMethod method = WireframeMethod::kAuto;
  double step = 0.003;       ///< Δd [m], > 0: no segment is shorter; a part smaller than Δd is refused
  int segments = 0;          ///< curve method: about this many segments per solid (0: as many as its shape needs)
  double plate_ratio = 0.2;  ///< a plate's thinnest extent is at most this share of its middle one, in (0, 1)
  double rotation_tolerance = 0.2;  ///< a solid is rotational when its outline's radius varies by at most this
                                    ///< share around the axis (a hexagon: 13 %, a square: 29 %), in (0, 1)
  double touch_tolerance = 1e-4;    ///< [m] shells closer than this (or intersecting, or nested) are one solid
};

/// What was done for one solid of the part.
struct SolidWireframe {
  WireframeMethod method = WireframeMethod::kCurve;  ///< the method that made its segments
  std::string shape;      ///< what the shape analysis found, e.g. "plate, 1.8 mm thick", in words
  int first_segment = 0;  ///< its segments in the wire-frame: [first, first + count)
  int num_segments = 0;
  double length = 0;               ///< their total length [m]
  std::vector<std::string> notes;  ///< fallbacks taken, annuli found, ...
};

/// The wire-frame and how each solid got its part of it.
struct AutoWireframe {
  Wireframe wireframe;
  std::vector<SolidWireframe> solids;
  /// One line per solid, e.g. "solid 1 of 1: plate (plate, 1.8 mm thick): 9 segments, 412.0 mm".
  std::vector<std::string> Describe() const;
};

/// The wire-frame of a part (mesh frame, metres). A mesh that is not a closed, outward, manifold solid is made one
/// first (PrepareSolid(), with a warning). Shells that touch, intersect or nest form one solid (its watertight
/// wrap stands for it); every solid gets segments. The result is never degenerate: every segment is at least Δd
/// long, and each solid's segments total at least a third of its largest extent; when a method cannot give that,
/// kAuto falls back (ring → plate → curve → principal axes) and says so in the notes. Deterministic.
/// \throws InputError naming the problem and what to try: a part smaller than Δd, a method given explicitly that
///   does not fit the shape (e.g. kPlate on a part that is not a plate: its thickness ratio), a mesh that cannot be
///   made solid, bad options
AutoWireframe ComputeWireframe(const TriangleMesh& mesh, const AutoWireframeOptions& options = {});

}  // namespace bestpick::mesh
