#pragma once
/// \file
/// Camera files of the BOP benchmark format (bop.felk.cvut.cz), as depth sensors' datasets ship them: a per-image
/// `scene_camera.json` ({"<image id>": {"cam_K": [9 numbers, row-major], "depth_scale": s, ...}}), one such entry
/// on its own, or a dataset `camera.json` ({"fx", "fy", "cx", "cy", "width", "height", "depth_scale"}). BOP depth
/// PNGs hold depth [mm] = count × depth_scale.

#include <string>

#include "bestpick/perception/camera.hpp"

namespace bestpick::io {

struct BopCamera {
  perception::PinholeCamera intrinsics;  ///< width × height: the file's, else 0 (take them from the depth image)
  double depth_metres_per_count = 1e-3;  ///< depth_scale × 1 mm (1 mm when the file has no depth_scale)
};

/// \param image_id the entry of a per-image file to read; "" = the lowest id
/// \throws InputError naming the file and field path: a missing file, malformed JSON, no cam_K (or fx…), a bad
///         matrix (fx, fy in [1, 1e6] px, cx, cy within ±40000 px), width or height outside 1..20000, a depth_scale
///         not in (0, 1000], an image id not in the file
BopCamera LoadBopCamera(const std::string& path, const std::string& image_id = "");

}  // namespace bestpick::io
