#pragma once
/// \file
/// The wire-frame file (JSON, format "bestpick.wireframe", version 1): segments in metres, part frame.

#include <string>

#include "bestpick/mesh/wireframe.hpp"

namespace bestpick::io {

/// \throws InputError naming the file and field path, or line and column (missing file, malformed JSON, wrong
///         format or version, an unknown unit, a segment that is not two 3-vectors, a coordinate beyond 1 km in the
///         file's unit, a zero-length segment, no segments)
mesh::Wireframe LoadWireframe(const std::string& path);
mesh::Wireframe WireframeFromJson(const std::string& json_text, const std::string& where = "wire-frame");
std::string WireframeToJson(const mesh::Wireframe& wireframe);
/// Written atomically.
void SaveWireframe(const mesh::Wireframe& wireframe, const std::string& path);

}  // namespace bestpick::io
