#include "bestpick/mesh/conrod.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/topology.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The con-rod's exact (curved) area and first moment ∫x dA, from Green's theorem on its designed outline (the sharp
// style of docs/any-part.md, "The demo part"): arcs of the two bosses joined by straight shank edges; and the
// pocket trapezoid. Independent of the polygonisation.
struct Analytic {
  double outline_area = 0, outline_qx = 0;
  double pocket_area = 0, pocket_qx = 0;
  double big_arc = 0, small_arc = 0;  // angles the outline runs along each boss [rad]
  double volume = 0, com_x = 0;
  double perimeter = 0;  // of outline, bores and pocket, for the float32 rounding slack
};

Analytic ComputeAnalytic(const ConrodParams& p) {
  const double lc = p.center_distance, r1 = p.big_outer_radius, r2 = p.small_outer_radius;
  const Eigen::Vector2d p1(std::sqrt(r1 * r1 - p.shank_half_width_big * p.shank_half_width_big),
                           p.shank_half_width_big);
  const Eigen::Vector2d p2(lc - std::sqrt(r2 * r2 - p.shank_half_width_small * p.shank_half_width_small),
                           p.shank_half_width_small);
  const double b1 = std::atan2(p1.y(), p1.x()), b2 = std::atan2(p2.y(), p2.x() - lc);
  Analytic a;
  const auto arc = [&](double cx, double r, double from, double to) {  // counter-clockwise, centre on y = 0
    a.outline_area += 0.5 * (r * cx * (std::sin(to) - std::sin(from)) + r * r * (to - from));
    const auto cube = [](double t) { return std::sin(t) - std::pow(std::sin(t), 3) / 3; };
    a.outline_qx +=
        0.5 * r *
        (cx * cx * (std::sin(to) - std::sin(from)) +
         cx * r * ((to - from) + 0.5 * (std::sin(2 * to) - std::sin(2 * from))) + r * r * (cube(to) - cube(from)));
    a.perimeter += r * (to - from);
  };
  const auto segment = [&](const Eigen::Vector2d& s, const Eigen::Vector2d& e, double* area, double* qx) {
    *area += 0.5 * (s.x() * e.y() - e.x() * s.y());
    *qx += (e.y() - s.y()) * (s.x() * s.x() + s.x() * e.x() + e.x() * e.x()) / 6;
    a.perimeter += (e - s).norm();
  };
  const auto mirror = [](const Eigen::Vector2d& q) { return Eigen::Vector2d(q.x(), -q.y()); };
  arc(0, r1, b1, 2 * kPi - b1);
  segment(mirror(p1), mirror(p2), &a.outline_area, &a.outline_qx);
  arc(lc, r2, -b2, b2);
  segment(p2, p1, &a.outline_area, &a.outline_qx);
  a.big_arc = 2 * kPi - 2 * b1;
  a.small_arc = 2 * b2;

  // Pocket: the upper shank edge moved down by flange_width along its normal, cut at x = r1 and x = lc − r2.
  const Eigen::Vector2d d = (p2 - p1).normalized();
  const Eigen::Vector2d inward(d.y(), -d.x());             // the edge runs left to right, so the shank is on its right
  const Eigen::Vector2d q = p1 + p.flange_width * inward;  // a point of the inset line
  const auto inset_y = [&](double x) { return q.y() + (x - q.x()) * d.y() / d.x(); };
  const std::vector<Eigen::Vector2d> pocket = {
      {r1, -inset_y(r1)}, {lc - r2, -inset_y(lc - r2)}, {lc - r2, inset_y(lc - r2)}, {r1, inset_y(r1)}};
  for (size_t i = 0; i < pocket.size(); ++i)
    segment(pocket[i], pocket[(i + 1) % pocket.size()], &a.pocket_area, &a.pocket_qx);
  a.perimeter += 2 * kPi * (p.big_bore_radius + p.small_bore_radius);

  const double bores_area = kPi * (p.big_bore_radius * p.big_bore_radius + p.small_bore_radius * p.small_bore_radius);
  const double bores_qx = kPi * p.small_bore_radius * p.small_bore_radius * lc;
  a.volume = p.thickness * (a.outline_area - bores_area) - (p.thickness - p.web_thickness) * a.pocket_area;
  a.com_x = (p.thickness * (a.outline_qx - bores_qx) - (p.thickness - p.web_thickness) * a.pocket_qx) / a.volume;
  return a;
}

