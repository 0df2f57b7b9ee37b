// The bounds on the repair steps' cost (src/mesh/hole_fill_budget_internal.hpp, the wrap's point limit) and their
// progress reports. Needs the library's src/ on the include path, as the other tests of internal headers.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/core/progress.hpp"
#include "bestpick/mesh/shapes.hpp"
#include "bestpick/mesh/solid_preparation.hpp"
#include "bestpick/mesh/topology.hpp"
#include "mesh/hole_fill_budget_internal.hpp"
#include "mesh/shells_internal.hpp"
#include "mesh/solid_test_meshes.hpp"
#include "test_util.hpp"

namespace bestpick::mesh {
namespace {

using testing::MakeBox;
using testing::MakeFanBox;
using testing::Moved;

// Records the progress reports and silences warnings while it lives.
class ProgressLog {
 public:
  struct Report {
    std::string stage;
    std::int64_t done, total;
  };
  ProgressLog() {
    SetLogThreshold(LogLevel::kError);
    SetProgressHandler([this](const std::string& stage, std::int64_t done, std::int64_t total) {
      reports_.push_back({stage, done, total});
    });
  }
  ~ProgressLog() {
    SetProgressHandler(nullptr);
    SetLogThreshold(LogLevel::kWarning);
  }
  // The reports of `stage`: it started at 0 and ended at its total, never going back.
  void ExpectComplete(const std::string& stage) const {
    std::vector<Report> of;
    for (const Report& r : reports_)
      if (r.stage == stage) of.push_back(r);
    ASSERT_GE(of.size(), 2u) << stage << " was not reported";
    EXPECT_EQ(of.front().done, 0);
    EXPECT_EQ(of.back().done, of.back().total);
    EXPECT_GT(of.back().total, 0);
    for (std::size_t i = 1; i < of.size(); ++i) EXPECT_GE(of[i].done, of[i - 1].done) << stage;
  }

