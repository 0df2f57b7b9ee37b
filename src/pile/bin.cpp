#include "bestpick/pile/bin.hpp"

#include <cmath>

#include "bestpick/core/error.hpp"

namespace bestpick::pile {

void Bin::Validate(const std::string& what) const {
  const std::pair<const char*, double> sizes[] = {{"inner_x", inner_x},
                                                  {"inner_y", inner_y},
                                                  {"wall_height", wall_height},
                                                  {"wall_thickness", wall_thickness},
                                                  {"floor_thickness", floor_thickness}};
  for (const auto& [name, value] : sizes) {
    if (!(std::isfinite(value) && value > 0)) {
      throw InputError(what + "." + name + ": expected a positive size in metres, got " + std::to_string(value));
    }
  }
  if (!world_from_bin.matrix().allFinite()) throw InputError(what + ": expected a finite pose");
}

void Bin::Box(int i, Eigen::Vector3d& center, Eigen::Vector3d& half_size) const {
  BESTPICK_DEMAND(i >= 0 && i < kNumBoxes, "bin box index out of range");
  const double hx = 0.5 * inner_x, hy = 0.5 * inner_y, t = wall_thickness;
  const double wall_z = 0.5 * wall_height;
  switch (i) {
    case 0:  // floor under the whole outer footprint
      center = {0, 0, -0.5 * floor_thickness};
      half_size = {hx + t, hy + t, 0.5 * floor_thickness};
      break;
    case 1:
    case 2:  // x walls span the outer length in y
      center = {(i == 1 ? -1 : 1) * (hx + 0.5 * t), 0, wall_z};
      half_size = {0.5 * t, hy + t, wall_z};
      break;
    default:  // y walls between them
      center = {0, (i == 3 ? -1 : 1) * (hy + 0.5 * t), wall_z};
      half_size = {hx, 0.5 * t, wall_z};
      break;
  }
}

mesh::TriangleMesh Bin::Mesh() const {
  // Each box: 8 corners, 12 outward triangles (the corner index bits are x, y, z).
  static const int kFaces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  mesh::Vertices vertices(8 * kNumBoxes, 3);
  mesh::Faces faces(12 * kNumBoxes, 3);
  for (int b = 0; b < kNumBoxes; ++b) {
    Eigen::Vector3d center, half;
    Box(b, center, half);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d sign((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
      vertices.row(8 * b + c) = (center + sign.cwiseProduct(half)).transpose();
    }
    for (int f = 0; f < 12; ++f) {
      for (int k = 0; k < 3; ++k) faces(12 * b + f, k) = 8 * b + kFaces[f][k];
    }
  }
  return mesh::TriangleMesh(vertices, faces);
}

bool Bin::InnerContains(const Eigen::Vector3d& p, double tolerance) const {
  return std::abs(p.x()) <= 0.5 * inner_x + tolerance && std::abs(p.y()) <= 0.5 * inner_y + tolerance &&
         p.z() >= -tolerance && p.z() <= wall_height + tolerance;
}

}  // namespace bestpick::pile
