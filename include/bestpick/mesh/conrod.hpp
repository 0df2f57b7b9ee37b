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
/// \throws InputError on inconsistent dimensions (a bore not inside its boss, a pocket that does not fit, …)
TriangleMesh MakeConrod(const ConrodParams& params = {});

/// The 5-segment wire-frame of the con-rod: one along the shank axis, three around the big-end ring and one across
/// the small end, all in the plane z = 0.
Wireframe ConrodWireframe(const ConrodParams& params = {});

}  // namespace bestpick::mesh
