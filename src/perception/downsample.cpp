#include "bestpick/perception/downsample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bestpick/core/error.hpp"

namespace bestpick::perception {
namespace {

void CheckGrid(Eigen::Index rows, Eigen::Index cols, int factor) {
  if (factor < 1) throw InputError("down-sampling factor: expected an integer >= 1, got " + std::to_string(factor));
  if (rows / factor < 2 || cols / factor < 2) {
    throw InputError("down-sampling factor " + std::to_string(factor) + " leaves no grid of the " +
                     std::to_string(cols) + " x " + std::to_string(rows) + " map");
  }
}

bool ValidDepth(float z) { return std::isfinite(z) && z > 0; }

// Batcher's odd–even merge sort of 16 values: 63 compare–exchanges at fixed places, no data-dependent branch. On
// the blocks of a 4 × 4 step it is ~10 × as fast as std::nth_element, whose partitioning mispredicts on noisy
// disparities (bestpick-bench --filter sensor-cycle, "down-sample").
constexpr size_t kNetworkSize = 16;
struct CompareExchange {
  unsigned char low, high;
};
constexpr CompareExchange kSixteenSorter[] = {
    {0, 1},   {2, 3},  {4, 5},  {6, 7},   {8, 9},   {10, 11}, {12, 13}, {14, 15}, {0, 2},   {1, 3},   {4, 6},
    {5, 7},   {8, 10}, {9, 11}, {12, 14}, {13, 15}, {1, 2},   {5, 6},   {9, 10},  {13, 14}, {0, 4},   {1, 5},
    {2, 6},   {3, 7},  {8, 12}, {9, 13},  {10, 14}, {11, 15}, {2, 4},   {3, 5},   {10, 12}, {11, 13}, {1, 2},
    {3, 4},   {5, 6},  {9, 10}, {11, 12}, {13, 14}, {0, 8},   {1, 9},   {2, 10},  {3, 11},  {4, 12},  {5, 13},
    {6, 14},  {7, 15}, {4, 8},  {5, 9},   {6, 10},  {7, 11},  {2, 4},   {3, 5},   {6, 8},   {7, 9},   {10, 12},
    {11, 13}, {1, 2},  {3, 4},  {5, 6},   {7, 8},   {9, 10},  {11, 12}, {13, 14},
};

template <typename T>
void SortSixteen(T* values) {
#pragma GCC unroll 64
  for (const CompareExchange& c : kSixteenSorter) {
    const T low = std::min(values[c.low], values[c.high]), high = std::max(values[c.low], values[c.high]);
    values[c.low] = low;
    values[c.high] = high;
  }
}

// For every factor × factor block of `map`: the median of its pixels that `is_valid(y, x)` accepts (the lower
// one of an even count, or the upper), handed to `store(v, u, &median)`, or `store(v, u, nullptr)` when fewer than
// half the block is valid. One pass over the map, rows of blocks in parallel (each cell is its own: the result
// does not depend on the threads).
template <typename T, typename IsValid, typename Store>
void ForEachBlockMedian(const Image<T>& map, int factor, bool lower_median, IsValid is_valid, Store store) {
  CheckGrid(map.rows(), map.cols(), factor);
  const int rows = static_cast<int>(map.rows()) / factor, cols = static_cast<int>(map.cols()) / factor;
  const int needed = (factor * factor + 1) / 2;
  const bool small_blocks = static_cast<size_t>(factor) * factor <= kNetworkSize;
#pragma omp parallel for schedule(static)
  for (int v = 0; v < rows; ++v) {
    std::vector<T> block(std::max(static_cast<size_t>(factor) * factor, kNetworkSize));
    for (int u = 0; u < cols; ++u) {
      size_t n = 0;
      for (int y = v * factor; y < (v + 1) * factor; ++y) {
        const T* row = map.data() + static_cast<Eigen::Index>(y) * map.cols();
        for (int x = u * factor; x < (u + 1) * factor; ++x) {
          if (is_valid(y, x)) block[n++] = row[x];
        }
      }
      if (static_cast<int>(n) < needed || n == 0) {
        store(v, u, nullptr);
        continue;
      }
      const size_t mid = lower_median ? (n - 1) / 2 : n / 2;
      if (small_blocks) {
        // Padded with the type's largest value, which sorts after every pixel: block[mid] is the same order statistic.
        std::fill(block.begin() + static_cast<std::ptrdiff_t>(n), block.end(), std::numeric_limits<T>::max());
        SortSixteen(block.data());
      } else {
        std::nth_element(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(mid),
                         block.begin() + static_cast<std::ptrdiff_t>(n));
      }
      store(v, u, &block[mid]);
    }
  }
}

// The block median of a depth map's valid pixels (`is_valid` on the value), in metres, 0 where there is none.
template <typename T, typename IsValid, typename Convert>
ImageF BlockMedianDepth(const Image<T>& map, int factor, IsValid is_valid, Convert to_metres) {
  CheckGrid(map.rows(), map.cols(), factor);
  ImageF out(map.rows() / factor, map.cols() / factor);
  ForEachBlockMedian(
      map, factor, /*lower_median=*/true, [&](int y, int x) { return is_valid(map(y, x)); },
      [&](int v, int u, const T* median) { out(v, u) = median != nullptr ? to_metres(*median) : 0.0f; });
  return out;
}

// The median of the valid values on a lattice of at most ~128 × 128 pixels; `value_at(v, u)` is NaN where the
// pixel is not valid.
template <typename ValueAt>
double LatticeMedian(Eigen::Index rows, Eigen::Index cols, ValueAt value_at) {
  const Eigen::Index step = std::max<Eigen::Index>(1, std::max(rows, cols) / 128);
  std::vector<double> values;
  for (Eigen::Index v = step / 2; v < rows; v += step) {
    for (Eigen::Index u = step / 2; u < cols; u += step) {
      const double value = value_at(v, u);
      if (std::isfinite(value)) values.push_back(value);
    }
  }
  if (values.empty()) return 0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  return values[mid];
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

int DownsampleForCell(double fx, double typical_depth, double cell_size, int width, int height) {
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"fx", fx}, {"typical depth", typical_depth}, {"cell size", cell_size}}) {
    if (!(std::isfinite(value) && value > 0)) {
      throw InputError(std::string("down-sampling: expected a finite ") + name + " > 0, got " + std::to_string(value));
    }
  }
  if (width < 2 || height < 2) throw InputError("down-sampling: the map is smaller than 2 x 2");
  const double steps = std::round(cell_size * fx / typical_depth);
  const int largest = std::min(width, height) / 2;
  return static_cast<int>(std::clamp(steps, 1.0, static_cast<double>(largest)));
}

