#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/repair.hpp"
#include "bestpick/mesh/topology.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::MakeBox;
using testing::ScratchDir;
using testing::TestData;

// Every triangle with its own three vertices, as STL stores them.
TriangleMesh Unwelded(const TriangleMesh& mesh) {
  Vertices v(3 * mesh.num_faces(), 3);
  Faces f(mesh.num_faces(), 3);
  for (int i = 0; i < mesh.num_faces(); ++i)
    for (int c = 0; c < 3; ++c) {
      v.row(3 * i + c) = mesh.corner(i, c).transpose();
      f(i, c) = 3 * i + c;
    }
  return TriangleMesh(v, f);
}

TriangleMesh WithFaces(const TriangleMesh& mesh, const Faces& faces) { return TriangleMesh(mesh.vertices(), faces); }

TEST(TriangleMesh, RejectsNonFiniteAndOutOfRange) {
  Vertices v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 0, std::numeric_limits<double>::quiet_NaN(), 0;
  Faces f(1, 3);
  f << 0, 1, 2;
  BESTPICK_EXPECT_THROWS_MESSAGE(TriangleMesh(v, f), InputError, "vertex 2 has a non-finite coordinate");
  v(2, 1) = 1;
  f << 0, 1, 3;
  BESTPICK_EXPECT_THROWS_MESSAGE(TriangleMesh(v, f), InputError, "face 0 refers to vertex 3");
}