 private:
  std::vector<Report> reports_;
};

TEST(CubicHoleBudget, AllowsTheExhaustiveSearchForSmallHolesUntilSpent) {
  internal::CubicHoleBudget budget;
  EXPECT_FALSE(budget.Allow(internal::kMaxCubicHoleEdges + 1));  // ~1.3 s and more each: never
  int allowed = 0;
  while (budget.Allow(internal::kMaxCubicHoleEdges)) ++allowed;
  EXPECT_EQ(allowed, 5);  // kCubicHoleBudget: five of the largest
  EXPECT_FALSE(budget.Allow(100));
  EXPECT_TRUE(internal::CubicHoleBudget().Allow(3));
}

TEST(AlphaWrap, StopsAWrapFarLargerThanItsSurfaceAreaPredicts) {
  // 8,000 specks, triangles of 10 µm 10 mm apart: almost no area, so a wrap of a few triangles is predicted, but
  // each speck gets a bubble of its own at alpha 1 mm. The wrap stops at its point limit instead of growing.
  const int n = 20;
  Vertices v(3 * n * n * n, 3);
  Faces f(n * n * n, 3);
  for (int i = 0; i < n * n * n; ++i) {
    const Eigen::Vector3d corner(0.01 * (i % n), 0.01 * (i / n % n), 0.01 * (i / (n * n)));
    v.row(3 * i) = corner.transpose();
    v.row(3 * i + 1) = (corner + Eigen::Vector3d(1e-5, 0, 0)).transpose();
    v.row(3 * i + 2) = (corner + Eigen::Vector3d(0, 1e-5, 0)).transpose();
    f.row(i) << 3 * i, 3 * i + 1, 3 * i + 2;
  }
  ProgressLog progress;
  BESTPICK_EXPECT_THROWS_MESSAGE(AlphaWrap(TriangleMesh(v, f), 1e-3, 3e-5), InputError,
                                 "grew past 100[0-9][0-9] points, where the mesh's surface area predicts about 1, "
                                 "and was stopped to bound its memory");
  // A wrap within its prediction is not stopped.
  EXPECT_NO_THROW(AlphaWrap(TriangleMesh(v.topRows(3 * 100), f.topRows(100)), 1e-3, 3e-5));
}

TEST(PrepareSolid, ReportsTheProgressOfItsLongSteps) {
  {
    ProgressLog log;  // a dent through the bottom: the wrap
    TriangleMesh box = MakeFanBox(0.01, 0.01, 0.01, 4);
    Vertices v = box.vertices();
    for (int i = 0; i < v.rows(); ++i)
      if (v(i, 2) == 0.01 && v(i, 0) == 0.005 && v(i, 1) == 0.005) v(i, 2) = -0.0025;
    EXPECT_EQ(PrepareSolid(TriangleMesh(v, box.faces())).source, SolidSource::kWrapped);
    log.ExpectComplete("wrapping the part mesh");
    log.ExpectComplete("preparing the part mesh");
  }
  {
    ProgressLog log;  // two crossing boxes: the union
    const TriangleMesh a = MakeBox(0.02, 0.02, 0.02);
    EXPECT_EQ(PrepareSolid(CombineShells({a, Moved(MakeBox(0.02, 0.01, 0.01), {0.01, 0.005, 0.005})})).source,
              SolidSource::kUnited);
    log.ExpectComplete("uniting shells");
  }
  {
    ProgressLog log;  // the open top of a fan box, 320 edges: closed in the solid
    EXPECT_EQ(PrepareSolid(MakeFanBox(0.04, 0.04, 0.04, 80, 5)).source, SolidSource::kFilled);
    log.ExpectComplete("closing holes");
  }
  {
    ProgressLog log;  // a smaller hole: filled by the repair
    EXPECT_EQ(PrepareSolid(MakeFanBox(0.04, 0.04, 0.04, 10, 5)).source, SolidSource::kRepaired);
    log.ExpectComplete("filling holes");
  }
}

// `count` cubes of side 2 mm on a grid 4 mm apart, or nested in one another (each 0.1 mm smaller on every side).
TriangleMesh ManyBoxes(int count, bool nested) {
  std::vector<TriangleMesh> boxes;
  const int n = static_cast<int>(std::ceil(std::cbrt(count)));
  for (int i = 0; i < count; ++i) {
    if (nested) {
      const double side = 0.0002 * (count - i) + 0.001;
      boxes.push_back(Moved(MakeBox(side, side, side), Eigen::Vector3d::Constant(-side / 2)));
    } else {
      boxes.push_back(Moved(MakeBox(0.002, 0.002, 0.002), 0.004 * Eigen::Vector3d(i % n, i / n % n, i / (n * n))));
    }
  }
  return CombineShells(boxes);
}

TEST(CountSelfIntersections, RefusesBeforehandATestOfTooManyCandidatePairs) {
  // 30,000 parallel, tilted triangles stacked 0.3 µm apart: every pair's boxes overlap (450 million pairs, about half
  // a minute for CGAL's test), none intersects.
  const int n = 30000;
  Vertices v(3 * n, 3);
  Faces f(n, 3);
  for (int i = 0; i < n; ++i) {
    const double z = 1e-2 * i / n;
    v.row(3 * i) << 0, 0, z;
    v.row(3 * i + 1) << 0.1, 0, z + 0.05;
    v.row(3 * i + 2) << 0, 0.1, z;
    f.row(i) << 3 * i, 3 * i + 1, 3 * i + 2;
  }
  const TriangleMesh comb(v, f);
  BESTPICK_EXPECT_THROWS_MESSAGE(CountSelfIntersections(comb), InputError,
                                 "overlap in about 4[0-9]{2} million pairs of bounding boxes \\([0-9]+ a triangle");
  // Open, the comb goes to the wrap without the test; closed (each tooth a flat tetrahedron: a solid of 8000 shells)
  // it is tested as given, so refused.
  std::vector<TriangleMesh> teeth;
  for (int i = 0; i < 8000; ++i) {
    Vertices t(4, 3);
    t.topRows(3) = v.middleRows(3 * i, 3);
    t.row(3) << 0.01, 0.01, v(3 * i, 2) + 1e-7;
    Faces tf(4, 3);
    tf << 0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3;
    teeth.emplace_back(t, tf);
  }
  const TriangleMesh closed_comb = CombineShells(teeth);
  ASSERT_TRUE(AnalyzeTopology(closed_comb).is_closed());
  BESTPICK_EXPECT_THROWS_MESSAGE(PrepareSolid(closed_comb), InputError, "too many to test for self-intersections");
  const SolidDiagnosis d = DiagnoseSolid(comb);
  EXPECT_EQ(d.self_intersections, -1);
  ASSERT_EQ(d.planned.size(), 1u);
  EXPECT_EQ(d.planned[0].rfind("refuse the mesh (the part mesh's triangles overlap in about", 0), 0u);
  // A tenth as many: 4.5 million pairs, tested (and none found).
  EXPECT_EQ(CountSelfIntersections(TriangleMesh(v.topRows(3 * n / 10), f.topRows(n / 10))), 0);
}

TEST(SplitByLabel, GivesWhatSelectFacesGivesForEveryLabel) {
  const TriangleMesh boxes = ManyBoxes(27, false);
  // Labels that share vertices too: every third face of the whole mesh.
  std::vector<int> labels(boxes.num_faces());
  for (int f = 0; f < boxes.num_faces(); ++f) labels[f] = f % 3;
  int count = 0;
  for (const auto& [l, c] : {std::make_pair(labels, 3), std::make_pair(internal::ShellLabels(boxes, &count), 27)}) {
    const std::vector<TriangleMesh> parts = internal::SplitByLabel(boxes, l, c);
    ASSERT_EQ(parts.size(), static_cast<std::size_t>(c));
    for (int s = 0; s < c; ++s) {
      const TriangleMesh one = internal::SelectFaces(boxes, l, s);
      EXPECT_EQ(parts[s].faces(), one.faces());
      EXPECT_EQ(parts[s].vertices(), one.vertices());
    }
  }
  EXPECT_EQ(count, 27);
}

TEST(PrepareSolid, ManyShellsAreSortedOutInTimeOrWrapped) {
  ProgressLog quiet;
  // 8,000 separate boxes (96,000 triangles): each in no other, nothing to do.
  const TriangleMesh apart = ManyBoxes(8000, false);
  EXPECT_EQ(DiagnoseSolid(apart).shells, 8000);
  EXPECT_TRUE(DiagnoseSolid(apart).planned.empty());
  EXPECT_EQ(PrepareSolid(apart).source, SolidSource::kAsGiven);
  // 1,500 boxes nested in one another: over a million containment tests; the wrap closes the outer one instead.
  const TriangleMesh dolls = ManyBoxes(1500, true);
  EXPECT_EQ(DiagnoseSolid(dolls).planned,
            std::vector<std::string>{"wrap it (1500 shells, too many nested in one another to sort out)"});
  const PreparedSolid p = PrepareSolid(dolls);
  EXPECT_EQ(p.source, SolidSource::kWrapped);
  EXPECT_NE(p.Summary().find("1500 shells, too many nested in one another to sort out"), std::string::npos)
      << p.Summary();
  // 1,000 nested boxes (half a million tests) are still sorted out: the inner ones add nothing and are dropped.
  const PreparedSolid q = PrepareSolid(ManyBoxes(1000, true));
  EXPECT_EQ(q.source, SolidSource::kUnited);
  EXPECT_EQ(q.solid.num_faces(), 12);
}

}  // namespace
}  // namespace bestpick::mesh
