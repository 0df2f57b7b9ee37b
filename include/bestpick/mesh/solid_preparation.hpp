#pragma once
/// \file
/// Making an imperfect part mesh fit for the offline stage (docs/any-part.md, "Mesh preparation"; docs/bad-input.md).
/// Contacts need the part's surface; feasibility (box vs mesh plus ray-parity containment) and the centre of mass
/// (volume centroid) need a solid: a closed, outward, manifold mesh without self-intersections. PrepareSolid() gives
/// both, from the mesh as given when it is already solid, else by exact repairs, else through an alpha wrap that
/// stands in for the solid only.
///
/// How shells are read (a mesh of several connected components, e.g. a CAD export of overlapping solids):
/// - A closed shell inside no other is material: its faces are turned outward if they face inward, together with
///   the shells nested in it (an exporter that inverts a part inverts all of its shells).
/// - A closed shell inside another toggles material and void only when it faces the way such a boundary must
///   (inward inside material: a cavity; outward inside a cavity: an island). One that does not (a solid inside a
///   solid, a cavity inside a cavity) adds nothing and is dropped, as a boolean union would drop it.
/// - Closed shells whose surfaces cross or touch are merged by an exact boolean union (CGAL's corefinement): ray
///   parity would read the overlap as outside and the signed volume would count it twice. The union is then both
///   the solid and the surface: the parts of each shell inside another are no boundary of the part and must not
///   give contacts. Shells are taken as material for the union, so a cavity that crosses another shell is filled.
/// - When that fails (shells that only touch along an edge, whose union is not manifold) the mesh is wrapped.

#include <string>
#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// Options of PrepareSolid() and DiagnoseSolid().
struct SolidPreparationOptions {
  /// [m] ball radius of the alpha wrap used when exact repair fails; finite and >= 0. 0: automatic
  /// (DefaultWrapAlpha(): 1 mm, well below the contact tolerance ε = 3 mm, or 1/40 of a small part's bounding-box
  /// diagonal, but raised so that the wrap stays near 20,000 triangles and a few seconds; and, when holes remain
  /// open, raised to about half the width of the widest one so that the wrap closes it instead of wrapping both
  /// sides of the open sheet). The wrap follows the surface to within about alpha in concave corners and fills
  /// concavities, gaps and holes narrower than about 2·alpha. Given explicitly it is used as it is.
  double wrap_alpha = 0;
  /// [m] distance of the wrap from the input surface; finite and >= 0. 0: automatic, alpha / 30 (CGAL's default;
  /// with an automatic alpha raised to close holes, 1/30 of the alpha before raising): the wrap's volume exceeds
  /// the part's by about surface area × offset (≈ 1.5 % on the CAD con-rod at alpha 1 mm).
  double wrap_offset = 0;
  /// Holes bounded by at most this many edges are filled (in the surface and the solid) before anything else;
  /// >= 0. Larger holes stay open in the surface, so that no contact lands on invented faces, and are closed in
  /// the solid only (SolidSource::kFilled), or by the wrap when their fill fails.
  int max_hole_edges = 256;
};

/// Where PreparedSolid::solid came from, and how it relates to PreparedSolid::surface.
enum class SolidSource {
  kAsGiven,   ///< the mesh was solid: surface and solid are the input, unchanged
  kRepaired,  ///< exact repairs (weld, drop faces, orient, stitch, fill holes <= max_hole_edges): surface == solid
  kFilled,    ///< as kRepaired, and holes larger than max_hole_edges closed in the solid only: solid = surface + fills
  kUnited,    ///< crossing or nested shells merged (boolean union, redundant shells dropped): surface == solid
  kWrapped,   ///< solid = an alpha wrap of the repaired surface; surface = the repaired input, never the wrap
};

/// "as given", "repaired", "filled", "united" or "wrapped".
const char* SolidSourceName(SolidSource source);

/// A part mesh made fit for the offline stage.
struct PreparedSolid {
  /// For cross-sections and contacts: the given surface, welded, degenerate and duplicate faces dropped, holes of
  /// at most max_hole_edges filled where that worked, every face oriented outward with respect to `solid` (by
  /// nesting for closed shells; by the nearest face of the wrap when wrapped). Never the wrap. Equal to `solid`
  /// except for kFilled and kWrapped. When wrapped, the parts of overlapping shells inside one another remain.
  TriangleMesh surface;
  /// For feasibility, containment and the centre of mass: closed, outward, manifold (every edge has two faces) and
  /// free of self-intersections; AnalyzeTopology(solid).is_solid() holds.
  TriangleMesh solid;
  SolidSource source = SolidSource::kAsGiven;
  /// What was done, in the user's terms and in order, e.g. "filled 1 hole of 6 edges", "flipped every face
  /// outward", "wrapped at 1.0 mm, offset 0.033 mm (the mesh has 12 self-intersecting face pairs)".
  std::vector<std::string> actions;
  /// The actions in one line, "; "-separated ("nothing to repair" when nothing was done).
  std::string Summary() const;
};

