#pragma once
/// \file
/// The shells of a mesh (its connected components) and their grouping into solids: a CAD export often writes one
/// part as several overlapping closed shells, and a scene file several parts side by side.

#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// The connected components (shells) of a mesh's faces, each as its own mesh, in order of their first face.
/// Faces sharing a vertex index are connected (coincident but unwelded vertices are not: weld first). Within a
/// shell, faces keep their order and vertices are numbered in order of first use. An empty mesh has no shells.
std::vector<TriangleMesh> SplitShells(const TriangleMesh& mesh);

/// The shells of `mesh` (SplitShells()) grouped into solids: two shells belong to one solid when their surfaces
/// intersect or touch, when one lies inside the other (tested for a closed shell only: a vertex of the other shell
/// inside it by ray parity), or when they come closer than `tolerance` (distance between their triangles <=
/// tolerance). The relation is closed transitively. Each group is one mesh, its shells side by side in shell order;
/// groups come in order of their first shell.
/// \param tolerance [m], finite and >= 0 (0: only intersecting, touching or nested shells group)
/// \throws InputError on a negative or non-finite tolerance
std::vector<TriangleMesh> GroupTouchingShells(const TriangleMesh& mesh, double tolerance);

}  // namespace bestpick::mesh
