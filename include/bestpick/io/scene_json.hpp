#pragma once
/// \file
/// The scene file (JSON, format "bestpick.scene", version 1): the online stage's input. The README documents it.

#include <string>

#include "bestpick/scene/scene_description.hpp"

namespace bestpick::io {

/// Reads a scene file; relative paths in it are relative to its folder (kept as written; `directory` is set).
/// \throws InputError naming the file and field: a missing file, malformed JSON, a wrong format or version, a
///         missing or mistyped field, a bad pose, a bad camera, bin or stereo parameter, a candidate whose
///         part index is out of range
scene::SceneDescription LoadScene(const std::string& path);
scene::SceneDescription SceneFromJson(const std::string& json_text, const std::string& where = "scene");
std::string SceneToJson(const scene::SceneDescription& scene);
/// Written atomically.
void SaveScene(const scene::SceneDescription& scene, const std::string& path);

}  // namespace bestpick::io