/// What a mesh needs, found without changing it (cheap: no repair, no wrap; for `bestpick info`). The counts are
/// those of the mesh with coincident vertices merged (an STL stores every triangle's corners apart).
struct SolidDiagnosis {
  int holes = 0;               ///< boundary loops (boundary edges joined at shared vertices)
  int boundary_edges = 0;      ///< edges with one face
  int non_manifold_edges = 0;  ///< edges with three or more faces
  int self_intersections = 0;  ///< self-intersecting face pairs, counted up to 1000; −1: too costly to count
  bool inward = false;         ///< a closed, consistently oriented shell inside no other faces inward (when shells
                               ///< cross, nesting is undefined: any closed shell facing inward)
  int shells = 0;              ///< connected components (faces sharing a vertex)
  /// What PrepareSolid() would do, in order, e.g. "fill 1 hole of 6 edges", "unite 3 overlapping shells". The plan
  /// is a forecast: a fill or a union that fails at run time leads to a wrap.
  std::vector<std::string> planned;
  /// One line: "solid as given" or the findings and the plan.
  std::string Summary() const;
};

/// Diagnoses `mesh` under `options` (max_hole_edges decides which holes would be filled).
/// \throws InputError on invalid options
SolidDiagnosis DiagnoseSolid(const TriangleMesh& mesh, const SolidPreparationOptions& options = {});

/// Makes `mesh` fit for the offline stage. In order, stopping at the first that gives a solid:
/// 1. the mesh as given, when it is closed, outward, manifold, free of self-intersections and its shells nest
///    consistently (source kAsGiven: returned unchanged, no warning);
/// 2. exact repair: weld coincident vertices, drop degenerate and duplicate faces, orient, stitch, fill holes of at
///    most max_hole_edges edges (kRepaired), then close the larger holes in the solid only (kFilled), orient the
///    shells (see the file comment);
/// 3. the boolean union of closed shells that cross each other (kUnited);
/// 4. an alpha wrap of the repaired mesh at wrap_alpha (kWrapped).
/// Logs one warning (LogWarning) with Summary() when anything was done. Deterministic.
/// Each step's cost is bounded before it starts (docs/bad-input.md, "Memory and time"); what a bound turns away goes
/// on to the wrap, or is refused.
/// \throws InputError (in the user's terms: what was tried and what to do) when the mesh has no usable triangle,
///   when the wrap fails, comes out degenerate or grows far past its prediction, when the self-intersection test
///   would compare more than 3 · 10⁸ pairs of faces (faces joining far vertices), or on invalid options
PreparedSolid PrepareSolid(const TriangleMesh& mesh, const SolidPreparationOptions& options = {});

/// The number of pairs of faces that intersect other than along the edge or vertex they share (CGAL's exact
/// self-intersection test, after merging coincident vertices), counting up to `max_pairs` (the count stops
/// there). Faces that share no vertex and touch count; a face of zero area does not.
/// \throws InputError when max_pairs < 1, or when the test would compare more than 3 · 10⁸ pairs of faces whose
///   bounding boxes overlap (estimated from a sample of faces beforehand: a part's mesh has tens per face)
int CountSelfIntersections(const TriangleMesh& mesh, int max_pairs = 1000);

/// A closed, outward, 2-manifold, self-intersection-free mesh that strictly contains every triangle of `mesh`
/// (CGAL's 3-D alpha wrapping), about `offset` outside the surface; alpha is the radius of the ball that carves it.
/// Cost grows as (surface area / alpha²): about 2 · area / alpha² triangles, ~0.1–0.3 ms each on one core.
/// \param alpha, offset [m], finite and > 0
/// \throws InputError on bad parameters, an empty mesh, an alpha so small that the wrap would exceed 2 million
///   triangles (the message names the smallest reasonable alpha), or a wrap that fails or comes out empty
TriangleMesh AlphaWrap(const TriangleMesh& mesh, double alpha, double offset);

/// The automatic alpha [m] of SolidPreparationOptions::wrap_alpha for a closed mesh: min(1 mm, diagonal / 40),
/// raised to sqrt(2 · surface area / 20,000) when that is larger (the wrap's triangle budget).
/// \throws InputError on an empty mesh
double DefaultWrapAlpha(const TriangleMesh& mesh);

}  // namespace bestpick::mesh
