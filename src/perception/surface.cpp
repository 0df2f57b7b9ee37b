#include "bestpick/perception/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bestpick/core/error.hpp"

namespace bestpick::perception {

ImageF DepthFromDisparity(const ImageF& disparity, double fx, double baseline, double min_disparity) {
  ImageF depth(disparity.rows(), disparity.cols());
  const double fb = fx * baseline;
  for (Eigen::Index i = 0; i < disparity.size(); ++i) {
    const double d = disparity.data()[i];
    depth.data()[i] = (std::isfinite(d) && d >= min_disparity && d > 0) ? static_cast<float>(fb / d) : 0.0f;
  }
  return depth;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> ReprojectDisparity(const ImageF& disparity,
                                                                             const Eigen::Matrix4d& Q,
                                                                             double min_disparity) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> points(disparity.size(), 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index v = 0; v < disparity.rows(); ++v) {
    for (Eigen::Index u = 0; u < disparity.cols(); ++u) {
      const double d = disparity(v, u);
      const Eigen::Index row = v * disparity.cols() + u;
      if (!(std::isfinite(d) && d >= min_disparity)) {
        points.row(row).setConstant(nan);
        continue;
      }
      const Eigen::Vector4d h = Q * Eigen::Vector4d(static_cast<double>(u), static_cast<double>(v), d, 1.0);
      points.row(row) = (h.head<3>() / h.w()).transpose();
    }
  }
  return points;
}

void SmoothingOptions::Validate(const std::string& what) const {
  if (iterations < 0 || !(std::isfinite(jump) && jump >= 0)) {
    throw InputError(what + ": expected iterations >= 0 and a finite jump >= 0");
  }
}

ImageF SmoothDepth(const ImageF& depth, const SmoothingOptions& options) {
  options.Validate();
  ImageF current = depth, next(depth.rows(), depth.cols());
  const int rows = static_cast<int>(depth.rows()), cols = static_cast<int>(depth.cols());
  for (int pass = 0; pass < options.iterations; ++pass) {
#pragma omp parallel for schedule(static)
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        const float z = current(v, u);
        double sum = 0;
        int count = 0;
        for (int y = std::max(v - 1, 0); y <= std::min(v + 1, rows - 1); ++y) {
          for (int x = std::max(u - 1, 0); x <= std::min(u + 1, cols - 1); ++x) {
            if (std::abs(current(y, x) - z) <= options.jump) {
              sum += current(y, x);
              ++count;
            }
          }
        }
        next(v, u) = static_cast<float>(sum / count);  // count >= 1: the pixel itself
      }
    }
    std::swap(current, next);
  }
  return current;
}

HeightField::HeightField(const PinholeCamera& camera, ImageF depth) : camera_(camera), depth_(std::move(depth)) {
  camera_.Validate("height field camera");
  if (depth_.rows() < 2 || depth_.cols() < 2) throw InputError("height field: expected a grid of at least 2 x 2");
  if (depth_.rows() != camera_.height || depth_.cols() != camera_.width) {
    throw InputError("height field: the depth grid is " + std::to_string(depth_.cols()) + " x " +
                     std::to_string(depth_.rows()) + ", the camera " + std::to_string(camera_.width) + " x " +
                     std::to_string(camera_.height));
  }
  for (Eigen::Index i = 0; i < depth_.size(); ++i) {
    if (!(std::isfinite(depth_.data()[i]) && depth_.data()[i] > 0)) {
      throw InputError("height field: every depth must be finite and > 0 (fill the holes first)");
    }
  }
  const int rows = static_cast<int>(depth_.rows()), cols = static_cast<int>(depth_.cols());
  vertices_.resize(static_cast<size_t>(rows) * cols);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) vertices_[static_cast<size_t>(v) * cols + u] = camera_.PixelRay(u, v) * depth_(v, u);
  }
  BuildPyramid();
}

