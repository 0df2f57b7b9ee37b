#include "bestpick/mesh/mass_properties.hpp"

#include "bestpick/core/error.hpp"
#include "bestpick/core/log.hpp"
#include "bestpick/mesh/topology.hpp"

namespace bestpick::mesh {

MassProperties ComputeMassProperties(const TriangleMesh& mesh) {
  const TopologyReport topology = AnalyzeTopology(mesh);
  if (mesh.empty()) throw InputError("mass properties: the mesh has no triangles");
  if (!topology.is_closed() || !topology.is_oriented())
    throw InputError("mass properties need a closed, consistently oriented mesh; this one is " + topology.Summary() +
                     " (try repairing it)");

  // Integrate relative to the box centre to keep the sums well conditioned far from the origin.
  const Eigen::Vector3d origin = mesh.bounds().center();
  double volume = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();  // ∫ x xᵀ dV
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0) - origin, b = mesh.corner(f, 1) - origin,
                          c = mesh.corner(f, 2) - origin;
    const double det = a.dot(b.cross(c));  // 6 × the signed volume of the tetrahedron (origin, a, b, c)
    const Eigen::Vector3d sum = a + b + c;
    volume += det / 6.0;
    first_moment += det / 24.0 * sum;
    // Second moment of a tetrahedron with one corner at the origin: det/120 · (Σ vᵢvᵢᵀ + (Σ vᵢ)(Σ vᵢ)ᵀ).
    second_moment += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  if (volume < 0) {
    LogWarning("mesh normals point inwards; measuring the solid they bound");
    volume = -volume;
    first_moment = -first_moment;
    second_moment = -second_moment;
  }
  if (!(volume > 0)) throw InputError("mass properties: the closed mesh bounds no volume");

  MassProperties props;
  props.volume = volume;
  const Eigen::Vector3d com_local = first_moment / volume;
  const Eigen::Matrix3d central = second_moment - volume * com_local * com_local.transpose();
  props.center_of_mass = com_local + origin;
  props.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
  props.surface_area = mesh.surface_area();
  return props;
}

Eigen::Vector3d CenterOfMass(const TriangleMesh& mesh) {
  const TopologyReport topology = AnalyzeTopology(mesh);
  if (topology.is_closed() && topology.is_oriented() && topology.signed_volume != 0)
    return ComputeMassProperties(mesh).center_of_mass;
  double area = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double a = mesh.face_area(f);
    area += a;
    moment += a * (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
  }
  if (!(area > 0)) throw InputError("centre of mass: the mesh has no surface area");
  LogWarning("mesh is " + topology.Summary() + ": using the area centroid as its centre of mass");
  return moment / area;
}

double MaxRadius(const TriangleMesh& mesh, const Eigen::Vector3d& center) {
  BESTPICK_CHECK_ARG(center.allFinite(), "center must be finite");
  BESTPICK_CHECK_ARG(!mesh.empty(), "the mesh has no triangles");
  double radius = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) radius = std::max(radius, (mesh.corner(f, c) - center).norm());
  return radius;
}

}  // namespace bestpick::mesh