TEST(MassProperties, UnitCubeAndBox) {
  const MassProperties cube = ComputeMassProperties(MakeBox());
  EXPECT_NEAR(cube.volume, 1.0, 1e-14);
  EXPECT_LT((cube.center_of_mass - Eigen::Vector3d(0.5, 0.5, 0.5)).norm(), 1e-14);
  EXPECT_NEAR(cube.surface_area, 6.0, 1e-14);

  // A box far from the origin: the inertia of a cuboid about its centre is m/12 · (b² + c²), ...
  const double a = 0.3, b = 0.2, c = 0.1;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(100, -50, 20);
  const MassProperties box = ComputeMassProperties(MakeBox(a, b, c).Transformed(far));
  const double volume = a * b * c;
  EXPECT_NEAR(box.volume, volume, 1e-12 * volume);
  EXPECT_LT((box.center_of_mass - Eigen::Vector3d(100 + a / 2, -50 + b / 2, 20 + c / 2)).norm(), 1e-10);
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected.diagonal() << volume / 12 * (b * b + c * c), volume / 12 * (a * a + c * c), volume / 12 * (a * a + b * b);
  EXPECT_LT((box.inertia - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.maxCoeff());
  EXPECT_NEAR(MaxRadius(MakeBox(a, b, c), Eigen::Vector3d(a / 2, b / 2, c / 2)), 0.5 * std::sqrt(a * a + b * b + c * c),
              1e-15);
}

TEST(MassProperties, RotationInvariantVolumeAndRotatedInertia) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const TriangleMesh box = MakeBox(0.3, 0.2, 0.1);
  const MassProperties a = ComputeMassProperties(box), b = ComputeMassProperties(box.Transformed(pose));
  EXPECT_NEAR(a.volume, b.volume, 1e-15);
  const Eigen::Matrix3d rotated = pose.linear() * a.inertia * pose.linear().transpose();
  EXPECT_LT((b.inertia - rotated).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(MassProperties, InwardNormalsStillMeasureTheSolid) {
  TriangleMesh box = MakeBox(2, 1, 1);
  Faces flipped = box.faces();
  flipped.col(1).swap(flipped.col(2));
  SetLogHandler([](LogLevel, const std::string&) {});
  const MassProperties props = ComputeMassProperties(WithFaces(box, flipped));
  SetLogHandler(nullptr);
  EXPECT_NEAR(props.volume, 2.0, 1e-14);
  EXPECT_LT(AnalyzeTopology(WithFaces(box, flipped)).signed_volume, 0);
}

TEST(MassProperties, OpenMeshHasNoVolumeButAnAreaCentroid) {
  const TriangleMesh box = MakeBox();
  const TriangleMesh open = WithFaces(box, box.faces().topRows(10));  // the side at x = 0 lost
  const TopologyReport t = AnalyzeTopology(open);
  EXPECT_FALSE(t.is_closed());
  EXPECT_EQ(t.boundary_edges, 4);
  BESTPICK_EXPECT_THROWS_MESSAGE(ComputeMassProperties(open), InputError, "closed.*open \\(4 boundary edges\\)");
  std::string warning;
  SetLogHandler([&](LogLevel, const std::string& m) { warning = m; });
  const Eigen::Vector3d centroid = CenterOfMass(open);
  SetLogHandler(nullptr);
  EXPECT_NE(warning.find("area centroid"), std::string::npos);
  // Five unit faces remain; their centres have x = 0.5 (four of them) and 1 (the side at x = 1).
  EXPECT_LT((centroid - Eigen::Vector3d(0.6, 0.5, 0.5)).norm(), 1e-14);
}

TEST(Topology, ClosedOrientedDegenerateDuplicateNonManifold) {
  const TriangleMesh box = MakeBox();
  EXPECT_TRUE(AnalyzeTopology(box).is_solid());
  EXPECT_EQ(AnalyzeTopology(box).num_edges, 18);

  Faces f = box.faces();
  std::swap(f(3, 1), f(3, 2));  // one face flipped
  const TopologyReport flipped = AnalyzeTopology(WithFaces(box, f));
  EXPECT_TRUE(flipped.is_closed());
  EXPECT_FALSE(flipped.is_oriented());
  EXPECT_EQ(flipped.inconsistent_edges, 3);

  Faces extra(14, 3);
  extra << box.faces(), 0, 1, 1, 2, 0, 1;  // a degenerate face, and a third face on edge 0-1... plus duplicate below
  const TopologyReport bad = AnalyzeTopology(WithFaces(box, extra));
  EXPECT_EQ(bad.degenerate_faces, 1);
  EXPECT_EQ(bad.duplicate_faces, 1);  // (2, 0, 1) repeats face 0 (0, 2, 1) on the same vertices
  EXPECT_GE(bad.non_manifold_edges, 1);
  EXPECT_FALSE(bad.is_solid());
}

TEST(Weld, ExactAndTolerance) {
  const TriangleMesh soup = Unwelded(MakeBox());
  EXPECT_EQ(soup.num_vertices(), 36);
  EXPECT_FALSE(AnalyzeTopology(soup).is_closed());
  int removed = 0;
  const TriangleMesh welded = WeldVertices(soup, 0.0, &removed);
  EXPECT_EQ(welded.num_vertices(), 8);
  EXPECT_EQ(removed, 28);
  EXPECT_TRUE(AnalyzeTopology(welded).is_solid());

  Vertices noisy = soup.vertices();
  for (int i = 0; i < noisy.rows(); ++i) noisy(i, 0) += (i % 3) * 1e-9;
  const TriangleMesh jittered(noisy, soup.faces());
  EXPECT_GT(WeldVertices(jittered).num_vertices(), 8);
  EXPECT_EQ(WeldVertices(jittered, 1e-7).num_vertices(), 8);
}

TEST(Repair, FixesSoupHoleFlipAndJunk) {
  SetLogHandler([](LogLevel, const std::string&) {});
  const TriangleMesh box = MakeBox(0.1, 0.1, 0.1);
  Faces f(13, 3);
  f << box.faces().topRows(11), box.faces().row(0), 0, 0, 1;  // face 11 lost (a hole), a duplicate, a degenerate
  std::swap(f(4, 1), f(4, 2));                                // and one face flipped
  RepairReport report;
  const TriangleMesh repaired = RepairMesh(Unwelded(WithFaces(box, f)), {}, &report);
  SetLogHandler(nullptr);
  const TopologyReport t = AnalyzeTopology(repaired);
  EXPECT_TRUE(t.is_solid()) << t.Summary() << " after " << report.Summary();
  EXPECT_NEAR(ComputeMassProperties(repaired).volume, 1e-3, 1e-15);
  EXPECT_GT(report.welded_vertices, 0);
  EXPECT_EQ(report.removed_faces, 2);
  EXPECT_EQ(report.filled_holes, 1);
  EXPECT_EQ(report.added_faces, 1);
  EXPECT_TRUE(report.changed());
  EXPECT_NE(report.Summary().find("filled holes: 1"), std::string::npos);
}

TEST(Repair, SoundMeshComesBackUnchanged) {
  const TriangleMesh box = MakeBox();
  RepairReport report;
  const TriangleMesh same = RepairMesh(box, {}, &report);
  EXPECT_FALSE(report.changed());
  EXPECT_EQ(report.Summary(), "nothing to repair");
  EXPECT_EQ(same.vertices(), box.vertices());
  EXPECT_EQ(same.faces(), box.faces());
}

TEST(Repair, InsideOutClosedMeshIsFlippedOutwards) {
  const TriangleMesh box = MakeBox();
  Faces flipped = box.faces();
  flipped.col(1).swap(flipped.col(2));
  RepairReport report;
  const TriangleMesh repaired = RepairMesh(WithFaces(box, flipped), {}, &report);
  EXPECT_TRUE(report.flipped_to_outward);
  EXPECT_TRUE(AnalyzeTopology(repaired).is_solid());
}

TEST(MeshIo, SaveLoadRoundTripInEveryFormat) {
  ScratchDir dir;
  const TriangleMesh box = MakeBox(0.25, 0.5, 0.125);  // exactly representable in float32
  for (const std::string name : {"box.ply", "box.stl", "box.obj"}) {
    SaveMesh(box, dir.file(name));
    const TriangleMesh back = LoadMesh(dir.file(name));
    EXPECT_EQ(back.num_vertices(), 8) << name;
    EXPECT_EQ(back.num_faces(), 12) << name;
    EXPECT_TRUE(AnalyzeTopology(back).is_solid()) << name;
    EXPECT_DOUBLE_EQ(ComputeMassProperties(back).volume, 0.25 * 0.5 * 0.125) << name;
  }
  EXPECT_EQ(dir.num_entries(), 3);
  BESTPICK_EXPECT_THROWS_MESSAGE(SaveMesh(box, dir.file("box.xyz")), InputError,
                                 "box.xyz: cannot save a mesh as '.xyz'");
  EXPECT_EQ(dir.num_entries(), 3);  // nothing partial left behind
}

TEST(MeshIo, UnitsScaleTheMesh) {
  ScratchDir dir;
  SaveMesh(MakeBox(10, 20, 30), dir.file("box_mm.stl"));
  const TriangleMesh mm = LoadMesh(dir.file("box_mm.stl"), "mm");
  EXPECT_LT((mm.bounds().sizes() - Eigen::Vector3d(0.01, 0.02, 0.03)).norm(), 1e-12);
  const TriangleMesh inch = LoadMesh(dir.file("box_mm.stl"), "inch");
  EXPECT_NEAR(inch.bounds().sizes().x(), 0.254, 1e-12);
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("box_mm.stl"), "furlong"), InputError,
                                 "box_mm.stl: unit: expected one of m, cm, mm, inch; got 'furlong'");
  MeshLoadOptions options;
  options.scale = -1;
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("box_mm.stl"), options), InputError, "scale must be finite and > 0");
}

