// The example parts of example_parts.hpp, each from its drawing dimensions through shapes.hpp.

#include "bestpick/mesh/example_parts.hpp"

#include <array>
#include <cmath>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "core/constants_internal.hpp"
#include "mesh/planar_extrusion_internal.hpp"

namespace bestpick::mesh {
namespace {

constexpr double mm = 1e-3;

using Point2 = Eigen::Vector2d;

Point2 Mm(double x, double y) { return {x * mm, y * mm}; }

// A profile with its long edges split, so that revolved bands are a few millimetres tall, not a whole face.
Polygon2 Subdivided(const Polygon2& polygon, double max_edge) {
  Polygon2 out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    out.push_back(polygon[i]);
    internal::AppendSegmentInterior(polygon[i], polygon[(i + 1) % polygon.size()], max_edge, &out);
  }
  return out;
}

TriangleMesh TBracket() {
  Region2 region;
  region.outer = {Mm(-19, -63.5), Mm(19, -63.5),   Mm(19, 25.5),    Mm(63.5, 25.5),
                  Mm(63.5, 63.5), Mm(-63.5, 63.5), Mm(-63.5, 25.5), Mm(-19, 25.5)};
  for (double x : {-44.5, 0.0, 44.5}) region.holes.push_back(CirclePolygon(Mm(x, 44.5), 4 * mm, 32));
  return ExtrudeRegion(region, -0.9 * mm, 0.9 * mm, 3 * mm);
}

TriangleMesh LBracket() {
  Region2 region;
  region.outer = {Mm(-50, -40), Mm(50, -40), Mm(50, -10), Mm(-20, -10), Mm(-20, 40), Mm(-50, 40)};
  for (const Point2& c : {Mm(5, -25), Mm(35, -25), Mm(-35, 5), Mm(-35, 25)})
    region.holes.push_back(CirclePolygon(c, 3.25 * mm, 32));
  return ExtrudeRegion(region, -1 * mm, 1 * mm, 3 * mm);
}

TriangleMesh Gear() {
  constexpr int kTeeth = 24;
  const double r_root = 32.5 * mm, r_tip = 39 * mm;
  const double root_half = 5.5 * kPi / 180, tip_half = 2.2 * kPi / 180;
  const auto polar = [](double r, double angle) { return Point2(r * std::cos(angle), r * std::sin(angle)); };
  Region2 region;
  for (int k = 0; k < kTeeth; ++k) {
    const double center = 2 * kPi * k / kTeeth;
    region.outer.push_back(polar(r_root, center - root_half));
    region.outer.push_back(polar(r_tip, center - tip_half));
    region.outer.push_back(polar(r_tip, center + tip_half));
    region.outer.push_back(polar(r_root, center + root_half));
  }
  region.holes.push_back(CirclePolygon(Point2::Zero(), 10 * mm, 48));
  return ExtrudeRegion(region, -6 * mm, 6 * mm, 2.5 * mm);
}

TriangleMesh Ring() {
  const Polygon2 profile = {Mm(22, -7.5), Mm(30, -7.5), Mm(30, 7.5), Mm(22, 7.5)};
  return RevolveProfile(Subdivided(profile, 3 * mm), 96);
}

TriangleMesh Pulley() {
  // Half-section, counter-clockwise from the bore's lower edge: hub, web, rim, and back along the top.
  const Polygon2 profile = {Mm(10, -21.5), Mm(22.5, -21.5), Mm(22.5, -5), Mm(62, -5),  Mm(62, -21.5),  Mm(70, -21.5),
                            Mm(70, 21.5),  Mm(62, 21.5),    Mm(62, 5),    Mm(22.5, 5), Mm(22.5, 21.5), Mm(10, 21.5)};
  return RevolveProfile(Subdivided(profile, 4 * mm), 96);
}

TriangleMesh Shaft() {
  const Polygon2 profile = {Mm(0, -75), Mm(10, -75), Mm(10, -25), Mm(15, -25),
                            Mm(15, 25), Mm(10, 25),  Mm(10, 75),  Mm(0, 75)};
  const TriangleMesh along_z = RevolveProfile(Subdivided(profile, 4 * mm), 64);
  // (x, y, z) → (z, x, y): a cyclic permutation, so a proper rotation that keeps the faces outward, and exact (a
  // rotation matrix would leave 1e-17 crumbs where the coordinates should be zero).
  Vertices v(along_z.num_vertices(), 3);
  v.col(0) = along_z.vertices().col(2);
  v.col(1) = along_z.vertices().col(0);
  v.col(2) = along_z.vertices().col(1);
  return TriangleMesh(std::move(v), along_z.faces());
}

TriangleMesh TwoShells() {
  Region2 bar;
  bar.outer = {Mm(-50, -15), Mm(50, -15), Mm(50, 15), Mm(-50, 15)};
  Region2 boss;
  boss.outer = CirclePolygon(Mm(50, 0), 20 * mm, 64);
  return CombineShells({ExtrudeRegion(bar, -10 * mm, 10 * mm, 4 * mm), ExtrudeRegion(boss, -10 * mm, 10 * mm, 4 * mm)});
}

struct Part {
  const char* name;
  const char* description;
  TriangleMesh (*make)();
};

const std::array<Part, 7>& Parts() {
  static const std::array<Part, 7> parts = {{
      {"t-bracket", "sheet-metal T bracket, 127 × 127 × 1.8 mm: bar 127 × 38 mm, stem 38 mm wide, three Ø8 mm holes",
       TBracket},
      {"l-bracket", "sheet-metal L bracket, legs 100 and 80 mm, 30 mm wide, 2 mm thick, two Ø6.5 mm holes per leg",
       LBracket},
      {"gear", "spur-gear-like disc, 24 trapezoidal teeth, tip Ø78 mm, root Ø65 mm, 12 mm thick, Ø20 mm bore", Gear},
      {"ring", "ring of rectangular section, Ø60 / Ø44 mm, 15 mm tall", Ring},
      {"pulley", "pulley: rim Ø140 mm × 43 mm wide (8 mm radial), 10 mm web, hub Ø45 × 43 mm, Ø20 mm bore", Pulley},
      {"shaft", "stepped shaft along x, Ø20 × 50 + Ø30 × 50 + Ø20 × 50 mm (150 mm long)", Shaft},
      {"two-shells", "lever as two overlapping closed shells: box 100 × 30 × 20 mm and cylinder Ø40 × 20 mm on one end",
       TwoShells},
  }};
  return parts;
}

const Part& FindPart(const std::string& name) {
  std::string known;
  for (const Part& part : Parts()) {
    if (part.name == name) return part;
    known += (known.empty() ? "" : ", ") + std::string(part.name);
  }
  throw InputError("example part: unknown name '" + name + "'; the known parts are " + known);
}

}  // namespace

std::vector<std::string> ExamplePartNames() {
  std::vector<std::string> names;
  for (const Part& part : Parts()) names.emplace_back(part.name);
  return names;
}

TriangleMesh MakeExamplePart(const std::string& name) { return FindPart(name).make(); }

std::string DescribeExamplePart(const std::string& name) {
  const Part& part = FindPart(name);
  return std::string(part.name) + ": " + part.description;
}

}  // namespace bestpick::mesh
