#include "bestpick/pile/part_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bestpick/core/error.hpp"

namespace bestpick::pile {
namespace {

struct PixelRange {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive; empty when u0 > u1 or v0 > v1
};

// The grid pixels whose centres the part's box can project onto. A box that reaches behind the camera's plane
// projects without bound: then every pixel (rays only look forward, so the raycast itself sorts them out).
PixelRange ProjectedBox(const Eigen::AlignedBox3d& box_P, const Eigen::Isometry3d& X_CP,
                        const perception::PinholeCamera& camera) {
  PixelRange all{0, camera.width - 1, 0, camera.height - 1};
  double u_min = std::numeric_limits<double>::infinity(), v_min = u_min, u_max = -u_min, v_max = -u_min;
  int in_front = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p_C = X_CP * box_P.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    if (p_C.z() <= 1e-9) continue;
    ++in_front;
    const Eigen::Vector2d uv = camera.Project(p_C);
    u_min = std::min(u_min, uv.x()), u_max = std::max(u_max, uv.x());
    v_min = std::min(v_min, uv.y()), v_max = std::max(v_max, uv.y());
  }
  if (in_front == 0) return PixelRange{};
  if (in_front < 8) return all;
  // Clamp in double first: a part far off the optical axis projects beyond any int.
  const auto clamp = [](double x, int hi) {
    return static_cast<int>(std::clamp(x, -1.0, static_cast<double>(hi) + 1));
  };
  return PixelRange{std::max(0, clamp(std::ceil(u_min), camera.width)),
                    std::min(camera.width - 1, clamp(std::floor(u_max), camera.width)),
                    std::max(0, clamp(std::ceil(v_min), camera.height)),
                    std::min(camera.height - 1, clamp(std::floor(v_max), camera.height))};
}

}  // namespace

PartRender RenderPart(const mesh::PartModel& part, const Eigen::Isometry3d& camera_from_part,
                      const perception::PinholeCamera& camera) {
  if (!camera_from_part.matrix().allFinite()) throw InputError("part render: camera_from_part: expected a finite pose");
  PartRender render;
  render.camera = camera;
  render.camera_from_part = camera_from_part;
  const mesh::TriangleBvh& bvh = part.surface_bvh();
  const PixelRange range = ProjectedBox(bvh.bounds(), camera_from_part, camera);
  if (range.u0 > range.u1 || range.v0 > range.v1) return render;
  render.u0 = range.u0;
  render.v0 = range.v0;
  render.cols = range.u1 - range.u0 + 1;
  render.rows = range.v1 - range.v0 + 1;
  const int cols = render.cols, rows = render.rows;
  const Eigen::Isometry3d X_PC = camera_from_part.inverse();
  // The part's depth along a ray of the camera at (u, v); infinity where the ray misses it. The pixel's ray has
  // z = 1 in the camera frame, so the hit's ray parameter is the camera depth.
  const auto depth = [&](double u, double v) {
    mesh::RayHit hit;
    return bvh.Raycast(X_PC.translation(), X_PC.linear() * camera.PixelRay(u, v),
                       std::numeric_limits<double>::infinity(), hit)
               ? hit.t
               : std::numeric_limits<double>::infinity();
  };
  render.centre.resize(static_cast<size_t>(cols) * rows);
  render.corner.resize(static_cast<size_t>(cols + 1) * (rows + 1));
  // A part's box on a 160 × 120 grid is some hundred pixels, a fraction of a millisecond of rays: threads pay off
  // only for a larger one. Rows go out in small chunks, so that a busy core does not hold up the others.
  const bool parallel = static_cast<long>(cols) * rows > 8192;
#pragma omp parallel for schedule(dynamic, 2) if (parallel)
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= cols; ++i) {
      render.corner[static_cast<size_t>(j) * (cols + 1) + i] = depth(range.u0 + i - 0.5, range.v0 + j - 0.5);
      if (i < cols && j < rows) render.centre[static_cast<size_t>(j) * cols + i] = depth(range.u0 + i, range.v0 + j);
    }
  }
  return render;
}

}  // namespace bestpick::pile
