#pragma once
// Shell labelling and face selection, shared by shells.cpp and solid_preparation.cpp.

#include <vector>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh::internal {

/// The shell of every face (faces sharing a vertex index are connected), numbered 0, 1, … in order of each shell's
/// first face; the number of shells through `count`.
std::vector<int> ShellLabels(const TriangleMesh& mesh, int* count);

/// The faces f with labels[f] == label, in order, their vertices renumbered in order of first use.
TriangleMesh SelectFaces(const TriangleMesh& mesh, const std::vector<int>& labels, int label);

/// SelectFaces() of every label 0 … count − 1, in one pass over the mesh (looping SelectFaces over the labels costs
/// count times the mesh: minutes for a mesh of many small shells).
std::vector<TriangleMesh> SplitByLabel(const TriangleMesh& mesh, const std::vector<int>& labels, int count);

/// The meshes side by side in one mesh (vertices and faces in the given order).
TriangleMesh Concatenate(const std::vector<TriangleMesh>& parts);

}  // namespace bestpick::mesh::internal