void HeightField::BuildPyramid() {
  const int cells_u = static_cast<int>(depth_.cols()) - 1, cells_v = static_cast<int>(depth_.rows()) - 1;
  int block = 2;  // cells per block side at this level
  while (true) {
    const int nu = (cells_u + block - 1) / block, nv = (cells_v + block - 1) / block;
    std::vector<Bounds> level(static_cast<size_t>(nu) * nv);
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        Bounds& b = level[static_cast<size_t>(j) * nu + i];
        if (pyramid_.empty()) {  // from the vertices of the block's cells
          b.min = b.max = Vertex(i * block, j * block);
          for (int v = j * block; v <= std::min((j + 1) * block, cells_v); ++v) {
            for (int u = i * block; u <= std::min((i + 1) * block, cells_u); ++u) {
              b.min = b.min.cwiseMin(Vertex(u, v));
              b.max = b.max.cwiseMax(Vertex(u, v));
            }
          }
        } else {  // from the (up to) four blocks of the level below
          const std::vector<Bounds>& below = pyramid_.back();
          const int below_cols = pyramid_cols_.back(), below_rows = static_cast<int>(below.size()) / below_cols;
          b = below[static_cast<size_t>(2 * j) * below_cols + 2 * i];
          for (int y = 2 * j; y <= std::min(2 * j + 1, below_rows - 1); ++y) {
            for (int x = 2 * i; x <= std::min(2 * i + 1, below_cols - 1); ++x) {
              b.min = b.min.cwiseMin(below[static_cast<size_t>(y) * below_cols + x].min);
              b.max = b.max.cwiseMax(below[static_cast<size_t>(y) * below_cols + x].max);
            }
          }
        }
      }
    }
    pyramid_.push_back(std::move(level));
    pyramid_cols_.push_back(nu);
    if (nu == 1 && nv == 1) break;
    block *= 2;
  }
}

mesh::TriangleMesh HeightField::Mesh() const {
  const int rows = static_cast<int>(depth_.rows()), cols = static_cast<int>(depth_.cols());
  mesh::Vertices vertices(rows * cols, 3);
  for (int i = 0; i < rows * cols; ++i) vertices.row(i) = vertices_[i].transpose();
  mesh::Faces faces(2 * (rows - 1) * (cols - 1), 3);
  int f = 0;
  for (int v = 0; v + 1 < rows; ++v) {
    for (int u = 0; u + 1 < cols; ++u) {
      const int a = v * cols + u, b = a + 1, c = a + cols, d = c + 1;
      // Facing the camera (normals towards −z, out of the occupied space behind the surface).
      faces.row(f++) << a, d, b;
      faces.row(f++) << a, c, d;
    }
  }
  return mesh::TriangleMesh(vertices, faces);
}

double HeightField::SurfaceDepthAt(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d uv = camera_.Project(p);
  const int cols = static_cast<int>(depth_.cols()), rows = static_cast<int>(depth_.rows());
  if (!(uv.x() >= 0 && uv.y() >= 0 && uv.x() <= cols - 1 && uv.y() <= rows - 1)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const int u = std::min(static_cast<int>(uv.x()), cols - 2), v = std::min(static_cast<int>(uv.y()), rows - 2);
  const double s = uv.x() - u, t = uv.y() - v;
  // The triangle of the cell that holds the ray (split along a–d), and the ray's intersection with its plane.
  const Eigen::Vector3d& a = Vertex(u, v);
  const Eigen::Vector3d& d = Vertex(u + 1, v + 1);
  const Eigen::Vector3d& third = s >= t ? Vertex(u + 1, v) : Vertex(u, v + 1);
  const Eigen::Vector3d normal = (d - a).cross(third - a);
  const Eigen::Vector3d ray = p / p.z();  // z = 1
  const double denominator = normal.dot(ray);
  if (std::abs(denominator) < 1e-15) return std::numeric_limits<double>::quiet_NaN();
  return normal.dot(a) / denominator;  // the ray's z where it meets the plane
}

namespace {

// Separating-axis test of a triangle (box frame) against the box [−half, half] (Akenine-Möller's 13 axes).
bool TriangleOverlapsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& half) {
  for (int k = 0; k < 3; ++k) {  // the box's face normals
    if (std::min({a[k], b[k], c[k]}) > half[k] || std::max({a[k], b[k], c[k]}) < -half[k]) return false;
  }
  const Eigen::Vector3d edges[3] = {b - a, c - b, a - c};
  const Eigen::Vector3d normal = edges[0].cross(edges[1]);  // the triangle's normal
  const double offset = normal.dot(a), reach = half.dot(normal.cwiseAbs());
  if (std::abs(offset) > reach) return false;
  for (const Eigen::Vector3d& e : edges) {  // edge × box axis
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d axis = Eigen::Vector3d::Zero();
      axis[(k + 1) % 3] = -e[(k + 2) % 3];
      axis[(k + 2) % 3] = e[(k + 1) % 3];  // = e_k × e
      const double pa = axis.dot(a), pb = axis.dot(b), pc = axis.dot(c);
      const double r = half.dot(axis.cwiseAbs());
      if (std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r) return false;
    }
  }
  return true;
}

