#include "bestpick/scene/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bestpick/core/error.hpp"

namespace bestpick::scene {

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

void DownsampleMap(const ImageF& map, const Mask& invalid, int factor, ImageF& out, Mask& out_invalid) {
  if (factor < 1) throw InputError("down-sampling factor: expected an integer >= 1, got " + std::to_string(factor));
  if (invalid.rows() != map.rows() || invalid.cols() != map.cols()) {
    throw InputError("DownsampleMap: the mask and the map differ in size");
  }
  const int rows = static_cast<int>(map.rows()) / factor, cols = static_cast<int>(map.cols()) / factor;
  if (rows < 2 || cols < 2) throw InputError("down-sampling factor " + std::to_string(factor) + " leaves no grid");
  out.resize(rows, cols);
  out_invalid.resize(rows, cols);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < rows; ++v) {
    std::vector<float> block;
    block.reserve(factor * factor);
    for (int u = 0; u < cols; ++u) {
      block.clear();
      for (int y = v * factor; y < (v + 1) * factor; ++y) {
        for (int x = u * factor; x < (u + 1) * factor; ++x) {
          if (!invalid(y, x)) block.push_back(map(y, x));
        }
      }
      if (2 * static_cast<int>(block.size()) < factor * factor || block.empty()) {
        out(v, u) = 0;
        out_invalid(v, u) = 1;
        continue;
      }
      const size_t mid = block.size() / 2;
      std::nth_element(block.begin(), block.begin() + mid, block.end());
      out(v, u) = block[mid];
      out_invalid(v, u) = 0;
    }
  }
}

PinholeCamera DownsampledCamera(const PinholeCamera& camera, int factor) {
  // Grid point (v, u) sits at the centre of its block: full-resolution pixel factor · u + (factor − 1) / 2.
  PinholeCamera out = camera;
  out.width = camera.width / factor;
  out.height = camera.height / factor;
  out.fx = camera.fx / factor;
  out.fy = camera.fy / factor;
  out.cx = (camera.cx - 0.5 * (factor - 1)) / factor;
  out.cy = (camera.cy - 0.5 * (factor - 1)) / factor;
  return out;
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
}

mesh::TriangleMesh HeightField::Mesh() const {
  const int rows = static_cast<int>(depth_.rows()), cols = static_cast<int>(depth_.cols());
  mesh::Vertices vertices(rows * cols, 3);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      vertices.row(v * cols + u) = (camera_.PixelRay(u, v) * depth_(v, u)).transpose();
    }
  }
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
  const Eigen::Vector3d a = camera_.PixelRay(u, v) * depth_(v, u);
  const Eigen::Vector3d d = camera_.PixelRay(u + 1, v + 1) * depth_(v + 1, u + 1);
  const Eigen::Vector3d third = s >= t ? Eigen::Vector3d(camera_.PixelRay(u + 1, v) * depth_(v, u + 1))
                                       : Eigen::Vector3d(camera_.PixelRay(u, v + 1) * depth_(v + 1, u));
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

}  // namespace

bool HeightField::BoxCrossesSurface(const Eigen::Vector3d& size, const Eigen::Isometry3d& camera_from_box) const {
  const Eigen::Vector3d half = 0.5 * size;
  const int cols = static_cast<int>(depth_.cols()), rows = static_cast<int>(depth_.rows());
  // The box's footprint in the grid: the pixel bounds of its corners (the whole grid when a corner is at or
  // behind the camera's plane, where projection breaks down).
  double u_min = cols, u_max = -1, v_min = rows, v_max = -1;
  bool whole_grid = false;
  for (int c = 0; c < 8 && !whole_grid; ++c) {
    const Eigen::Vector3d corner = camera_from_box * Eigen::Vector3d((c & 1) ? half.x() : -half.x(),
                                                                      (c & 2) ? half.y() : -half.y(),
                                                                      (c & 4) ? half.z() : -half.z());
    if (corner.z() <= 1e-6) {
      whole_grid = true;
      break;
    }
    const Eigen::Vector2d uv = camera_.Project(corner);
    u_min = std::min(u_min, uv.x());
    u_max = std::max(u_max, uv.x());
    v_min = std::min(v_min, uv.y());
    v_max = std::max(v_max, uv.y());
  }
  int u0 = 0, u1 = cols - 2, v0 = 0, v1 = rows - 2;  // cells (v, u) span vertices u..u+1, v..v+1
  if (!whole_grid) {
    if (u_max < 0 || v_max < 0 || u_min > cols - 1 || v_min > rows - 1) return false;
    u0 = std::max(0, static_cast<int>(std::floor(u_min)));
    u1 = std::min(cols - 2, static_cast<int>(std::floor(u_max)));
    v0 = std::max(0, static_cast<int>(std::floor(v_min)));
    v1 = std::min(rows - 2, static_cast<int>(std::floor(v_max)));
  }
  const Eigen::Isometry3d box_from_camera = camera_from_box.inverse();
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector3d a = box_from_camera * Vertex(u, v), b = box_from_camera * Vertex(u + 1, v);
      const Eigen::Vector3d c = box_from_camera * Vertex(u, v + 1), d = box_from_camera * Vertex(u + 1, v + 1);
      if (TriangleOverlapsBox(a, d, b, half) || TriangleOverlapsBox(a, c, d, half)) return true;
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

}  // namespace bestpick::scene
