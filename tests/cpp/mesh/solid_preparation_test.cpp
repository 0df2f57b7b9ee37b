#include "bestpick/mesh/solid_preparation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "bestpick/mesh/shells.hpp"
#include "bestpick/mesh/topology.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"
#include "mesh/solid_test_meshes.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::Inverted;
using testing::MakeBox;
using testing::MakeFanBox;
using testing::Moved;
using testing::TestData;

// Collects the warnings logged while it lives.
class WarningLog {
 public:
  WarningLog() {
    SetLogHandler([this](LogLevel level, const std::string& message) {
      if (level == LogLevel::kWarning) warnings_.push_back(message);
    });
  }
  ~WarningLog() { SetLogHandler(nullptr); }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::vector<std::string> warnings_;
};

double Seconds(const std::function<void()>& run) {
  const auto start = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TriangleMesh WithoutFaces(const TriangleMesh& mesh, const std::vector<int>& drop) {
  std::vector<int> keep;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (std::find(drop.begin(), drop.end(), f) == drop.end()) keep.push_back(f);
  Faces faces(static_cast<Eigen::Index>(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) faces.row(static_cast<Eigen::Index>(i)) = mesh.faces().row(keep[i]);
  return TriangleMesh(mesh.vertices(), faces);
}

bool Mentions(const PreparedSolid& p, const std::string& text) { return p.Summary().find(text) != std::string::npos; }

// What every prepared solid must be: closed, outward, manifold, without degenerate faces or self-intersections.
void ExpectSolid(const TriangleMesh& solid) {
  const TopologyReport t = AnalyzeTopology(solid);
  EXPECT_TRUE(t.is_solid()) << t.Summary();
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_EQ(CountSelfIntersections(solid), 0);
}

// Every face of `surface` faces away from `center`: outward for a convex part (or a union of convex parts) around it.
void ExpectFacesAwayFrom(const TriangleMesh& surface, const Eigen::Vector3d& center) {
  int inward = 0;
  for (int f = 0; f < surface.num_faces(); ++f) {
    const Eigen::Vector3d c = (surface.corner(f, 0) + surface.corner(f, 1) + surface.corner(f, 2)) / 3;
    if (surface.face_normal(f).dot(c - center) <= 0) ++inward;
  }
  EXPECT_EQ(inward, 0) << "of " << surface.num_faces() << " faces";
}

// Every face of `surface` has the outside of `solid` just in front of it and the inside just behind it, at
// distance h (> the wrap's offset for a wrapped solid).
void ExpectFacesOutwardOf(const TriangleMesh& surface, const TriangleMesh& solid, double h) {
  const TriangleBvh bvh(solid);
  int wrong = 0;
  for (int f = 0; f < surface.num_faces(); ++f) {
    const Eigen::Vector3d c = (surface.corner(f, 0) + surface.corner(f, 1) + surface.corner(f, 2)) / 3;
    const Eigen::Vector3d n = surface.face_normal(f);
    if (bvh.Contains(c + h * n) || !bvh.Contains(c - h * n)) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << "of " << surface.num_faces() << " faces";
}

double Volume(const TriangleMesh& mesh) { return ComputeMassProperties(mesh).volume; }

// ---- as given ------------------------------------------------------------------------------------------------------

TEST(PrepareSolid, SolidMeshComesBackUnchanged) {
  WarningLog log;
  const TriangleMesh box = MakeBox(0.1, 0.2, 0.3);
  // Disjoint boxes, and a box with a cavity (an inward box inside it), are solids as they are.
  const TriangleMesh two = CombineShells({box, Moved(box, {1, 0, 0})});
  const TriangleMesh hollow =
      CombineShells({MakeBox(0.3, 0.3, 0.3), Moved(Inverted(MakeBox(0.1, 0.1, 0.1)), {0.1, 0.1, 0.1})});
  for (const TriangleMesh& mesh : {box, two, hollow}) {
    const PreparedSolid p = PrepareSolid(mesh);
    EXPECT_EQ(p.source, SolidSource::kAsGiven);
    EXPECT_EQ(p.solid.vertices(), mesh.vertices());
    EXPECT_EQ(p.solid.faces(), mesh.faces());
    EXPECT_EQ(p.surface.faces(), mesh.faces());
    EXPECT_TRUE(p.actions.empty());
    EXPECT_EQ(p.Summary(), "nothing to repair");
  }
  EXPECT_NEAR(Volume(PrepareSolid(hollow).solid), 0.027 - 0.001, 1e-15);
  EXPECT_TRUE(log.warnings().empty());
  EXPECT_EQ(DiagnoseSolid(box).Summary(), "solid as given (1 shell)");
  EXPECT_EQ(DiagnoseSolid(hollow).Summary(), "solid as given (2 shells)");
}

// ---- repair --------------------------------------------------------------------------------------------------------

TEST(PrepareSolid, SmallHolesAreFilled) {
  const TriangleMesh box = MakeBox(0.1, 0.2, 0.3);
  // One triangle missing (a hole of 3 edges); the two triangles of the top face missing (4 edges).
  const TriangleMesh one = WithoutFaces(box, {5});
  const TriangleMesh face = WithoutFaces(box, {2, 3});
  const SolidDiagnosis d = DiagnoseSolid(face);
  EXPECT_EQ(d.holes, 1);
  EXPECT_EQ(d.boundary_edges, 4);
  ASSERT_EQ(d.planned.size(), 1u);
  EXPECT_EQ(d.planned[0], "fill 1 hole of 4 edges");

  WarningLog log;
  const PreparedSolid p1 = PrepareSolid(one), p4 = PrepareSolid(face);
  for (const PreparedSolid* p : {&p1, &p4}) {
    EXPECT_EQ(p->source, SolidSource::kRepaired);
    ExpectSolid(p->solid);
    EXPECT_NEAR(Volume(p->solid), 0.1 * 0.2 * 0.3, 1e-15);
    EXPECT_EQ(p->surface.faces(), p->solid.faces());
    EXPECT_EQ(p->surface.num_faces(), 12);
  }
  EXPECT_EQ(p1.Summary(), "filled 1 hole of 3 edges");
  EXPECT_EQ(p4.Summary(), "filled 1 hole of 4 edges");
  ASSERT_EQ(log.warnings().size(), 2u);  // one per call
  EXPECT_EQ(log.warnings()[1], "part mesh: filled 1 hole of 4 edges");
}

TEST(PrepareSolid, InwardMeshIsFlipped) {
  const TriangleMesh box = Inverted(MakeBox(0.1, 0.2, 0.3));
  EXPECT_TRUE(DiagnoseSolid(box).inward);
  EXPECT_EQ(DiagnoseSolid(box).planned, std::vector<std::string>{"flip the faces outward"});
  WarningLog log;
  const PreparedSolid p = PrepareSolid(box);
  EXPECT_EQ(p.source, SolidSource::kRepaired);
  EXPECT_EQ(p.Summary(), "flipped every face outward");
  ExpectSolid(p.solid);
  EXPECT_NEAR(Volume(p.solid), 0.006, 1e-15);
  ExpectFacesAwayFrom(p.surface, Eigen::Vector3d(0.05, 0.1, 0.15));

  // Two shells, one inward: only that one turns.
  const TriangleMesh mixed = CombineShells({MakeBox(0.1, 0.1, 0.1), Moved(box, {0.5, 0, 0})});
  const PreparedSolid q = PrepareSolid(mixed);
  EXPECT_EQ(q.source, SolidSource::kRepaired);
  ExpectSolid(q.solid);
  EXPECT_NEAR(Volume(q.solid), 0.001 + 0.006, 1e-15);
  EXPECT_TRUE(Mentions(q, "turned 1 shell of 2 outward") || Mentions(q, "flipped every face outward")) << q.Summary();
}

TEST(PrepareSolid, LargeHoleIsClosedInTheSolidOnly) {
  // The top face of a fan box, 4 × 80 = 320 border edges: more than max_hole_edges = 256.
  const TriangleMesh open = MakeFanBox(0.04, 0.04, 0.04, 80, 5);
  const SolidDiagnosis d = DiagnoseSolid(open);
  EXPECT_EQ(d.holes, 1);
  EXPECT_EQ(d.boundary_edges, 320);
  EXPECT_EQ(d.planned, std::vector<std::string>{"close 1 hole of 320 edges in the solid only (more than "
                                                "max_hole_edges = 256)"});
  WarningLog log;
  const PreparedSolid p = PrepareSolid(open);
  EXPECT_EQ(p.source, SolidSource::kFilled);
  ExpectSolid(p.solid);
  EXPECT_NEAR(Volume(p.solid), 6.4e-5, 1e-15);  // planar fill: the box exactly
  // Contacts see the hole: the surface is the input, open.
  EXPECT_EQ(p.surface.num_faces(), open.num_faces());
  EXPECT_EQ(AnalyzeTopology(p.surface).boundary_edges, 320);
  ExpectFacesAwayFrom(p.surface, Eigen::Vector3d(0.02, 0.02, 0.02));
  EXPECT_EQ(p.Summary(),
            "closed 1 hole of 320 edges in the solid only (more than max_hole_edges = 256; contacts see "
            "it open)");

  // With a larger limit the hole is filled in the surface as well.
  SolidPreparationOptions options;
  options.max_hole_edges = 320;
  const PreparedSolid q = PrepareSolid(open, options);
  EXPECT_EQ(q.source, SolidSource::kRepaired);
  EXPECT_EQ(q.Summary(), "filled 1 hole of 320 edges");
  EXPECT_EQ(q.surface.faces(), q.solid.faces());
  EXPECT_NEAR(Volume(q.solid), 6.4e-5, 1e-15);
}

// ---- shells --------------------------------------------------------------------------------------------------------

TEST(PrepareSolid, OverlappingShellsAreUnited) {
  // Two closed boxes crossing each other: one mesh of two shells that self-intersects, whose signed volume counts
  // the overlap twice and whose ray-parity inside misses it.
  const TriangleMesh a = MakeBox(0.02, 0.02, 0.02);
  const TriangleMesh crossing = CombineShells({a, Moved(MakeBox(0.02, 0.01, 0.01), {0.01, 0.005, 0.005})});
  EXPECT_GT(CountSelfIntersections(crossing), 0);
  EXPECT_NEAR(AnalyzeTopology(crossing).signed_volume, 8e-6 + 2e-6, 1e-15);
  const SolidDiagnosis d = DiagnoseSolid(crossing);
  EXPECT_EQ(d.shells, 2);
  EXPECT_GT(d.self_intersections, 0);
  EXPECT_EQ(d.planned, std::vector<std::string>{"unite 2 overlapping shells"});

  WarningLog log;
  const PreparedSolid p = PrepareSolid(crossing);
  EXPECT_EQ(p.source, SolidSource::kUnited);
  ExpectSolid(p.solid);
  EXPECT_NEAR(Volume(p.solid), 8e-6 + 2e-6 - 1e-6, 1e-15);  // the union's volume
  EXPECT_EQ(SplitShells(p.solid).size(), 1u);
  EXPECT_EQ(p.surface.faces(), p.solid.faces());  // the faces inside the other box are gone from the surface too
  ExpectFacesOutwardOf(p.surface, p.solid, 1e-5);
  EXPECT_TRUE(Mentions(p, "united 2 overlapping shells into 1 solid")) << p.Summary();
  EXPECT_EQ(log.warnings().size(), 1u);

  // Coplanar overlap, as CAD exports of adjacent bodies have: [0, 2] and [1, 3] along x, same y and z faces.
  const TriangleMesh coplanar = CombineShells({a, Moved(a, {0.01, 0, 0})});
  const PreparedSolid q = PrepareSolid(coplanar);
  EXPECT_EQ(q.source, SolidSource::kUnited);
  ExpectSolid(q.solid);
  EXPECT_NEAR(Volume(q.solid), 0.03 * 0.02 * 0.02, 1e-15);
}

TEST(PrepareSolid, NestedSolidShellIsDropped) {
  // A closed outward box inside another (a solid inside a solid, as CAD assemblies export): parity would read the
  // inner one as a cavity.
  const TriangleMesh nested = CombineShells({MakeBox(0.3, 0.3, 0.3), Moved(MakeBox(0.1, 0.1, 0.1), {0.1, 0.1, 0.1})});
  const PreparedSolid p = [&] {
    WarningLog log;
    return PrepareSolid(nested);
  }();
  EXPECT_EQ(p.source, SolidSource::kUnited);
  ExpectSolid(p.solid);
  EXPECT_NEAR(Volume(p.solid), 0.027, 1e-15);
  EXPECT_EQ(p.solid.num_faces(), 12);
  EXPECT_TRUE(Mentions(p, "dropped 1 shell nested in another")) << p.Summary();
}

TEST(PrepareSolid, BoxesSharingAnEdgeAreWrapped) {
  // Two 10 mm cubes sharing one edge: after welding, that edge has four faces (non-manifold). Repair splits it into
  // two closed cubes that touch along the edge; their union is not manifold either, so the solid is a wrap.
  const double s = 0.01;
  const TriangleMesh pair = WeldVertices(CombineShells({MakeBox(s, s, s), Moved(MakeBox(s, s, s), {s, s, 0})}));
  const SolidDiagnosis d = DiagnoseSolid(pair);
  EXPECT_EQ(d.non_manifold_edges, 1);
  EXPECT_EQ(d.shells, 1);
  ASSERT_FALSE(d.planned.empty());
  EXPECT_EQ(d.planned.back().rfind("wrap it (1 non-manifold edge", 0), 0u) << d.Summary();

  WarningLog log;
  const PreparedSolid p = PrepareSolid(pair);
  EXPECT_EQ(p.source, SolidSource::kWrapped);
  ExpectSolid(p.solid);
  // The wrap lies about offset outside the surface and bridges the 90° wedges at the shared edge (radius ~alpha).
  const double alpha = DefaultWrapAlpha(pair), offset = alpha / 30, area = 12 * s * s;
  EXPECT_NEAR(alpha, 3 * s / 40, 1e-15);  // a small part: its diagonal (3 s) / 40
  EXPECT_GT(Volume(p.solid), 2 * s * s * s);
  EXPECT_LT(Volume(p.solid), 2 * s * s * s + 1.5 * area * offset + 2 * alpha * alpha * s);
  EXPECT_TRUE(Mentions(p, "wrapped at 0.75 mm, offset 0.025 mm")) << p.Summary();
  EXPECT_TRUE(Mentions(p, "cannot be united into a manifold solid")) << p.Summary();
  // The surface is the given one (split at the edge), facing outward; never the wrap.
  EXPECT_EQ(p.surface.num_faces(), 24);
  ExpectFacesOutwardOf(p.surface, p.solid, 2 * offset);
  EXPECT_EQ(log.warnings().size(), 1u);
}

TEST(PrepareSolid, SelfIntersectingShellIsWrapped) {
  // A 10 mm fan box whose top centre vertex is pulled down through the bottom: one closed, oriented shell whose
  // inverted pyramid (the dent) crosses the bottom face; its tip pokes 2.5 mm out below.
  const double s = 0.01, depth = 0.0025;
  TriangleMesh box = MakeFanBox(s, s, s, 4);
  Vertices v = box.vertices();
  int top = -1;
  for (int i = 0; i < v.rows(); ++i)
    if (v(i, 2) == s && v(i, 0) == s / 2 && v(i, 1) == s / 2) top = i;
  ASSERT_GE(top, 0);
  v(top, 2) = -depth;
  const TriangleMesh dented(v, box.faces());
  EXPECT_TRUE(AnalyzeTopology(dented).is_solid());  // topologically fine: only the geometry is wrong
  EXPECT_GT(CountSelfIntersections(dented), 0);
  EXPECT_EQ(DiagnoseSolid(dented).planned.back().rfind("wrap it (", 0), 0u);

  WarningLog log;
  const PreparedSolid p = PrepareSolid(dented);
  EXPECT_EQ(p.source, SolidSource::kWrapped);
  ExpectSolid(p.solid);
  // What the surface encloses seen from outside: the box minus the dent above the bottom, plus the tip below it.
  const double h = s + depth, pyramid = s * s * h / 3, tip = pyramid * std::pow(depth / h, 3);
  const double enclosed = s * s * s - (pyramid - tip) + tip;
  const double alpha = DefaultWrapAlpha(dented), offset = alpha / 30;
  const double area = dented.surface_area();
  EXPECT_GT(Volume(p.solid), enclosed);
  // The wrap's offset, plus the fillets of radius ~alpha along the dent's concave edges (~4 · 1.4 s long).
  EXPECT_LT(Volume(p.solid), enclosed + 1.5 * area * offset + 6 * s * alpha * alpha);
  EXPECT_TRUE(Mentions(p, "self-intersecting face pair")) << p.Summary();
  EXPECT_EQ(p.surface.faces(), dented.faces());  // surface: the input as it is
}

TEST(PrepareSolid, HoleWhoseFillWouldCrossTheMeshIsWrappedShut) {
  // An open box (no top, 40 mm wide: 320 border edges) and a 2 mm cube sitting in the opening, half above it: the
  // planar fill of the opening would cut through the cube, so it is dropped and the solid is a wrap. A wrap at the
  // automatic 1 mm would enter the open top and wrap both sides of the walls (a shell ~0.07 mm thick, ~1 % of the
  // box); the automatic alpha is therefore raised to close the widest hole, and the solid is the box.
  const double s = 0.04;
  const TriangleMesh open = MakeFanBox(s, s, s, 80, 5);
  const TriangleMesh cube = Moved(MakeBox(0.002, 0.002, 0.002), {0.019, 0.019, 0.039});
  const TriangleMesh mesh = CombineShells({open, cube});

  WarningLog log;
  PreparedSolid p;
  const double seconds = Seconds([&] { p = PrepareSolid(mesh); });
  std::cout << "[ timing   ] open box with a crossing cube: " << seconds << " s (" << p.Summary() << ")\n";
  ASSERT_EQ(p.source, SolidSource::kWrapped) << p.Summary();
  ExpectSolid(p.solid);
  EXPECT_TRUE(Mentions(p, "closing 1 hole of 320 edges would cut through the mesh")) << p.Summary();
  // The box, the cube's top millimetre, a fillet of radius ~alpha around it (alpha ~ 24–34 mm over a 1 mm step:
  // < π α² · 1 mm / 3 ≈ 1.2 cm³) and the offset (1/30 mm over 80 cm²: 0.27 cm³).
  EXPECT_GT(Volume(p.solid), s * s * s);
  EXPECT_LT(Volume(p.solid), s * s * s + 4e-9 + 1.2e-6 + 1.5 * 0.27e-6);
  EXPECT_EQ(AnalyzeTopology(p.surface).boundary_edges, 320);  // contacts see the opening
  ExpectFacesAwayFrom(SplitShells(p.surface)[0], Eigen::Vector3d(0.02, 0.02, 0.02));
  ExpectFacesAwayFrom(SplitShells(p.surface)[1], Eigen::Vector3d(0.02, 0.02, 0.04));
  EXPECT_EQ(log.warnings().size(), 1u);

  // An explicit alpha is taken as it is: at 4 mm the ball enters the opening and wraps the walls as a sheet.
  SolidPreparationOptions options;
  options.wrap_alpha = 0.004;
  const PreparedSolid sheet = PrepareSolid(mesh, options);
  ExpectSolid(sheet.solid);
  EXPECT_LT(Volume(sheet.solid), 0.1 * s * s * s);
}

// ---- real meshes ---------------------------------------------------------------------------------------------------

TEST(PrepareSolid, CadConrodShellsAreUnited) {
  const TriangleMesh conrod = LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  const SolidDiagnosis d = DiagnoseSolid(conrod);
  EXPECT_EQ(d.shells, 3);
  EXPECT_EQ(d.holes, 0);
  EXPECT_GT(d.self_intersections, 0);
  EXPECT_EQ(d.planned, std::vector<std::string>{"unite 3 overlapping shells"});

  WarningLog log;
  PreparedSolid p;
  const double seconds = Seconds([&] { p = PrepareSolid(conrod); });
  std::cout << "[ timing   ] CAD con-rod (" << conrod.num_faces() << " triangles, 3 shells): PrepareSolid " << seconds
            << " s (" << p.Summary() << ")\n";
  EXPECT_EQ(p.source, SolidSource::kUnited);
  ExpectSolid(p.solid);
  EXPECT_EQ(SplitShells(p.solid).size(), 1u);
  // The shells overlap a little: the union is below the sum of their volumes (38.4885 cm³).
  const double volume_cm3 = Volume(p.solid) * 1e6;
  EXPECT_NEAR(volume_cm3, 38.4846, 1e-3);
  EXPECT_LT(volume_cm3, AnalyzeTopology(conrod).signed_volume * 1e6 - 1e-3);
  EXPECT_EQ(p.surface.faces(), p.solid.faces());
  EXPECT_TRUE(Mentions(p, "united 3 overlapping shells into 1 solid")) << p.Summary();
  ASSERT_EQ(log.warnings().size(), 1u);

  // Deterministic.
  const PreparedSolid again = PrepareSolid(conrod);
  EXPECT_EQ(again.solid.vertices(), p.solid.vertices());
  EXPECT_EQ(again.solid.faces(), p.solid.faces());
}

TEST(PrepareSolid, HexNutIsFlippedOutward) {
  const TriangleMesh nut = LoadMesh(TestData("hexnut_tn06_mm.obj"), "mm");
  EXPECT_TRUE(DiagnoseSolid(nut).inward);
  WarningLog log;
  PreparedSolid p;
  const double seconds = Seconds([&] { p = PrepareSolid(nut); });
  std::cout << "[ timing   ] hex nut (" << nut.num_faces() << " triangles): PrepareSolid " << seconds << " s\n";
  EXPECT_EQ(p.source, SolidSource::kRepaired);
  EXPECT_EQ(p.Summary(), "flipped every face outward");
  ExpectSolid(p.solid);
  EXPECT_NEAR(Volume(p.solid) * 1e6, 2.76911, 1e-4);
  ExpectFacesOutwardOf(p.surface, p.solid, 1e-5);
}

TriangleMesh MakeConrod20k() {
  ConrodParams params;
  params.circle_segments = 1324;  // 19,804 triangles
  return MakeConrod(params);
}

TEST(PrepareSolid, TimingOfA20kTrianglePart) {
  // Prints the cost of the offline preparation when no wrap is needed (the target: well under 1 s).
  const TriangleMesh part = MakeConrod20k();
  ASSERT_GT(part.num_faces(), 19000);
  ASSERT_LT(part.num_faces(), 21000);
  PreparedSolid given, flipped;
  const double t_given = Seconds([&] { given = PrepareSolid(part); });
  EXPECT_EQ(given.source, SolidSource::kAsGiven);
  const TriangleMesh inward = Inverted(part);
  double t_flipped = 0;
  {
    WarningLog log;
    t_flipped = Seconds([&] { flipped = PrepareSolid(inward); });
  }
  EXPECT_EQ(flipped.source, SolidSource::kRepaired);
  ExpectSolid(flipped.solid);
  EXPECT_NEAR(Volume(flipped.solid), Volume(part), 1e-12 * Volume(part));
  const double t_diagnose = Seconds([&] { DiagnoseSolid(part); });
  const double t_count = Seconds([&] { CountSelfIntersections(part); });
  std::cout << "[ timing   ] con-rod of " << part.num_faces() << " triangles: PrepareSolid as given " << t_given
            << " s, inward (repair) " << t_flipped << " s; DiagnoseSolid " << t_diagnose
            << " s; CountSelfIntersections " << t_count << " s\n";
}

// The wrap's cost, for the record (tens of seconds: run with --gtest_also_run_disabled_tests).
TEST(PrepareSolid, DISABLED_TimingOfTheWrap) {
  const TriangleMesh cad = LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  const TriangleMesh fine = MakeConrod20k();
  const TriangleMesh coarse = MakeConrod();
  for (const auto& [name, part, volume] : {std::make_tuple("CAD con-rod", &cad, Volume(PrepareSolid(cad).solid)),
                                           std::make_tuple("con-rod (96 segments)", &coarse, Volume(coarse)),
                                           std::make_tuple("con-rod (1324 segments)", &fine, Volume(fine))}) {
    const double alpha = DefaultWrapAlpha(*part);
    TriangleMesh wrap;
    const double seconds = Seconds([&] { wrap = AlphaWrap(*part, alpha, alpha / 30); });
    ExpectSolid(wrap);
    std::cout << "[ timing   ] AlphaWrap of the " << name << " (" << part->num_faces() << " triangles) at "
              << alpha * 1e3 << " mm: " << seconds << " s, " << wrap.num_faces() << " triangles, volume +"
              << 100 * (Volume(wrap) / volume - 1) << " %\n";
  }
}

// ---- errors and the smaller functions ---------------------------------------------------------------------------

TEST(PrepareSolid, RejectsWhatCannotBeMadeSolid) {
  BESTPICK_EXPECT_THROWS_MESSAGE(PrepareSolid(TriangleMesh()), InputError, "the part mesh has no triangles");
  // Every face degenerate.
  Vertices v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  Faces f(2, 3);
  f << 0, 1, 2, 0, 0, 1;
  {
    WarningLog log;
    BESTPICK_EXPECT_THROWS_MESSAGE(PrepareSolid(TriangleMesh(v, f)), InputError, "no usable triangles|no surface area");
  }
  SolidPreparationOptions options;
  options.wrap_alpha = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(PrepareSolid(MakeBox(), options), InputError, "wrap_alpha must be finite and >= 0");
  options = {};
  options.max_hole_edges = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(DiagnoseSolid(MakeBox(), options), InputError, "max_hole_edges must be >= 0");
}

TEST(AlphaWrap, ClosedOutwardAndGuarded) {
  const TriangleMesh box = MakeBox(0.02, 0.02, 0.02);
  const TriangleMesh wrap = AlphaWrap(box, 0.004, 0.0002);
  ExpectSolid(wrap);
  EXPECT_GT(Volume(wrap), 8e-6);
  EXPECT_LT(Volume(wrap), 8e-6 + 2 * 24e-4 * 0.0002);
  BESTPICK_EXPECT_THROWS_MESSAGE(AlphaWrap(box, 0, 1e-4), InputError, "alpha must be finite and > 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(AlphaWrap(box, 1e-3, -1), InputError, "offset must be finite and > 0");
  BESTPICK_EXPECT_THROWS_MESSAGE(AlphaWrap(TriangleMesh(), 1e-3, 1e-4), InputError, "no triangles");
  BESTPICK_EXPECT_THROWS_MESSAGE(AlphaWrap(MakeBox(1, 1, 1), 1e-5, 1e-6), InputError,
                                 "million triangles.*use a wrap alpha of at least 2\\.4 mm");
}

TEST(CountSelfIntersections, CountsCrossingPairsUpToTheLimit) {
  const TriangleMesh box = MakeBox();
  EXPECT_EQ(CountSelfIntersections(box), 0);
  // An STL-like copy with every corner apart is welded first: still no self-intersection.
  Vertices v(36, 3);
  Faces f(12, 3);
  for (int i = 0; i < 12; ++i)
    for (int c = 0; c < 3; ++c) {
      v.row(3 * i + c) = box.corner(i, c).transpose();
      f(i, c) = 3 * i + c;
    }
  EXPECT_EQ(CountSelfIntersections(TriangleMesh(v, f)), 0);
  const TriangleMesh crossing = CombineShells({box, Moved(box, {0.5, 0.25, 0.25})});
  const int all = CountSelfIntersections(crossing);
  EXPECT_GT(all, 3);
  EXPECT_EQ(CountSelfIntersections(crossing, 3), 3);
  // Boxes that only touch along a face count too (their faces meet without sharing a vertex).
  EXPECT_GT(CountSelfIntersections(CombineShells({box, Moved(box, {1, 0, 0})})), 0);
  BESTPICK_EXPECT_THROWS_MESSAGE(CountSelfIntersections(box, 0), InputError, "max_pairs must be >= 1");
}

TEST(DefaultWrapAlpha, MillimetreSmallPartAndBudget) {
  EXPECT_NEAR(DefaultWrapAlpha(MakeBox(0.03, 0.03, 0.03)), 1e-3, 1e-15);                        // 1 mm
  EXPECT_NEAR(DefaultWrapAlpha(MakeBox(0.01, 0.01, 0.01)), 0.01 * std::sqrt(3.0) / 40, 1e-15);  // diagonal / 40
  // The triangle budget: 2 · area / alpha² = 20,000.
  EXPECT_NEAR(DefaultWrapAlpha(MakeBox(0.1, 0.1, 0.1)), std::sqrt(2 * 0.06 / 20000), 1e-15);
  EXPECT_NEAR(DefaultWrapAlpha(MakeBox(1, 1, 1)), std::sqrt(2 * 6.0 / 20000), 1e-15);
  EXPECT_STREQ(SolidSourceName(SolidSource::kWrapped), "wrapped");
}

}  // namespace
}  // namespace bestpick::mesh