// Whether the box (centre c, axes R's columns, half sizes h) is separated from the axis-aligned bounds by one of
// the six face axes. Conservative: the nine edge-edge axes are left out (a block they would separate is simply
// visited), and touching within `slack` counts as overlapping, so no block the exact test would call crossed is
// skipped.
bool SeparatedFromBounds(const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& h,
                         const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  constexpr double slack = 1e-9;
  const Eigen::Vector3d centre = 0.5 * (min + max), extent = 0.5 * (max - min);
  const Eigen::Vector3d offset = c - centre;
  const Eigen::Matrix3d abs_R = R.cwiseAbs();
  const Eigen::Vector3d box_reach = abs_R * h;  // the box's half extent along each camera axis
  if ((offset.cwiseAbs().array() > (extent + box_reach).array() + slack).any()) return true;
  const Eigen::Vector3d offset_in_box = R.transpose() * offset;
  const Eigen::Vector3d bounds_reach = abs_R.transpose() * extent;  // the bounds' half extent along each box axis
  return (offset_in_box.cwiseAbs().array() > (h + bounds_reach).array() + slack).any();
}

// Whether the bounds lie inside the box (then so does every triangle in them: the box is crossed).
bool BoundsInsideBox(const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& h,
                     const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  const Eigen::Vector3d centre = 0.5 * (min + max), extent = 0.5 * (max - min);
  const Eigen::Vector3d offset_in_box = R.transpose() * (centre - c);
  const Eigen::Vector3d bounds_reach = R.cwiseAbs().transpose() * extent;
  constexpr double slack = 1e-9;  // inside by more than rounding, so the exact test would agree
  return ((offset_in_box.cwiseAbs() + bounds_reach).array() < h.array() - slack).all();
}

}  // namespace

HeightField::CellRange HeightField::Footprint(const Eigen::Vector3d& half,
                                              const Eigen::Isometry3d& camera_from_box) const {
  const int cols = static_cast<int>(depth_.cols()), rows = static_cast<int>(depth_.rows());
  // The pixel bounds of the box's corners (the whole grid when a corner is at or behind the camera's plane, where
  // projection breaks down).
  double u_min = cols, u_max = -1, v_min = rows, v_max = -1;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner =
        camera_from_box *
        Eigen::Vector3d((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(), (c & 4) ? half.z() : -half.z());
    if (corner.z() <= 1e-6) return {0, cols - 2, 0, rows - 2};
    const Eigen::Vector2d uv = camera_.Project(corner);
    u_min = std::min(u_min, uv.x());
    u_max = std::max(u_max, uv.x());
    v_min = std::min(v_min, uv.y());
    v_max = std::max(v_max, uv.y());
  }
  // Cells (v, u) span vertices u..u+1, v..v+1.
  if (u_max < 0 || v_max < 0 || u_min > cols - 1 || v_min > rows - 1) return {0, -1, 0, -1};
  return {std::max(0, static_cast<int>(std::floor(u_min))), std::min(cols - 2, static_cast<int>(std::floor(u_max))),
          std::max(0, static_cast<int>(std::floor(v_min))), std::min(rows - 2, static_cast<int>(std::floor(v_max)))};
}

bool HeightField::CellCrossed(int u, int v, const Eigen::Isometry3d& box_from_camera,
                              const Eigen::Vector3d& half) const {
  const Eigen::Vector3d a = box_from_camera * Vertex(u, v), b = box_from_camera * Vertex(u + 1, v);
  const Eigen::Vector3d c = box_from_camera * Vertex(u, v + 1), d = box_from_camera * Vertex(u + 1, v + 1);
  return TriangleOverlapsBox(a, d, b, half) || TriangleOverlapsBox(a, c, d, half);
}

