#include "bestpick/scene/image.hpp"

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"

namespace bestpick::scene {
namespace {

cv::Mat ReadImageFile(const std::string& path, int flags) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such image file");
  cv::Mat image;
  try {
    image = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot read the image (" + e.what() + ")");
  }
  if (image.empty()) throw InputError(path + ": not an image file OpenCV can read");
  return image;
}

void WriteImageFile(const cv::Mat& image, const std::string& path) {
  // imwrite picks the codec by the extension: PNG whatever the target is called.
  std::string temporary = TemporaryPathBeside(path);
  if (std::filesystem::path(temporary).extension() != ".png") temporary += ".png";
  bool written = false;
  try {
    written = cv::imwrite(temporary, image);
  } catch (const cv::Exception& e) {
    std::filesystem::remove(temporary);
    throw Error(path + ": cannot write the image (" + e.what() + ")");
  }
  if (!written) {
    std::filesystem::remove(temporary);
    throw Error(path + ": cannot write the image");
  }
  CommitTemporaryFile(temporary, path);
}

}  // namespace

ImageU8 ReadGrayImage(const std::string& path) {
  cv::Mat image = ReadImageFile(path, cv::IMREAD_GRAYSCALE);
  if (image.depth() != CV_8U) throw InputError(path + ": expected an 8-bit image");
  ImageU8 out(image.rows, image.cols);
  for (int r = 0; r < image.rows; ++r) std::copy_n(image.ptr<std::uint8_t>(r), image.cols, out.row(r).data());
  return out;
}

ImageU16 ReadDepthPng(const std::string& path) {
  cv::Mat image = ReadImageFile(path, cv::IMREAD_UNCHANGED);
  if (image.depth() != CV_16U || image.channels() != 1) {
    throw InputError(path + ": expected a 16-bit single-channel depth image");
  }
  ImageU16 out(image.rows, image.cols);
  for (int r = 0; r < image.rows; ++r) std::copy_n(image.ptr<std::uint16_t>(r), image.cols, out.row(r).data());
  return out;
}

void WritePng(const ImageU8& image, const std::string& path) {
  const cv::Mat view(static_cast<int>(image.rows()), static_cast<int>(image.cols()), CV_8UC1,
                     const_cast<std::uint8_t*>(image.data()));
  WriteImageFile(view, path);
}

void WritePng(const ImageU16& image, const std::string& path) {
  const cv::Mat view(static_cast<int>(image.rows()), static_cast<int>(image.cols()), CV_16UC1,
                     const_cast<std::uint16_t*>(image.data()));
  WriteImageFile(view, path);
}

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

}  // namespace bestpick::scene
