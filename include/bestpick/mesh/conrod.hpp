#pragma once
/// \file
/// The demo part: a parametric connecting rod (big end, small end, I-beam shank) and its 5-segment wire-frame
/// (like Figure 3.2 of the paper). The shipped `data/conrod/` holds MakeConrod() of the default parameters.

#include "bestpick/mesh/triangle_mesh.hpp"
#include "bestpick/mesh/wireframe.hpp"

namespace bestpick::mesh {

/// Dimensions [m] of a con-rod lying in the xy-plane: big-end bore centred at the origin, small-end bore at
/// (center_distance, 0, 0), thickness along z, symmetric about z = 0. Defaults: a typical car con-rod, about
/// 15 cm long overall.
struct ConrodParams {
  double center_distance = 0.105;     ///< big-end to small-end bore centres
  double big_bore_radius = 0.024;     ///< crank-pin bore
  double big_outer_radius = 0.031;    ///< big-end boss
  double small_bore_radius = 0.010;   ///< piston-pin bore
  double small_outer_radius = 0.015;  ///< small-end boss
  double thickness = 0.022;           ///< big end, small end and shank flanges (z extent)
  double shank_half_width_big = 0.014;    ///< shank half-width where it meets the big end
  double shank_half_width_small = 0.009;  ///< shank half-width where it meets the small end
  double flange_width = 0.004;        ///< I-beam flange width (the rim around each pocket)
  double web_thickness = 0.008;       ///< I-beam web (z extent in the pockets)
  int circle_segments = 96;           ///< polygon segments of a full circle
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
TriangleMesh MakeConrod(const ConrodParams& params = {});

/// The 5-segment wire-frame of the con-rod, all in the plane z = 0, with r_big and r_small the mid-radii
/// (bore + outer)/2 of the two ends: (1) along the shank axis from (r_big, 0) to (center_distance − r_small, 0);
/// (2)–(4) chords of the big-end ring at radius r_big joining the points at 45°, 135°, 225° and 315° (around the
/// back); (5) across the small-end tip from +60° to −60° on the circle of radius r_small about the small-end centre.
/// \throws InputError on the parameters MakeConrod() rejects
Wireframe ConrodWireframe(const ConrodParams& params = {});

}  // namespace bestpick::mesh