// A polygon inscribed in an arc of angle θ and radius r, with edges of at most φ, misses less than θ r² φ² / 12.
// The outline's arc edges are at most 1.5 steps long, the bores' exactly one step; float32 rounding moves each
// boundary by at most ~1e-8 m.
void ExpectVolumeNearAnalytic(const ConrodParams& p, double volume) {
  const Analytic a = ComputeAnalytic(p);
  const double step = 2 * kPi / p.circle_segments;
  const double outline_loss =
      (a.big_arc * std::pow(p.big_outer_radius, 2) + a.small_arc * std::pow(p.small_outer_radius, 2)) *
      std::pow(1.5 * step, 2) / 12;
  const double bore_loss =
      2 * kPi * (std::pow(p.big_bore_radius, 2) + std::pow(p.small_bore_radius, 2)) * step * step / 12;
  const double rounding = p.thickness * a.perimeter * 1e-8;
  EXPECT_GT(volume, a.volume - p.thickness * outline_loss - rounding);
  EXPECT_LT(volume, a.volume + p.thickness * bore_loss + rounding);
}

// Exactly representable in float32 (normal range): at most 24 significant bits. Checked without a float round trip,
// which GCC 12.2 at -O2 can fold away when it vectorises it (see RoundToFloat in conrod.cpp).
bool IsFloat32(double x) {
  if (x == 0) return true;
  int exponent = 0;
  const double mantissa = std::ldexp(std::frexp(std::fabs(x), &exponent), 24);  // in [2^23, 2^24)
  return exponent > -125 && exponent <= 128 && mantissa == std::floor(mantissa);
}

TEST(ConrodTest, DefaultIsSolid) {
  const TriangleMesh m = MakeConrod();
  const TopologyReport report = AnalyzeTopology(m);
  EXPECT_TRUE(report.is_solid()) << report.Summary();
  EXPECT_EQ(report.boundary_edges, 0);
  EXPECT_EQ(report.non_manifold_edges, 0);
  // Two through-holes: genus 2, Euler characteristic V − E + F = V − F/2 = −2 (no T-junctions, no stray pieces).
  EXPECT_EQ(m.num_vertices() - m.num_faces() / 2, -2);
}

TEST(ConrodTest, DefaultExtents) {
  const ConrodParams p;
  const Eigen::AlignedBox3d box = MakeConrod(p).bounds();
  // circle_segments = 96 is a multiple of 4: the extreme points of the bosses are vertices.
  const double eps = 1e-8;
  EXPECT_NEAR(box.min().x(), -p.big_outer_radius, eps);
  EXPECT_NEAR(box.max().x(), p.center_distance + p.small_outer_radius, eps);
  EXPECT_NEAR(box.min().y(), -p.big_outer_radius, eps);
  EXPECT_NEAR(box.max().y(), p.big_outer_radius, eps);
  EXPECT_NEAR(box.min().z(), -p.thickness / 2, eps);
  EXPECT_NEAR(box.max().z(), p.thickness / 2, eps);
  EXPECT_NEAR(box.sizes().x(), p.big_outer_radius + p.center_distance + p.small_outer_radius, eps);
}

