#pragma once
/// \file
/// Whether a mesh can plausibly be a part, checked on the mesh as read, before any work (repair, the solid, the
/// wire-frame): outside these limits the unit or frame is wrong or the file is damaged, and the work would end in a
/// grid of billions of samples or a repair that runs out of memory.

#include <string>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// The plausible part [m]: its largest extent between 0.1 mm and 10 m, and its bounding box within 10 m of the part
/// frame's origin. Outside is a unit or frame error (a part in millimetres read as metres, a CAD export placed far
/// from its origin).
inline constexpr double kMinPartSize = 1e-4;
inline constexpr double kMaxPartSize = 10.0;
inline constexpr double kMaxPartOffset = 10.0;
/// Far vertices: a vertex farther than this many times the bulk's size from the bulk (the box from the 1st to the
/// 99th percentile of the vertices on each axis) is a damaged coordinate, such as a flipped exponent bit, which
/// scales it by 2^8 or more. A real part's sparse features (a long shank of few vertices beside a finely meshed head)
/// stay within tens of times the bulk.
inline constexpr double kFarVertexFactor = 1000;
/// Meshes with fewer vertices (referenced by a face) are too small for a bulk: only the limits above apply.
inline constexpr int kMinVerticesForBulk = 100;

/// Why `mesh` cannot be a part, in one line; empty when it can. Checks, over every vertex a face references (a
/// TriangleMesh's coordinates are finite): that there are faces, that no few vertices lie far from the rest (naming
/// how many and how far), then the size and place limits. Linear in the mesh's size.
std::string ImplausiblePartReason(const TriangleMesh& mesh);

/// \throws InputError with ImplausiblePartReason() when it is not empty.
void CheckPartPlausible(const TriangleMesh& mesh);

}  // namespace bestpick::mesh
