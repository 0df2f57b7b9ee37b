#pragma once
/// \file
/// Volume, centre of mass and inertia of a closed mesh (the part frame's centre of mass, docs/concepts.md,
/// "Frames and poses"), and the torque radius ρ (docs/concepts.md, "Symbols").

#include <Eigen/Core>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// Mass properties of the solid a closed mesh bounds, for a uniform density of 1 kg/m³.
struct MassProperties {
  double volume = 0;               ///< [m³]
  Eigen::Vector3d center_of_mass;  ///< volume centroid, mesh frame [m]
  Eigen::Matrix3d inertia;         ///< inertia tensor about the centre of mass, mesh axes [kg·m² per kg/m³]
  double surface_area = 0;         ///< [m²]
};

/// Exact for the polyhedron (divergence theorem over signed tetrahedra). A mesh whose normals all point inwards
/// is measured as the solid it bounds (the sign is fixed, with a warning).
/// \throws InputError unless the mesh is closed and consistently oriented (the message says what is wrong)
MassProperties ComputeMassProperties(const TriangleMesh& mesh);

/// The volume centroid of a closed mesh; for an open mesh, the area centroid of its surface, with a warning.
/// \throws InputError for a mesh without area
Eigen::Vector3d CenterOfMass(const TriangleMesh& mesh);

/// ρ (docs/concepts.md, "Symbols"): the largest distance from `center` to a vertex of the mesh [m].
double MaxRadius(const TriangleMesh& mesh, const Eigen::Vector3d& center);

}  // namespace bestpick::mesh