TEST(ConrodTest, DefaultVolumeAndCenterOfMass) {
  const ConrodParams p;
  const MassProperties props = ComputeMassProperties(MakeConrod(p));
  ExpectVolumeNearAnalytic(p, props.volume);
  EXPECT_NEAR(props.volume, ComputeAnalytic(p).volume, 2e-3 * props.volume);
  EXPECT_NEAR(props.center_of_mass.y(), 0, 1e-9);
  EXPECT_NEAR(props.center_of_mass.z(), 0, 1e-9);
  EXPECT_GT(props.center_of_mass.x(), p.big_bore_radius);
  EXPECT_LT(props.center_of_mass.x(), p.center_distance - p.small_bore_radius);
  EXPECT_NEAR(props.center_of_mass.x(), ComputeAnalytic(p).com_x, 5e-4);
}

TEST(ConrodTest, FineMeshConvergesToAnalyticVolume) {
  ConrodParams p;
  p.circle_segments = 2048;
  const TriangleMesh m = MakeConrod(p);
  ASSERT_TRUE(AnalyzeTopology(m).is_solid());
  const MassProperties props = ComputeMassProperties(m);
  ExpectVolumeNearAnalytic(p, props.volume);
  EXPECT_NEAR(props.volume, ComputeAnalytic(p).volume, 1e-5 * props.volume);
  EXPECT_NEAR(props.center_of_mass.x(), ComputeAnalytic(p).com_x, 2e-6);
}

TEST(ConrodTest, PocketFloorHasThePocketArea) {
  // The pocket is a polygon with straight edges: its floor (z = ±web/2) has the trapezoid's area up to rounding.
  const ConrodParams p;
  const TriangleMesh m = MakeConrod(p);
  const double z_web = static_cast<float>(p.web_thickness / 2);
  double top = 0, bottom = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d n = m.face_normal(f);
    if (m.corner(f, 0).z() == z_web && m.corner(f, 1).z() == z_web && m.corner(f, 2).z() == z_web) {
      EXPECT_NEAR(n.z(), 1, 1e-12);
      top += m.face_area(f);
    }
    if (m.corner(f, 0).z() == -z_web && m.corner(f, 1).z() == -z_web && m.corner(f, 2).z() == -z_web) {
      EXPECT_NEAR(n.z(), -1, 1e-12);
      bottom += m.face_area(f);
    }
  }
  const double expected = ComputeAnalytic(p).pocket_area;
  EXPECT_GT(expected, 0);
  EXPECT_NEAR(top, expected, 1e-6 * expected);
  EXPECT_NEAR(bottom, expected, 1e-6 * expected);
}

TEST(ConrodTest, OtherParametersAreSolid) {
  std::vector<ConrodParams> cases(5);
  cases[0].circle_segments = 8;
  cases[1].circle_segments = 37;  // not a multiple of 4, arcs cut off the grid
  cases[2].shank_half_width_big = 0.02;
  cases[2].shank_half_width_small = 0.012;
  cases[3].flange_width = 0.0015;
  cases[3].web_thickness = 0.002;
  cases[4].center_distance = 0.3;  // long shank: many edge subdivisions
  cases[4].shank_half_width_small = 0.014;
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    const TriangleMesh m = MakeConrod(cases[i]);
    const TopologyReport report = AnalyzeTopology(m);
    EXPECT_TRUE(report.is_solid()) << report.Summary();
    EXPECT_EQ(m.num_vertices() - m.num_faces() / 2, -2);
    ExpectVolumeNearAnalytic(cases[i], ComputeMassProperties(m).volume);
  }
}

TEST(ConrodTest, DeterministicAndFloat32) {
  ASSERT_FALSE(IsFloat32(0.1));  // the check itself can fail
  ASSERT_TRUE(IsFloat32(0.1f));
  const TriangleMesh a = MakeConrod(), b = MakeConrod();
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  EXPECT_EQ(std::memcmp(a.vertices().data(), b.vertices().data(), sizeof(double) * a.vertices().size()), 0);
  EXPECT_EQ(std::memcmp(a.faces().data(), b.faces().data(), sizeof(std::int32_t) * a.faces().size()), 0);
  for (Eigen::Index i = 0; i < a.vertices().size(); ++i)
    ASSERT_TRUE(IsFloat32(a.vertices().data()[i])) << "coordinate " << i << " = " << a.vertices().data()[i];
}