bool HeightField::BoxCrossesSurfaceExhaustive(const Eigen::Vector3d& size,
                                              const Eigen::Isometry3d& camera_from_box) const {
  const Eigen::Vector3d half = 0.5 * size;
  const CellRange f = Footprint(half, camera_from_box);
  const Eigen::Isometry3d box_from_camera = camera_from_box.inverse();
  for (int v = f.v0; v <= f.v1; ++v) {
    for (int u = f.u0; u <= f.u1; ++u) {
      if (CellCrossed(u, v, box_from_camera, half)) return true;
    }
  }
  return false;
}

bool HeightField::BlockCrossed(int level, int i, int j, const CellRange& f, const Eigen::Isometry3d& camera_from_box,
                               const Eigen::Isometry3d& box_from_camera, const Eigen::Vector3d& half) const {
  const int block = 2 << level;
  const int u0 = std::max(i * block, f.u0), u1 = std::min((i + 1) * block - 1, f.u1);
  const int v0 = std::max(j * block, f.v0), v1 = std::min((j + 1) * block - 1, f.v1);
  if (u0 > u1 || v0 > v1) return false;  // outside the footprint
  const Bounds& b = pyramid_[level][static_cast<size_t>(j) * pyramid_cols_[level] + i];
  const Eigen::Vector3d& c = camera_from_box.translation();
  const Eigen::Matrix3d R = camera_from_box.linear();
  if (SeparatedFromBounds(c, R, half, b.min, b.max)) return false;  // early accept: the block is clear
  if (BoundsInsideBox(c, R, half, b.min, b.max)) return true;       // early reject: the block is inside the box
  if (level == 0) {
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        if (CellCrossed(u, v, box_from_camera, half)) return true;
      }
    }
    return false;
  }
  for (int y = 2 * j; y <= 2 * j + 1; ++y) {
    for (int x = 2 * i; x <= 2 * i + 1; ++x) {
      const int below_cols = pyramid_cols_[level - 1];
      const int below_rows = static_cast<int>(pyramid_[level - 1].size()) / below_cols;
      if (x < below_cols && y < below_rows &&
          BlockCrossed(level - 1, x, y, f, camera_from_box, box_from_camera, half)) {
        return true;
      }
    }
  }
  return false;
}

bool HeightField::BoxCrossesSurface(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const {
  const Eigen::Vector3d half = 0.5 * size;
  const CellRange f = Footprint(half, camera_from_box);
  if (f.u0 > f.u1 || f.v0 > f.v1) return false;
  // Start at the coarsest level whose blocks the footprint spans at most 2 × 2 of.
  int level = 0;
  while (level + 1 < static_cast<int>(pyramid_.size()) &&
         (f.u1 - f.u0 + 1 > (2 << level) || f.v1 - f.v0 + 1 > (2 << level))) {
    ++level;
  }
  const Eigen::Isometry3d box_from_camera = camera_from_box.inverse();
  const int block = 2 << level;
  for (int j = f.v0 / block; j <= f.v1 / block; ++j) {
    for (int i = f.u0 / block; i <= f.u1 / block; ++i) {
      if (BlockCrossed(level, i, j, f, camera_from_box, box_from_camera, half)) return true;
    }
  }
  return false;
}

bool HeightField::BoxBehindSurface(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const {
  const Eigen::Vector3d half = 0.5 * size;
  if (IsBehind(camera_from_box.translation())) return true;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                 (c & 4) ? half.z() : -half.z());
    if (IsBehind(camera_from_box * corner)) return true;
  }
  return false;
}

bool HeightField::BoxCollides(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const {
  return BoxBehindSurface(size, camera_from_box) || BoxCrossesSurface(size, camera_from_box);
}

bool HeightField::IsBehind(const Eigen::Vector3d& p) const {
  const double surface = SurfaceDepthAt(p);
  return std::isfinite(surface) && p.z() > surface;
}

}  // namespace bestpick::perception