double TypicalDepth(const ImageF& depth_m) {
  return LatticeMedian(depth_m.rows(), depth_m.cols(), [&](Eigen::Index v, Eigen::Index u) {
    return ValidDepth(depth_m(v, u)) ? static_cast<double>(depth_m(v, u)) : kNaN;
  });
}

double TypicalDepth(const ImageU16& counts, double metres_per_count) {
  return LatticeMedian(counts.rows(), counts.cols(), [&](Eigen::Index v, Eigen::Index u) {
    return counts(v, u) != 0 ? counts(v, u) * metres_per_count : kNaN;
  });
}

double TypicalValue(const ImageF& map, const Mask& invalid) {
  if (invalid.rows() != map.rows() || invalid.cols() != map.cols()) {
    throw InputError("map: the invalid mask differs from the map in size");
  }
  return LatticeMedian(map.rows(), map.cols(), [&](Eigen::Index v, Eigen::Index u) {
    return invalid(v, u) ? kNaN : static_cast<double>(map(v, u));
  });
}

void DownsampleMap(const ImageF& map, const Mask& invalid, int factor, ImageF& out, Mask& out_invalid) {
  if (invalid.rows() != map.rows() || invalid.cols() != map.cols()) {
    throw InputError("depth map: the invalid mask is " + std::to_string(invalid.cols()) + " x " +
                     std::to_string(invalid.rows()) + ", the map " + std::to_string(map.cols()) + " x " +
                     std::to_string(map.rows()) + ": expected the same size");
  }
  CheckGrid(map.rows(), map.cols(), factor);
  out.resize(map.rows() / factor, map.cols() / factor);
  out_invalid.resize(out.rows(), out.cols());
  ForEachBlockMedian(
      map, factor, /*lower_median=*/false, [&](int y, int x) { return invalid(y, x) == 0; },
      [&](int v, int u, const float* median) {
        out(v, u) = median != nullptr ? *median : 0.0f;
        out_invalid(v, u) = median != nullptr ? 0 : 1;
      });
}

ImageF DownsampleDepth(const ImageF& depth_m, int factor) {
  return BlockMedianDepth(depth_m, factor, ValidDepth, [](float z) { return z; });
}

ImageF DownsampleDepth(const ImageU16& counts, double metres_per_count, int factor) {
  return BlockMedianDepth(
      counts, factor, [](std::uint16_t c) { return c != 0; },
      [metres_per_count](std::uint16_t c) { return static_cast<float>(c * metres_per_count); });
}

PinholeCamera DownsampledCamera(const PinholeCamera& camera, int factor) {
  // Grid point (v, u) sits at the centre of its block: full-resolution pixel factor · u + (factor − 1) / 2.
  PinholeCamera out = camera;
  out.width = camera.width / factor;
  out.height = camera.height / factor;
  out.fx = camera.fx / factor;
  out.fy = camera.fy / factor;
  out.cx = (camera.cx - 0.5 * (factor - 1)) / factor;
  out.cy = (camera.cy - 0.5 * (factor - 1)) / factor;
  return out;
}

}  // namespace bestpick::perception
