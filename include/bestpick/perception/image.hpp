#pragma once
/// \file
/// Images as row-major Eigen matrices (row = image row v, column = image column u). Their files: io/image_io.hpp.

#include <cstdint>

#include <Eigen/Core>

namespace bestpick::perception {

template <typename T>
using Image = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ImageU8 = Image<std::uint8_t>;    ///< grey-level images
using ImageU16 = Image<std::uint16_t>;  ///< depth PNGs (counts of a scale)
using ImageF = Image<float>;            ///< depth (metres, 0 = none) and disparity (pixels)
using ImageI = Image<std::int32_t>;     ///< instance ids
using Mask = Image<std::uint8_t>;       ///< 0 / 1

}  // namespace bestpick::perception
