#pragma once
/// \file
/// A mesh's content hash ("fnv1a64:…", core/content_hash.hpp) over its vertex coordinates and faces as stored: the
/// hash a grasp set records for its part (quality::ContentHash forwards here).

#include <string>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

std::string ComputeContentHash(const TriangleMesh& mesh);

}  // namespace bestpick::mesh
