// The renderer's ray caster beside CGAL's AABB tree (first_intersection) on the same camera rays of a pile-like
// scene (the default bin and 13 con-rods at fixed poses), and the render times of the depth and stereo views.
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include "bench.hpp"
#include "bestpick/core/parallel.hpp"
#include "bestpick/mesh/conrod.hpp"
#include "bestpick/synth/render.hpp"

namespace bestpick::bench {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using TriangleIterator = std::vector<Kernel::Triangle_3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

// 13 overlapping con-rods in the default bin (the same poses as the render test).
std::vector<Eigen::Isometry3d> ConrodPoses() {
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::Vector3d com(0.0445, 0, 0);
  for (int i = 0; i < 13; ++i) {
    const double x = i < 12 ? -0.12 + 0.08 * (i % 4) : 0.0, y = i < 12 ? -0.07 + 0.07 * (i / 4) : 0.0;
    const double z = 0.012 + 0.012 * (i % 3) + (i == 12 ? 0.03 : 0.0);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(2.39996 * i, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.15 * std::sin(1.7 * i), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = R;
    pose.translation() = Eigen::Vector3d(x, y, z) - R * com;
    poses.push_back(pose);
  }
  return poses;
}

void BenchRender(const BenchOptions& options) {
  const mesh::TriangleMesh part = mesh::MakeConrod();
  const std::vector<Eigen::Isometry3d> poses = ConrodPoses();
  const pile::Bin bin;
  const synth::RenderScene render_scene = synth::RenderScene::FromParts(part, poses, &bin);
  const perception::StereoCamera head = perception::StereoCamera::LookingDown(Eigen::Vector3d::Zero(), 1.0);
  const perception::PinholeCamera& camera = head.intrinsics;

  // CGAL's tree over the world-frame triangles of every instance.
  std::vector<Kernel::Triangle_3> triangles;
  auto add = [&](const mesh::TriangleMesh& m, const Eigen::Isometry3d& pose) {
    for (int f = 0; f < m.num_faces(); ++f) {
      auto point = [&](int c) {
        const Eigen::Vector3d p = pose * m.corner(f, c);
        return Kernel::Point_3(p.x(), p.y(), p.z());
      };
      triangles.emplace_back(point(0), point(1), point(2));
    }
  };
  for (const auto& pose : poses) add(part, pose);
  add(bin.Mesh(), bin.world_from_bin);
  Tree tree(triangles.cbegin(), triangles.cend());
  tree.build();

  // The camera rays, one per pixel centre, single thread for both.
  const Eigen::Matrix3d R = head.world_from_left.linear();
  const Eigen::Vector3d origin = head.world_from_left.translation();
  std::vector<Eigen::Vector3d> dirs;
  for (int v = 0; v < camera.height; v += 2) {
    for (int u = 0; u < camera.width; u += 2) dirs.push_back(R * camera.PixelRay(u, v));
  }
  const int repeats = options.quick ? 1 : 3;
  std::vector<double> own_t(dirs.size()), cgal_t(dirs.size());
  const double inf = std::numeric_limits<double>::infinity();
  const double own = MedianSeconds(
      [&] {
        synth::SceneHit hit;
        for (std::size_t i = 0; i < dirs.size(); ++i) {
          own_t[i] = render_scene.Raycast(origin, dirs[i], inf, hit) ? hit.t : inf;
        }
      },
      repeats);
  const Kernel::Point_3 o(origin.x(), origin.y(), origin.z());
  const double cgal = MedianSeconds(
      [&] {
        for (std::size_t i = 0; i < dirs.size(); ++i) {
          const Kernel::Ray_3 ray(o, Kernel::Vector_3(dirs[i].x(), dirs[i].y(), dirs[i].z()));
          const auto hit = tree.first_intersection(ray);
          cgal_t[i] = inf;
          if (hit) {
            if (const auto* p = boost::get<Kernel::Point_3>(&hit->first)) {
              cgal_t[i] = std::sqrt(CGAL::squared_distance(o, *p)) / dirs[i].norm();
            } else {
              cgal_t[i] = 0;  // a segment (the ray in a triangle's plane): rare, counted as a mismatch below
            }
          }
        }
      },
      repeats);
  int hits = 0, mismatches = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    hits += std::isfinite(own_t[i]);
    const bool same = std::isfinite(own_t[i]) ? std::abs(own_t[i] - cgal_t[i]) < 1e-9 : !std::isfinite(cgal_t[i]);
    mismatches += !same;
  }
  const double n = static_cast<double>(dirs.size());
  char note[200];
  std::snprintf(note, sizeof note, "%.2f Mrays/s (%zu triangles, %d of %zu rays hit)", n / cgal / 1e6, triangles.size(),
                hits, dirs.size());
  PrintRow("ray cast via CGAL AABB tree first_intersection (1 thread)", cgal, note);
  std::snprintf(note, sizeof note, "%.2f Mrays/s, %.2fx CGAL's speed; %d of %zu hits differ", n / own / 1e6, cgal / own,
                mismatches, dirs.size());
  PrintRow("ray cast via own instance BVHs (1 thread)", own, note);

  std::snprintf(note, sizeof note, "640x480, %d threads", GetNumThreads());
  PrintRow("RenderDepth (depth + instance map)",
           MedianSeconds([&] { synth::RenderDepth(render_scene, camera, head.world_from_left); }, repeats), note);
  for (const int s : {2, 3}) {
    synth::StereoRenderOptions stereo;
    stereo.supersampling = s;
    std::snprintf(note, sizeof note, "640x480 pair, %dx%d samples, shadow rays, %d threads", s, s, GetNumThreads());
    PrintRow("RenderStereo (supersampling " + std::to_string(s) + ")",
             MedianSeconds([&] { synth::RenderStereo(render_scene, head, stereo); }, repeats), note);
  }
  PrintRow("RenderDepthSensor",
           MedianSeconds([&] { synth::RenderDepthSensor(render_scene, camera, head.world_from_left); }, repeats),
           "640x480");
  std::vector<int> ids;
  for (int i = 0; i < static_cast<int>(poses.size()); ++i) ids.push_back(i);
  PrintRow("VisibleFractions (13 parts)",
           MedianSeconds([&] { synth::VisibleFractions(render_scene, camera, head.world_from_left, ids); }, repeats),
           "640x480");
}

BESTPICK_BENCHMARK("render", BenchRender);

}  // namespace
}  // namespace bestpick::bench
