// The cross-section's own BVH beside CGAL's AABB tree (the library candidate, docs/design-decisions.md,
// "Cross-sections and collisions"): both give the triangles the grasp plane cuts, the same code cuts and clips them;
// the own BVH also prunes to Ψ_g's ball.
#include <algorithm>
#include <cstdio>
#include <iterator>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include "bench.hpp"
#include "bestpick/grasp/cross_section.hpp"
#include "bestpick/grasp/sampling_grid.hpp"
#include "bestpick/gripper/gripper.hpp"
#include "bestpick/io/wireframe_json.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"

namespace bestpick::bench {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using TriangleIterator = std::vector<Kernel::Triangle_3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

void Compare(const std::string& label, const mesh::TriangleMesh& part, const mesh::Wireframe& wire, bool quick) {
  std::vector<Kernel::Triangle_3> triangles;
  for (int f = 0; f < part.num_faces(); ++f) {
    auto point = [&](int c) {
      const Eigen::Vector3d v = part.corner(f, c);
      return Kernel::Point_3(v.x(), v.y(), v.z());
    };
    triangles.emplace_back(point(0), point(1), point(2));
  }
  Tree tree(triangles.cbegin(), triangles.cend());
  tree.build();
  const mesh::TriangleBvh bvh(part);
  const Eigen::Vector2d half = gripper::Gripper::Default().psi_half_extents();
  const grasp::SamplingGrid grid(wire, 0.003, 0.003 / grasp::MeanSurfaceDistance(part, wire));
  const std::int64_t stride = std::max<std::int64_t>(1, grid.num_samples() / 2000);
  std::vector<Primitive::Id> hits;
  std::vector<int> ids, scratch;
  std::vector<grasp::SectionSegment> section;
  long cgal_pieces = 0, own_pieces = 0;
  const double cgal = MedianSeconds(
      [&] {
        cgal_pieces = 0;
        for (std::int64_t s = 0; s < grid.num_samples(); s += stride) {
          const Eigen::Isometry3d X = grid.Pose(grid.Index(s));
          const Eigen::Vector3d n = X.linear().col(2), c = X.translation();
          hits.clear();
          tree.all_intersected_primitives(
              Kernel::Plane_3(Kernel::Point_3(c.x(), c.y(), c.z()), Kernel::Vector_3(n.x(), n.y(), n.z())),
              std::back_inserter(hits));
          ids.clear();
          for (const auto& h : hits) ids.push_back(static_cast<int>(h - triangles.cbegin()));
          std::sort(ids.begin(), ids.end());
          grasp::CutTriangles(bvh, ids, X, half, section);
          cgal_pieces += static_cast<long>(section.size());
        }
      },
      quick ? 1 : 5);
  const double own = MedianSeconds(
      [&] {
        own_pieces = 0;
        for (std::int64_t s = 0; s < grid.num_samples(); s += stride) {
          grasp::ComputeCrossSection(bvh, grid.Pose(grid.Index(s)), half, section, scratch);
          own_pieces += static_cast<long>(section.size());
        }
      },
      quick ? 1 : 5);
  const double poses = static_cast<double>((grid.num_samples() + stride - 1) / stride);
  char note[160];
  std::snprintf(note, sizeof note, "%.2fx CGAL's speed; pieces %ld vs %ld%s", cgal / own, own_pieces, cgal_pieces,
                own_pieces == cgal_pieces ? " (same)" : " (DIFFERENT)");
  PrintRow("cross-section via CGAL AABB tree plane query (" + label + ", per pose)", cgal / poses, "baseline");
  PrintRow("cross-section via own BVH (" + label + ", per pose)", own / poses, note);
}

void BenchSectionTrees(const BenchOptions& options) {
  Compare("con-rod", mesh::LoadMesh(options.data_dir + "/conrod/conrod.ply", "m"),
          io::LoadWireframe(options.data_dir + "/conrod/wireframe.json"), options.quick);
  Compare("hex nut", mesh::LoadMesh(options.test_data_dir + "/hexnut_tn06_mm.obj", "mm"),
          mesh::Wireframe({{Eigen::Vector3d(-0.01, 0, 0), Eigen::Vector3d(0.01, 0, 0)}}), options.quick);
}

BESTPICK_BENCHMARK("section-trees", BenchSectionTrees);

}  // namespace
}  // namespace bestpick::bench
