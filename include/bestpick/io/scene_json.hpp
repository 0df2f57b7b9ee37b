#pragma once
/// \file
/// The scene file (JSON, format "bestpick.scene", version 1): the online stage's input. docs/file-formats.md documents
/// it.

#include <string>

#include "bestpick/io/scene_description.hpp"

namespace bestpick::io {

/// Reads a scene file; relative paths in it are relative to its folder (kept as written; `directory` is set).
/// \throws InputError naming the file and field path (or line and column for text that is not JSON): a missing
///         file, malformed JSON, a wrong format or version, a missing or mistyped field, a bad pose or one beyond
///         1 km, a bad camera (fx, fy in [1, 1e6] px, cx, cy within ±40000 px, width and height in 1..20000), bin or
///         stereo parameter, no candidate or more than 1000, a candidate whose part index is out of range
io::SceneDescription LoadScene(const std::string& path);
io::SceneDescription SceneFromJson(const std::string& json_text, const std::string& where = "scene");
std::string SceneToJson(const io::SceneDescription& scene);
/// Written atomically.
void SaveScene(const io::SceneDescription& scene, const std::string& path);

}  // namespace bestpick::io
