#pragma once
/// \file
/// Typical bin-picking parts generated in code (sheet-metal brackets, a gear, a ring, a pulley, a shaft, a
/// two-shell lever), for tests, examples and benchmarks that need more than the demo con-rod.
///
/// Every part is in metres, built by shapes.hpp from exact dimensions; every one is a closed, outward, manifold
/// mesh (two-shells is two such shells), deterministic (bit-identical on every call) and has under 20,000
/// triangles, with boundary edges split to a few millimetres and circles of 32 to 96 segments so that no triangle
/// spans a whole feature. Circles have a multiple of 4 segments, so that their extremes are vertices.
///
/// The parts and their frames (dimensions in mm; "bounding box centred" means at the origin):
/// - `t-bracket`: sheet metal 1.8 thick, a T 127 × 127: the bar 127 × 38 along x at the top (y from 25.5 to 63.5),
///   the stem 38 wide along −y down to y = −63.5; Ø8 holes at (±44.5, 44.5) (19 from each arm's end, on its centre
///   line) and (0, 44.5) (the junction). Plate in the xy-plane, z = ±0.9, bounding box centred.
/// - `l-bracket`: sheet metal 2 thick, an L with outer legs 100 (along x, at the bottom: y from −40 to −10) and
///   80 (along y, at the left: x from −50 to −20), 30 wide; two Ø6.5 holes per leg on its centre line, at
///   (5, −25), (35, −25) and (−35, 5), (−35, 25). Plate in the xy-plane, z = ±1, bounding box centred.
/// - `gear`: a spur-gear-like disc 12 thick with 24 trapezoidal teeth: flanks straight from the root circle Ø65
///   (±5.5° about the tooth's centre line) to the tip circle Ø78 (±2.2°), straight root lands between the teeth,
///   Ø20 bore. Axis z, z = ±6, tooth 0 centred on +x.
/// - `ring`: rectangular section, Ø60 outside, Ø44 inside, 15 tall. Axis z, z = ±7.5.
/// - `pulley`: rim Ø140 outside, 8 thick radially (Ø124 inside), 43 wide; web 10 thick from the rim to the hub;
///   hub Ø45 outside, 43 long; Ø20 bore. Axis z, z = ±21.5, the web in the plane z = 0.
/// - `shaft`: stepped, Ø20 × 50, Ø30 × 50, Ø20 × 50 (150 long). Axis x, x = ±75, the Ø30 collar in the middle.
/// - `two-shells`: a lever as two closed shells that overlap (as CAD exports often are): a box 100 × 30 × 20 with
///   x = ±50, y = ±15, z = ±10, and a cylinder Ø40 × 20 about the axis through (50, 0) parallel to z (the centre of
///   the box's +x end), z = ±10. Shell 0 is the box, shell 1 the cylinder; vertices are not shared.

#include <string>
#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// The names MakeExamplePart() knows, in a fixed order.
std::vector<std::string> ExamplePartNames();

/// The part called `name` (see the file comment for its shape and frame).
/// \throws InputError for an unknown name (the message lists the known ones)
TriangleMesh MakeExamplePart(const std::string& name);

/// One line: what the part is and its main dimensions, e.g. for a command line's list of parts.
/// \throws InputError for an unknown name (the message lists the known ones)
std::string DescribeExamplePart(const std::string& name);

}  // namespace bestpick::mesh