TEST(MeshIo, ConrodCadInchIsClosedWithKnownVolume) {
  const TriangleMesh conrod = LoadMesh(TestData("conrod_cad_inch.stl"), "inch");
  EXPECT_EQ(conrod.num_faces(), 1044);
  EXPECT_TRUE(AnalyzeTopology(conrod).is_closed());
  const double volume_cm3 = ComputeMassProperties(conrod).volume * 1e6;
  EXPECT_NEAR(volume_cm3, 38.5, 0.385);  // tests/data/PROVENANCE.md: 38.5 cm³ ± 1 %
  const Eigen::Vector3d extents_mm = conrod.bounds().sizes() * 1e3;
  EXPECT_NEAR(extents_mm.x(), 142.5, 0.5);
  EXPECT_NEAR(extents_mm.y(), 20.0, 0.5);
  EXPECT_NEAR(extents_mm.z(), 50.0, 0.5);
}

TEST(MeshIo, HexNutObjInMillimetres) {
  const TriangleMesh nut = LoadMesh(TestData("hexnut_tn06_mm.obj"), "mm");
  EXPECT_EQ(nut.num_faces(), 4400);
  const Eigen::Vector3d extents_mm = nut.bounds().sizes() * 1e3;
  EXPECT_NEAR(extents_mm.x(), 24.0, 0.5);
  EXPECT_NEAR(extents_mm.y(), 20.8, 0.5);
  EXPECT_NEAR(extents_mm.z(), 7.8, 0.5);
}

std::string BinaryStlWithOneTriangle(float x0) {
  std::string out(80, ' ');
  const std::uint32_t n = 1;
  out.append(reinterpret_cast<const char*>(&n), 4);
  const float values[12] = {0, 0, 1, x0, 0, 0, 1, 0, 0, 0, 1, 0};
  out.append(reinterpret_cast<const char*>(values), sizeof(values));
  out.append(2, '\0');
  return out;
}

TEST(MeshIo, BadInputsNameTheFileAndTheProblem) {
  ScratchDir dir;
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("missing.stl")), InputError, "missing.stl: no such file");

  dir.write("empty.stl", "");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("empty.stl")), InputError, "empty.stl: file is empty");

  const std::string prose = "This is a shopping list.\nEggs, milk, bread.\n";
  for (const std::string name : {"notes.stl", "notes.ply", "notes.txt", "notes.off"}) {
    dir.write(name, prose);
    BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file(name)), InputError,
                                   name + ": (not a readable mesh|the file holds no triangles)");
  }
  dir.write("notes.obj", prose);  // OBJ ignores unknown lines: it reads as a file with no triangles
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("notes.obj")), InputError,
                                 "notes.obj: (not a readable mesh|the file holds no triangles)");

  dir.write("nan.stl", BinaryStlWithOneTriangle(std::numeric_limits<float>::quiet_NaN()));
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("nan.stl")), InputError,
                                 "nan.stl: vertex [0-9]+ has a non-finite coordinate");
  dir.write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("nan.obj")), InputError,
                                 "nan.obj: (vertex 1 has a non-finite coordinate|not a readable mesh)");

  dir.write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("points.obj")), InputError,
                                 "points.obj: (the file holds no triangles|not a readable mesh)");
  dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.file("lines.obj")), InputError,
                                 "lines.obj: (the file holds no triangles|not a readable mesh)");

  BESTPICK_EXPECT_THROWS_MESSAGE(LoadMesh(dir.path_string()), InputError, "not a regular file");
}

}  // namespace
}  // namespace bestpick::mesh
