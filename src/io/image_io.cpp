#include "bestpick/io/image_io.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "io/png_codec_internal.hpp"

namespace bestpick::io {
namespace {

std::string ReadImageBytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such image file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxImageFileBytes)
    throw InputError(path + ": " + std::to_string(size >> 20) + " MiB, more than the limit of 1024 MiB for an image");
  return ReadFile(path);
}

}  // namespace

// PNG only: OpenCV's decoders for the other formats (GDAL, DICOM, ...) are a large surface that a damaged file
// drives to gigabyte allocations.
ImageU8 ReadGrayImage(const std::string& path) { return png::DecodeGrayPng(ReadImageBytes(path), path); }

ImageU8 ReadStereoImage(const std::string& path, const std::string& field) {
  const std::string bytes = ReadImageBytes(path);
  if (png::DecodePngHeader(bytes, path).bit_depth > 8)
    throw InputError(path + ": a 16-bit image, expected an 8-bit grey or colour image for " + field +
                     " (a depth map goes in images.depth)");
  return png::DecodeGrayPng(bytes, path);
}

ImageU16 ReadDepthPng(const std::string& path) { return png::DecodeDepthPng(ReadImageBytes(path), path); }

void WritePng(const ImageU8& image, const std::string& path) { WriteFileAtomic(path, png::EncodePng(image, path)); }

void WritePng(const ImageU16& image, const std::string& path) { WriteFileAtomic(path, png::EncodePng(image, path)); }

ImageU16 DepthToCounts(const ImageF& depth_m, double metres_per_count) {
  if (!(std::isfinite(metres_per_count) && metres_per_count > 0)) {
    throw InputError("depth scale: expected a positive metres-per-count, got " + std::to_string(metres_per_count));
  }
  ImageU16 out(depth_m.rows(), depth_m.cols());
  for (Eigen::Index i = 0; i < depth_m.size(); ++i) {
    const double z = depth_m.data()[i];
    if (!(std::isfinite(z) && z > 0)) {
      out.data()[i] = 0;
      continue;
    }
    const double counts = std::round(z / metres_per_count);
    if (counts > 65535) {
      throw InputError("depth " + std::to_string(z) + " m does not fit in 16 bits at " +
                       std::to_string(metres_per_count) + " m per count");
    }
    out.data()[i] = static_cast<std::uint16_t>(counts);
  }
  return out;
}

ImageF CountsToDepth(const ImageU16& counts, double metres_per_count) {
  if (!(std::isfinite(metres_per_count) && metres_per_count > 0)) {
    throw InputError("depth scale: expected a positive metres-per-count, got " + std::to_string(metres_per_count));
  }
  return (counts.cast<double>() * metres_per_count).cast<float>();
}

}  // namespace bestpick::io
