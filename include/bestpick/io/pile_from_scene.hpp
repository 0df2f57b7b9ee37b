#pragma once
/// \file
/// The pile model of a scene file's content: reads its images (the stereo pair, or the depth PNG), its calibration
/// and, unless given, its part mesh, then builds pile::PileModel from that data.

#include "bestpick/io/scene_description.hpp"
#include "bestpick/mesh/part_model.hpp"
#include "bestpick/pile/pile_model.hpp"

namespace bestpick::io {

/// The stereo pair through SGBM when the scene has one, else its depth PNG. The part is the scene's mesh
/// (`part_path`) unless `part` is given (build it once per part and pass it every cycle). Candidates become part
/// instances. The stage times start with the reading ("part model", "read", "disparity (SGBM)").
/// \throws InputError naming the file or field for missing or mismatched images, a bad calibration, no part
pile::PileModel PileModelFromScene(const SceneDescription& scene, const pile::PileOptions& options = {},
                                   const mesh::PartModel* part = nullptr);

}  // namespace bestpick::io
