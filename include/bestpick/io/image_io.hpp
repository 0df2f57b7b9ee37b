#pragma once
/// \file
/// Image files: PNG through libpng (src/io/png_codec.cpp), and depth maps as 16-bit counts.

#include <cstdint>
#include <string>

#include "bestpick/perception/image.hpp"

namespace bestpick::io {

using perception::ImageF;
using perception::ImageU16;
using perception::ImageU8;

/// The largest image file the readers accept.
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{1} << 30;

/// Reads an 8-bit grey PNG (colour converted to grey, 16 bits to their high byte; at most 20000 pixels a side and
/// 100 M pixels).
/// \throws InputError naming the path when the file is missing, too large, or not a readable image
ImageU8 ReadGrayImage(const std::string& path);
/// Reads one image of a stereo pair: as ReadGrayImage(), but only from 8 bits a channel. A 16-bit image there is a
/// depth map in the wrong field, whose high bytes SGBM would match as if they were grey levels.
/// \throws InputError naming the path and `field` (for example "images.left") for a 16-bit image, and as
///         ReadGrayImage() does
ImageU8 ReadStereoImage(const std::string& path, const std::string& field);
/// Reads a 16-bit single-channel PNG as it is stored (a depth map in counts).
/// \throws InputError naming the path when the file is missing or not a readable 16-bit single-channel PNG
ImageU16 ReadDepthPng(const std::string& path);

/// Writes an 8- or 16-bit grey PNG atomically (temporary file, then rename).
/// \throws InputError when the file cannot be written
void WritePng(const ImageU8& image, const std::string& path);
void WritePng(const ImageU16& image, const std::string& path);

/// Depth in metres → uint16 counts of `metres_per_count` (rounded; 0 stays 0 = no depth).
/// \throws InputError when a depth does not fit in 16 bits at that scale
ImageU16 DepthToCounts(const ImageF& depth_m, double metres_per_count);
ImageF CountsToDepth(const ImageU16& counts, double metres_per_count);

}  // namespace bestpick::io
