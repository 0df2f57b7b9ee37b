#pragma once
/// \file
/// The demo part: a parametric connecting rod (big end, small end, I-beam shank) and its wire-frame (like Figure 3.2
/// of the paper), in two styles: the sharp-edged 2.5-D solid of the first version, and a forged-looking one with
/// rounded edges, blended bosses and draft. The shipped `data/conrod/` holds MakeConrod() of
/// ConrodParams::Demo() (the filleted style); ConrodParams{} is the sharp one.

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/mesh/wireframe.hpp"

namespace bestpick::mesh {

/// How the con-rod's edges are made.
enum class ConrodStyle {
  kSharp,     ///< the outline extruded: every edge a sharp 90° edge (the first version, 1900 triangles)
  kFilleted,  ///< rounded edges, boss-to-shank blends and draft, finely meshed (a forged con-rod)
};

/// Dimensions [m] of a con-rod lying in the xy-plane: big-end bore centred at the origin, small-end bore at
/// (center_distance, 0, 0), thickness along z, symmetric about z = 0. Defaults: a typical car con-rod, about
/// 15 cm long overall. The fields after `circle_segments` shape the filleted style only.
struct ConrodParams {
  /// The demo part that data/conrod ships and `bestpick make-conrod` writes: these dimensions, filleted.
  static ConrodParams Demo() {
    ConrodParams p;
    p.style = ConrodStyle::kFilleted;
    return p;
  }

  double center_distance = 0.105;            ///< big-end to small-end bore centres
  double big_bore_radius = 0.024;            ///< crank-pin bore
  double big_outer_radius = 0.031;           ///< big-end boss
  double small_bore_radius = 0.010;          ///< piston-pin bore
  double small_outer_radius = 0.015;         ///< small-end boss
  double thickness = 0.022;                  ///< big end, small end and shank flanges (z extent)
  double shank_half_width_big = 0.014;       ///< shank half-width where it meets the big end
  double shank_half_width_small = 0.009;     ///< shank half-width where it meets the small end
  double flange_width = 0.004;               ///< I-beam flange width (the rim around each pocket)
  double web_thickness = 0.008;              ///< I-beam web (z extent in the pockets)
  int circle_segments = 96;                  ///< polygon segments of a full circle (sharp style)
  ConrodStyle style = ConrodStyle::kSharp;   ///< sharp (the default, the first version) or filleted
  double edge_radius = 0.0015;               ///< fillet of the outer edges (top and bottom faces to the sides)
  double bore_edge_radius = 0.001;           ///< fillet of the bores' edges
  double blend_radius = 0.008;               ///< top-view blend of the shank into each boss (a concave arc)
  double pocket_corner_radius = 0.003;       ///< top-view corner radius of the I-beam pockets
  double pocket_rim_radius = 0.001;          ///< fillet of the pockets' rims (flange top to pocket wall)
  double pocket_floor_radius = 0.0015;       ///< fillet where a pocket's wall meets its floor (the web)
  double draft_angle = 0.05235987755982988;  ///< draft of the sides and pocket walls [rad] (3°); bores have none
  double mesh_step = 0.001;                  ///< target edge length along the outlines and up the walls
  int fillet_segments = 6;                   ///< segments of each fillet's arc (at least)
};

/// A closed, outward-oriented, manifold mesh of the con-rod: the outline extruded to `thickness`, with an I-beam
/// pocket of depth (thickness − web_thickness)/2 on each face of the shank. Coordinates are rounded to float32 so
/// that the mesh saved and loaded again (assimp reads single precision) equals this one exactly.
///
/// Outline (top view): the big-end boss circle around the back, the two straight shank edges (the upper one from the
/// point of the big boss at y = shank_half_width_big to the point of the small boss at y = shank_half_width_small),
/// the small-end boss circle around the front. The pocket is the quadrilateral between x = big_outer_radius and
/// x = center_distance − small_outer_radius whose long edges are the shank edges moved inwards by flange_width.
/// Arcs are inscribed polygons on the grid of circle_segments angles (vertices on the circles, so when
/// circle_segments is a multiple of 4 the bounding box is exact); long straight edges are subdivided to about
/// max(flange_width, one big-end arc step). The output is deterministic: the same parameters give bit-identical
/// vertices and faces.
/// \throws InputError naming the parameter and its value on a non-finite or non-positive dimension,
///   circle_segments outside [8, 65536], a bore not smaller than its boss, a shank half-width not smaller than its
///   boss radius or not larger than flange_width, web_thickness >= thickness, center_distance <= big_outer_radius +
///   small_outer_radius + 2·flange_width, a shank edge that cuts back into a boss, or a pocket of no width
///
/// Filleted style: the same outline at the parting plane z = 0, its shank blended into both bosses by arcs of
/// blend_radius; the sides drafted by draft_angle (the part is widest at z = 0) and rounded into the top and bottom
/// faces by edge_radius; the bores straight, their edges rounded by bore_edge_radius; the pockets' outlines
/// rounded at the corners by pocket_corner_radius, their walls drafted and rounded into the flange top by
/// pocket_rim_radius and into the web by pocket_floor_radius. Every wall is a structured strip: each outline
/// sampled at about mesh_step (circles at a multiple of 4 points), each fillet in at least fillet_segments arcs
/// and each straight wall in pieces of at most mesh_step, so that a cross-section finds contacts every
/// millimetre or so (the contact rule, docs/concepts.md, "The offline stage: the grasp set", takes the section's
/// end points) and the normal at the section's extreme turns with the pinch direction; the flat faces are
/// constrained Delaunay triangulations of their boundaries. Mirror-symmetric in y = 0 and z = 0 by construction,
/// float32 coordinates, deterministic.
/// \throws InputError also on a filleted-style field that is non-finite or out of range (radii > 0, draft in
///   [0, 15°], mesh_step in [0.1 mm, 5 mm], fillet_segments in [2, 64]) or that leaves no flat top on a flange or a
///   ring, no straight wall, or a blend that does not fit between the bosses
TriangleMesh MakeConrod(const ConrodParams& params = {});

/// The wire-frame of the con-rod, all in the plane z = 0, with r_big and r_small the mid-radii (bore + outer)/2 of
/// the two ends. Sharp style, 5 segments: (1) along the shank axis from (r_big, 0) to (center_distance − r_small,
/// 0); (2)–(4) chords of the big-end ring at radius r_big joining the points at 45°, 135°, 225° and 315° (around the
/// back); (5) across the small-end tip from +60° to −60° on the circle of radius r_small about the small-end centre.
/// Filleted style, 5 segments: (1) is the whole rod axis instead, from the back of the big bore
/// (−big_bore_radius, 0) through both bore centres to the front of the small bore (center_distance +
/// small_bore_radius, 0), so that it covers the big end's diameter as well as its ring: the bore centres lie at
/// d = big_bore_radius and big_bore_radius + center_distance (24 and 129 mm, multiples of the paper's Δd = 3 mm,
/// so the grasps across either end through its bore centre are grid samples); (2)–(5) as above.
/// \throws InputError on the parameters MakeConrod() rejects
Wireframe ConrodWireframe(const ConrodParams& params = {});

}  // namespace bestpick::mesh
