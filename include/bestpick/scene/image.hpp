#pragma once
/// \file
/// Images as row-major Eigen matrices (row = image row v, column = image column u), and PNG / image file I/O.
/// PNG through libpng (src/scene/png_codec.cpp).

#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace bestpick::scene {

template <typename T>
using Image = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ImageU8 = Image<std::uint8_t>;    ///< grey-level images
using ImageU16 = Image<std::uint16_t>;  ///< depth PNGs (counts of a scale)
using ImageF = Image<float>;            ///< depth (metres, 0 = none) and disparity (pixels)
using ImageI = Image<std::int32_t>;     ///< instance ids
using Mask = Image<std::uint8_t>;       ///< 0 / 1

/// The largest image file the readers accept.
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{1} << 30;

/// Reads an 8-bit grey PNG (colour converted to grey, 16 bits to their high byte; at most 20000 pixels a side and
/// 100 M pixels).
/// \throws InputError naming the path when the file is missing, too large, or not a readable image
ImageU8 ReadGrayImage(const std::string& path);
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

}  // namespace bestpick::scene
