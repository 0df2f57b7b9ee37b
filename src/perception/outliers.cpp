#include "bestpick/perception/outliers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "bestpick/core/error.hpp"

namespace bestpick::perception {

void OutlierOptions::Validate(const std::string& what) const {
  if (speckle_size < 0 || median_radius < 0 || min_support < 0) {
    throw InputError(what + ": expected speckle_size, median_radius and min_support >= 0");
  }
  if (!(std::isfinite(speckle_range) && speckle_range >= 0 && std::isfinite(mad_k) && mad_k > 0 &&
        std::isfinite(mad_floor) && mad_floor >= 0)) {
    throw InputError(what + ": expected speckle_range >= 0, mad_k > 0 and mad_floor >= 0 (finite)");
  }
}

namespace {

int CullSpeckles(const ImageF& map, Mask& invalid, const OutlierOptions& options) {
  // filterSpeckles works on 16-bit fixed point with a value for "invalid": scale the valid values into it (1/16
  // steps, as SGBM's own output, when they fit) and mark invalid pixels with the lowest 16-bit value.
  const int rows = static_cast<int>(map.rows()), cols = static_cast<int>(map.cols());
  double largest = 0;
  for (Eigen::Index i = 0; i < map.size(); ++i) {
    if (!invalid.data()[i]) largest = std::max(largest, std::abs(static_cast<double>(map.data()[i])));
  }
  const double scale = largest > 0 ? std::min(16.0, 32000.0 / largest) : 16.0;
  const std::int16_t marker = std::numeric_limits<std::int16_t>::min();
  cv::Mat work(rows, cols, CV_16S);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      work.at<std::int16_t>(v, u) = invalid(v, u) ? marker : static_cast<std::int16_t>(std::lround(scale * map(v, u)));
    }
  }
  cv::filterSpeckles(work, marker, options.speckle_size, scale * options.speckle_range);
  int removed = 0;
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      if (!invalid(v, u) && work.at<std::int16_t>(v, u) == marker) {
        invalid(v, u) = 1;
        ++removed;
      }
    }
  }
  return removed;
}

// Whether the median of `window` (its element of rank size / 2, as below) lies within `reach` of `centre`, told by
// counting alone: then |centre − median| <= k · mad_floor <= k · max(MAD, mad_floor), and the centre stays, whatever
// the MAD. Most pixels of a smooth surface pass here and skip both selections. The reach is shrunk by a millionth so
// that the float subtraction of the full test cannot round a median at the edge the other way.
bool MedianWithinFloor(const std::vector<float>& window, float centre, double reach) {
  const double low = centre - reach * (1 - 1e-6), high = centre + reach * (1 - 1e-6);
  int below = 0, above = 0;
  for (const float w : window) {
    below += w < low;
    above += w > high;
  }
  const int n = static_cast<int>(window.size()), mid = n / 2;
  // rank mid is >= low when at most mid values are below it, and <= high when at most n − 1 − mid are above it.
  return below <= mid && above <= n - 1 - mid;
}

int CullByLocalMedian(const ImageF& map, Mask& invalid, const OutlierOptions& options) {
  const int rows = static_cast<int>(map.rows()), cols = static_cast<int>(map.cols());
  const int r = options.median_radius;
  const Mask before = invalid;  // every test sees the same input: the result does not depend on the order
  int removed = 0;
#pragma omp parallel for schedule(static) reduction(+ : removed)
  for (int v = 0; v < rows; ++v) {
    std::vector<float> window, deviations;
    window.reserve((2 * r + 1) * (2 * r + 1));
    for (int u = 0; u < cols; ++u) {
      if (before(v, u)) continue;
      window.clear();
      for (int dv = -r; dv <= r; ++dv) {
        const int y = v + dv;
        if (y < 0 || y >= rows) continue;
        for (int du = -r; du <= r; ++du) {
          const int x = u + du;
          if (x >= 0 && x < cols && !before(y, x)) window.push_back(map(y, x));
        }
      }
      bool outlier = static_cast<int>(window.size()) < options.min_support;
      if (!outlier && MedianWithinFloor(window, map(v, u), options.mad_k * options.mad_floor)) continue;
      if (!outlier) {
        const size_t mid = window.size() / 2;
        std::nth_element(window.begin(), window.begin() + mid, window.end());
        const float median = window[mid];
        deviations.resize(window.size());
        for (size_t i = 0; i < window.size(); ++i) deviations[i] = std::abs(window[i] - median);
        std::nth_element(deviations.begin(), deviations.begin() + mid, deviations.end());
        const double mad = std::max<double>(deviations[mid], options.mad_floor);
        outlier = std::abs(map(v, u) - median) > options.mad_k * mad;
      }
      if (outlier) {
        invalid(v, u) = 1;
        ++removed;
      }
    }
  }
  return removed;
}

}  // namespace

OutlierReport CullOutliers(const ImageF& map, Mask& invalid, const OutlierOptions& options) {
  options.Validate();
  if (map.size() == 0) throw InputError("depth map: the map is empty");
  if (invalid.rows() != map.rows() || invalid.cols() != map.cols()) {
    throw InputError("depth map: the invalid mask is " + std::to_string(invalid.cols()) + " x " +
                     std::to_string(invalid.rows()) + ", the map " + std::to_string(map.cols()) + " x " +
                     std::to_string(map.rows()) + ": expected the same size");
  }
  for (Eigen::Index i = 0; i < map.size(); ++i) {
    if (!std::isfinite(map.data()[i])) invalid.data()[i] = 1;
  }
  OutlierReport report;
  if (options.speckle_size > 0) report.speckle_pixels = CullSpeckles(map, invalid, options);
  if (options.median_radius > 0) report.median_pixels = CullByLocalMedian(map, invalid, options);
  return report;
}

}  // namespace bestpick::perception
