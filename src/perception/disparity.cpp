#include "bestpick/perception/disparity.hpp"

#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/perception/camera.hpp"
#include "perception/disparity_internal.hpp"

namespace bestpick::perception {
namespace {

int SgbmMode(const std::string& mode, const std::string& what) {
  if (mode == "sgbm") return cv::StereoSGBM::MODE_SGBM;
  if (mode == "hh") return cv::StereoSGBM::MODE_HH;
  if (mode == "3way") return cv::StereoSGBM::MODE_SGBM_3WAY;
  throw InputError(what + ".mode: expected 'sgbm', 'hh' or '3way', got '" + mode + "'");
}

}  // namespace

const std::vector<SgbmField>& SgbmFields() {
  constexpr int kAny = std::numeric_limits<int>::max();
  using P = SgbmParameters;
  static const std::vector<SgbmField> fields = {
      {"min_disparity", &P::min_disparity, -kAny, kAny, "the smallest disparity searched [px]"},
      // A width in pixels (OpenCV allocates per disparity).
      {"num_disparities", &P::num_disparities, 1, kMaxImageSide, "the disparities searched, a multiple of 16"},
      {"block_size", &P::block_size, -kAny, kAny, "the matched block's side, odd, 1..255"},
      {"p1", &P::p1, -kAny, kAny, "smoothness penalty of a 1-pixel disparity change (0: 8 x block_size^2)"},
      {"p2", &P::p2, -kAny, kAny, "smoothness penalty of a larger change (0: 32 x block_size^2)"},
      {"disp12_max_diff", &P::disp12_max_diff, -kAny, kAny, "left-right check tolerance [px], < 0: off"},
      {"pre_filter_cap", &P::pre_filter_cap, -kAny, kAny, "the pre-filter's clip, >= 1"},
      {"uniqueness_ratio", &P::uniqueness_ratio, -kAny, kAny, "margin [%] of the best match over the second"},
      {"speckle_window_size", &P::speckle_window_size, -kAny, kAny, "largest speckle removed [px], 0: none"},
      {"speckle_range", &P::speckle_range, -kAny, kAny, "disparity range within a speckle"},
  };
  return fields;
}

void SgbmParameters::Validate(const std::string& what) const {
  // A disparity is a shift within the image: beyond the largest image side it can match no pixel.
  if (min_disparity < -kMaxImageSide || min_disparity > kMaxImageSide) {
    throw InputError(what + ".min_disparity: expected pixels within +-" + std::to_string(kMaxImageSide) + ", got " +
                     std::to_string(min_disparity));
  }
  if (num_disparities <= 0 || num_disparities % 16 != 0) {
    throw InputError(what + ".num_disparities: expected a positive multiple of 16, got " +
                     std::to_string(num_disparities));
  }
  if (block_size < 1 || block_size > 255 || block_size % 2 == 0) {
    throw InputError(what + ".block_size: expected an odd number in 1..255, got " + std::to_string(block_size));
  }
  if (p1 < 0 || p2 < 0 || (p1 > 0 && p2 > 0 && p2 <= p1)) {
    throw InputError(what + ".p1/p2: expected 0 (automatic) or 0 < p1 < p2, got " + std::to_string(p1) + ", " +
                     std::to_string(p2));
  }
  if (pre_filter_cap < 1 || uniqueness_ratio < 0 || speckle_window_size < 0 || speckle_range < 0) {
    throw InputError(what +
                     ": expected pre_filter_cap >= 1 and non-negative uniqueness_ratio, "
                     "speckle_window_size, speckle_range");
  }
  SgbmMode(mode, what);
}

ImageF ComputeDisparity(const ImageU8& left, const ImageU8& right, const SgbmParameters& parameters) {
  parameters.Validate();
  internal::CheckStereoPair(left, right);
  // Beyond the image's width the search leaves the right image at every pixel: an error in the parameters (or in
  // the image's level), not an empty map.
  const long search_end = static_cast<long>(parameters.min_disparity) + parameters.num_disparities;
  if (search_end > left.cols() || parameters.min_disparity <= -left.cols()) {
    throw InputError("stereo.min_disparity: the search " + std::to_string(parameters.min_disparity) + ".." +
                     std::to_string(search_end - 1) + " px leaves the " + std::to_string(left.cols()) +
                     "-pixel-wide image: no pixel could be matched");
  }
  const int block = parameters.block_size;
  const int p1 = parameters.p1 > 0 ? parameters.p1 : 8 * block * block;
  const int p2 = parameters.p2 > 0 ? parameters.p2 : 32 * block * block;
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(parameters.min_disparity, parameters.num_disparities, block, p1,
                                                        p2, parameters.disp12_max_diff, parameters.pre_filter_cap,
                                                        parameters.uniqueness_ratio, parameters.speckle_window_size,
                                                        parameters.speckle_range, SgbmMode(parameters.mode, "stereo"));
  const int rows = static_cast<int>(left.rows()), cols = static_cast<int>(left.cols());
  const cv::Mat l(rows, cols, CV_8UC1, const_cast<std::uint8_t*>(left.data()));
  const cv::Mat r(rows, cols, CV_8UC1, const_cast<std::uint8_t*>(right.data()));
  cv::Mat fixed;  // CV_16S, disparity × 16; invalid = (min_disparity − 1) × 16
  sgbm->compute(l, r, fixed);
  return internal::DisparityFromFixedPoint(fixed, parameters.min_disparity);
}

namespace internal {

void CheckStereoPair(const ImageU8& left, const ImageU8& right) {
  if (left.size() == 0 || right.size() == 0) throw InputError("stereo pair: the images are empty");
  if (left.rows() != right.rows() || left.cols() != right.cols()) {
    throw InputError("stereo pair: the left image is " + std::to_string(left.cols()) + " x " +
                     std::to_string(left.rows()) + ", the right one " + std::to_string(right.cols()) + " x " +
                     std::to_string(right.rows()) + ": expected the same size");
  }
}

ImageF DisparityFromFixedPoint(const cv::Mat& fixed, int min_disparity) {
  ImageF disparity(fixed.rows, fixed.cols);
  const float invalid = static_cast<float>(min_disparity - 1);
  for (int v = 0; v < fixed.rows; ++v) {
    const std::int16_t* in = fixed.ptr<std::int16_t>(v);
    for (int u = 0; u < fixed.cols; ++u) {
      const float d = in[u] / 16.0f;
      disparity(v, u) = d < min_disparity ? invalid : d;
    }
  }
  return disparity;
}

}  // namespace internal

Mask InvalidDisparity(const ImageF& disparity, int min_disparity) {
  Mask mask(disparity.rows(), disparity.cols());
  for (Eigen::Index i = 0; i < disparity.size(); ++i) {
    const float d = disparity.data()[i];
    mask.data()[i] = !(std::isfinite(d) && d >= min_disparity);
  }
  return mask;
}

}  // namespace bestpick::perception