TEST(ConrodTest, Wireframe) {
  const ConrodParams p;
  const Wireframe w = ConrodWireframe(p);
  ASSERT_EQ(w.num_segments(), 5);
  for (const Segment& s : w.segments()) {
    EXPECT_EQ(s.a.z(), 0);
    EXPECT_EQ(s.b.z(), 0);
  }
  const double r_big = (p.big_bore_radius + p.big_outer_radius) / 2;
  const double r_small = (p.small_bore_radius + p.small_outer_radius) / 2;
  const std::vector<Segment>& s = w.segments();
  // Along the shank axis.
  EXPECT_NEAR((s[0].a - Eigen::Vector3d(r_big, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((s[0].b - Eigen::Vector3d(p.center_distance - r_small, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(s[0].length(), p.center_distance - r_small - r_big, 1e-15);
  // Around the back of the big-end ring, a chain 45° → 135° → 225° → 315°.
  for (int i = 1; i <= 3; ++i) {
    EXPECT_NEAR(s[i].length(), r_big * std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(s[i].a.head<2>().norm(), r_big, 1e-15);
    EXPECT_NEAR(s[i].b.head<2>().norm(), r_big, 1e-15);
    if (i < 3) EXPECT_NEAR((s[i].b - s[i + 1].a).norm(), 0, 1e-15);
  }
  EXPECT_NEAR(s[1].a.x(), r_big / std::sqrt(2.0), 1e-15);
  EXPECT_GT(s[1].a.y(), 0);
  EXPECT_NEAR((0.5 * (s[2].a + s[2].b) - Eigen::Vector3d(-r_big / std::sqrt(2.0), 0, 0)).norm(), 0, 1e-15);
  EXPECT_LT(s[3].b.y(), 0);
  EXPECT_GT(s[3].b.x(), 0);
  // Across the small-end tip, +60° → −60°.
  EXPECT_NEAR(s[4].length(), r_small * std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(s[4].a.x(), p.center_distance + r_small / 2, 1e-15);
  EXPECT_GT(s[4].a.y(), 0);
  EXPECT_NEAR(s[4].b.y(), -s[4].a.y(), 1e-15);
}

// Both MakeConrod and ConrodWireframe reject `p` with an InputError whose message matches `pattern`.
void ExpectRejected(const ConrodParams& p, const std::string& pattern) {
  SCOPED_TRACE(pattern);
  BESTPICK_EXPECT_THROWS_MESSAGE(MakeConrod(p), InputError, pattern);
  BESTPICK_EXPECT_THROWS_MESSAGE(ConrodWireframe(p), InputError, pattern);
}

TEST(ConrodTest, BadParametersThrow) {
  const auto with = [](const std::function<void(ConrodParams&)>& change) {
    ConrodParams p;
    change(p);
    return p;
  };
  ExpectRejected(with([](ConrodParams& p) { p.center_distance = std::nan(""); }), "center_distance");
  ExpectRejected(with([](ConrodParams& p) { p.thickness = 0; }), "thickness = 0");
  ExpectRejected(with([](ConrodParams& p) { p.big_bore_radius = -0.01; }), "big_bore_radius = -0.01");
  ExpectRejected(with([](ConrodParams& p) { p.flange_width = INFINITY; }), "flange_width = inf");
  ExpectRejected(with([](ConrodParams& p) { p.circle_segments = 7; }), "circle_segments = 7");
  ExpectRejected(with([](ConrodParams& p) { p.big_bore_radius = p.big_outer_radius; }), "big_bore_radius = 0.031");
  ExpectRejected(with([](ConrodParams& p) { p.small_bore_radius = 0.02; }), "small_bore_radius = 0.02");
  ExpectRejected(with([](ConrodParams& p) { p.shank_half_width_big = 0.031; }), "shank_half_width_big = 0.031");
  ExpectRejected(with([](ConrodParams& p) { p.shank_half_width_small = 0.016; }), "shank_half_width_small = 0.016");
  ExpectRejected(with([](ConrodParams& p) { p.flange_width = 0.009; }), "flange_width = 0.009");
  ExpectRejected(with([](ConrodParams& p) { p.web_thickness = p.thickness; }), "web_thickness = 0.022");
  ExpectRejected(with([](ConrodParams& p) { p.center_distance = 0.05; }), "center_distance = 0.05");
  // A shank so wide at the big end that its edge runs back into the boss.
  ExpectRejected(with([](ConrodParams& p) {
                   p.shank_half_width_big = 0.0305;
                   p.shank_half_width_small = 0.005;
                 }),
                 "cuts into the big-end boss");
  // Flanges narrower than the shank half-width, but a steep shank edge leaves no pocket at the small end.
  ExpectRejected(with([](ConrodParams& p) {
                   p.shank_half_width_big = 0.02;
                   p.shank_half_width_small = 0.002;
                   p.flange_width = 0.00199;
                 }),
                 "no room for the pocket");
}

// --- the filleted style ------------------------------------------------------------------------------------------

TEST(ConrodFilletedTest, IsAFineClosedSolidOfTheSameOutline) {
  const ConrodParams p = ConrodParams::Demo();
  const TriangleMesh m = MakeConrod(p);
  const TopologyReport report = AnalyzeTopology(m);
  EXPECT_TRUE(report.is_solid()) << report.Summary();
  EXPECT_EQ(report.boundary_edges, 0);
  EXPECT_EQ(report.non_manifold_edges, 0);
  EXPECT_EQ(m.num_vertices() - m.num_faces() / 2, -2);  // genus 2: the two bores
  EXPECT_GT(m.num_faces(), 20000);                      // fine enough for the contact rule
  for (int f = 0; f < m.num_faces(); ++f) ASSERT_GT(m.face_area(f), 1e-12) << "face " << f;
  // The outline is the sharp one's at the parting plane (the draft makes z = 0 the widest): the same extents.
  const Eigen::AlignedBox3d box = m.bounds();
  EXPECT_NEAR(box.min().x(), -p.big_outer_radius, 1e-7);
  EXPECT_NEAR(box.max().x(), p.center_distance + p.small_outer_radius, 1e-7);
  EXPECT_NEAR(box.max().y(), p.big_outer_radius, 1e-7);
  EXPECT_NEAR(box.max().z(), 0.5 * p.thickness, 1e-7);
  // Rounding, draft and blends: a little less steel than the sharp part, in the same place.
  ConrodParams sharp_params = p;
  sharp_params.style = ConrodStyle::kSharp;
  const MassProperties sharp = ComputeMassProperties(MakeConrod(sharp_params));
  const MassProperties filleted = ComputeMassProperties(m);
  EXPECT_LT(filleted.volume, sharp.volume);
  EXPECT_GT(filleted.volume, 0.9 * sharp.volume);
  EXPECT_NEAR(filleted.center_of_mass.x(), sharp.center_of_mass.x(), 0.003);
  EXPECT_NEAR(filleted.center_of_mass.y(), 0, 1e-9);
  EXPECT_NEAR(filleted.center_of_mass.z(), 0, 1e-9);
}

TEST(ConrodFilletedTest, NormalsTurnGraduallyOverTheEdges) {
  // No sharp edge: across every edge the two faces' normals differ by less than 30° (a fillet's arc step is 15°).
  const TriangleMesh m = MakeConrod(ConrodParams::Demo());
  std::map<std::pair<int, int>, int> first_face;
  double worst = 0;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.faces()(f, c), b = m.faces()(f, (c + 1) % 3);
      const auto key = std::minmax(a, b);
      const auto it = first_face.find(key);
      if (it == first_face.end()) {
        first_face.emplace(key, f);
      } else {
        const double cosine = m.face_normal(f).dot(m.face_normal(it->second));
        worst = std::max(worst, std::acos(std::clamp(cosine, -1.0, 1.0)));
      }
    }
  EXPECT_LT(worst, 30 * kPi / 180) << "largest dihedral turn " << worst * 180 / kPi << "°";
}

TEST(ConrodFilletedTest, SymmetricDeterministicAndFloat32) {
  const TriangleMesh a = MakeConrod(ConrodParams::Demo()), b = MakeConrod(ConrodParams::Demo());
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  EXPECT_EQ(std::memcmp(a.vertices().data(), b.vertices().data(), sizeof(double) * a.vertices().size()), 0);
  EXPECT_EQ(std::memcmp(a.faces().data(), b.faces().data(), sizeof(std::int32_t) * a.faces().size()), 0);
  std::set<std::array<double, 3>> points;
  for (int v = 0; v < a.num_vertices(); ++v) {
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(IsFloat32(a.vertices()(v, c)));
    points.insert({a.vertices()(v, 0), a.vertices()(v, 1), a.vertices()(v, 2)});
  }
  for (const auto& q : points) {  // mirror-symmetric in y = 0 and in z = 0, vertex for vertex
    EXPECT_TRUE(points.count({q[0], -q[1], q[2]})) << q[0] << " " << q[1] << " " << q[2];
    EXPECT_TRUE(points.count({q[0], q[1], -q[2]})) << q[0] << " " << q[1] << " " << q[2];
  }
}

TEST(ConrodFilletedTest, WireframeRunsThroughBothBoreCentres) {
  const ConrodParams p = ConrodParams::Demo();
  const Wireframe w = ConrodWireframe(p);
  ASSERT_EQ(w.num_segments(), 5);
  const Segment& axis = w.segments()[0];
  EXPECT_NEAR(axis.a.x(), -p.big_bore_radius, 1e-15);
  EXPECT_NEAR(axis.b.x(), p.center_distance + p.small_bore_radius, 1e-15);
  // Both bore centres lie at whole multiples of the paper's Δd = 3 mm from its start: grid positions.
  const double step = 0.003;
  for (const double d : {p.big_bore_radius, p.big_bore_radius + p.center_distance})
    EXPECT_NEAR(d / step, std::round(d / step), 1e-9);
  // The other four segments are the sharp style's.
  const Wireframe sharp = ConrodWireframe();
  for (int i = 1; i < 5; ++i) {
    EXPECT_EQ(w.segments()[i].a, sharp.segments()[i].a);
    EXPECT_EQ(w.segments()[i].b, sharp.segments()[i].b);
  }
}

TEST(ConrodFilletedTest, BadParametersThrow) {
  const auto with = [](const std::function<void(ConrodParams&)>& change) {
    ConrodParams p = ConrodParams::Demo();
    change(p);
    return p;
  };
  const auto rejected = [](const ConrodParams& p, const std::string& pattern) {
    BESTPICK_EXPECT_THROWS_MESSAGE(MakeConrod(p), InputError, pattern);
  };
  rejected(with([](ConrodParams& p) { p.edge_radius = 0; }), "edge_radius = 0");
  rejected(with([](ConrodParams& p) { p.blend_radius = std::nan(""); }), "blend_radius = nan");
  rejected(with([](ConrodParams& p) { p.draft_angle = 0.5; }), "draft_angle = 0.5");
  rejected(with([](ConrodParams& p) { p.mesh_step = 1e-5; }), "mesh_step = 1e-05");
  rejected(with([](ConrodParams& p) { p.fillet_segments = 1; }), "fillet_segments = 1");
  rejected(with([](ConrodParams& p) { p.edge_radius = 0.003; }), "no flat top on the flanges");
  rejected(with([](ConrodParams& p) { p.edge_radius = 0.0105; }), "straight side");
  rejected(with([](ConrodParams& p) { p.pocket_corner_radius = 0.006; }), "pocket_corner_radius");
  rejected(with([](ConrodParams& p) { p.blend_radius = 0.2; }), "blend");
}

}  // namespace
}  // namespace bestpick::mesh
