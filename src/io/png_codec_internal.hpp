#pragma once
// PNG encoding and decoding with libpng directly: every libpng error becomes one InputError naming the file, its
// warnings stay off stderr, and the size is checked before any pixel is allocated. (OpenCV's decoder prints libpng's
// messages and gives only an empty image back.)

#include <string>

#include "bestpick/io/image_io.hpp"

namespace bestpick::io::png {

/// The largest width or height, and pixel count, a PNG may declare (a 2064 × 1544 sensor map is 3.2 M).
inline constexpr unsigned kMaxPngSide = 20000;
inline constexpr double kMaxPngPixels = 100e6;

/// Whether the bytes start with the PNG signature.
bool LooksLikePng(const std::string& bytes);

/// An 8-bit grey image: colour converted with BT.601 weights, alpha dropped, 16 bits cut to their high byte.
/// \throws InputError "<where>: ..." for anything that is not a readable PNG within the limits
ImageU8 DecodeGrayPng(const std::string& bytes, const std::string& where);
/// A 16-bit single-channel PNG, its counts exactly as stored.
/// \throws InputError as above, or when the image is not 16-bit grey
ImageU16 DecodeDepthPng(const std::string& bytes, const std::string& where);

/// What a PNG's header says, read without decoding the pixels.
struct PngHeader {
  int width = 0, height = 0, bit_depth = 0;
  bool grey = false;
};
/// \throws InputError as above for a file that is not a PNG or whose header is broken
PngHeader DecodePngHeader(const std::string& bytes, const std::string& where);

/// The PNG bytes of a grey image (8 or 16 bits).
std::string EncodePng(const ImageU8& image, const std::string& where);
std::string EncodePng(const ImageU16& image, const std::string& where);

}  // namespace bestpick::io::png
