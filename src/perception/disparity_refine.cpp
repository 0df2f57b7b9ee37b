#include "bestpick/perception/disparity_refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "bestpick/core/error.hpp"
#include "bestpick/perception/stereo_pyramid.hpp"
#include "perception/disparity_internal.hpp"

namespace bestpick::perception {
namespace {

// The tiles that share one cost volume: small, so that the union of their pixels' bands stays narrow, and wide
// enough for the vector passes along their rows. On the demo pair 8 × 32 took 0.94 × the time of 8 × 16 and
// 0.75 × that of 8 × 8. The result does not depend on them: each pixel searches its own band, and a right pixel's
// best match keeps the lowest disparity of a tie whatever the tile (d = x − x_right grows with x).
constexpr int kTileRows = 8, kTileCols = 32;

// SGBM's pre-filter: the x-Sobel of the image, clipped to ±cap.
cv::Mat Prefilter(const ImageU8& image, int cap) {
  const cv::Mat in(static_cast<int>(image.rows()), static_cast<int>(image.cols()), CV_8UC1,
                   const_cast<std::uint8_t*>(image.data()));
  cv::Mat sobel;
  cv::Sobel(in, sobel, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REFLECT_101);
  cv::Mat clipped;
  cv::max(cv::min(sobel, cap), -cap, clipped);
  return clipped;
}

// The search band of every coarse pixel, for the full-resolution pixels it covers: [lo, hi] from the coarse
// disparity's minimum and maximum over the 3 × 3 coarse pixels around it, scaled and widened by the scale; lo > hi
// where none of them is valid. (A full-resolution pixel x also searches no d > x: its match would leave the image.)
struct Bands {
  int width = 0;  // coarse pixels per row
  std::vector<std::int16_t> lo, hi;
};

Bands SearchBands(const ImageF& coarse, float coarse_min, int scale, int d_min, int d_max) {
  const int h = static_cast<int>(coarse.rows()), w = static_cast<int>(coarse.cols());
  constexpr float kNone = std::numeric_limits<float>::infinity();
  // The 3 × 3 minimum and maximum, separably: along the rows, then down the columns.
  std::vector<float> row_min(static_cast<std::size_t>(h) * w), row_max(row_min.size());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      float lo = kNone, hi = -kNone;
      for (int uu = std::max(0, u - 1); uu <= std::min(w - 1, u + 1); ++uu) {
        const float d = coarse(v, uu);
        if (!(d >= coarse_min && d < kNone)) continue;  // invalid, NaN or infinite
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      row_min[static_cast<std::size_t>(v) * w + u] = lo;
      row_max[static_cast<std::size_t>(v) * w + u] = hi;
    }
  }
  Bands bands;
  bands.width = w;
  bands.lo.assign(static_cast<std::size_t>(h) * w, 1);
  bands.hi.assign(bands.lo.size(), 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      float lo = kNone, hi = -kNone;
      for (int vv = std::max(0, v - 1); vv <= std::min(h - 1, v + 1); ++vv) {
        lo = std::min(lo, row_min[static_cast<std::size_t>(vv) * w + u]);
        hi = std::max(hi, row_max[static_cast<std::size_t>(vv) * w + u]);
      }
      if (!(lo <= hi)) continue;
      const std::size_t c = static_cast<std::size_t>(v) * w + u;
      bands.lo[c] = static_cast<std::int16_t>(std::max(d_min, static_cast<int>(std::floor(scale * lo)) - scale));
      bands.hi[c] = static_cast<std::int16_t>(std::min(d_max, static_cast<int>(std::ceil(scale * hi)) + scale));
    }
  }
  return bands;
}

// What one strip of rows needs: the padded pre-filtered images, the bands, the parameters.
struct MatchInput {
  const cv::Mat* left;   // pre-filtered, padded by r on every side
  const cv::Mat* right;  // pre-filtered, padded by r, and by right_left more on the left (see RefineDisparity)
  int right_left;        // the right image's extra left padding: max(d_max, 0)
  const Bands* bands;
  int rows, cols, level, scale, r, d_min, d_max, uniqueness_ratio, disp12_max_diff;  // scale = 2^level
};

// The refined disparities (× 16, SGBM's fixed point) of rows y0 .. y1 − 1 into `fixed`. Each strip owns its rows:
// the left–right check's right-image bests of a row come only from that row, so strips run in parallel and the
// result does not depend on their order. Cost is the block sums' type: int16 when they fit (twice the lanes).
template <typename Cost>
void MatchStrip(const MatchInput& in, int y0, int y1, cv::Mat& fixed) {
  const int cols = in.cols, r = in.r, th = y1 - y0;
  // The right image's best match of every pixel of the strip's rows, over the left pixels that search it:
  // offset by right_left and as long again right of the image for negative disparities, so that the vectorised
  // passes below may index x − d for any d of a tile's band.
  const std::size_t right_row = static_cast<std::size_t>(cols) + in.right_left + std::max(-in.d_min, 0) + 1;
  std::vector<Cost> right_cost(static_cast<std::size_t>(th) * right_row, std::numeric_limits<Cost>::max());
  std::vector<std::int16_t> right_disparity(right_cost.size(), -1);
  std::vector<std::int16_t> best_disparity(static_cast<std::size_t>(th) * cols, -1);
  std::vector<float> best_offset(best_disparity.size(), 0.0f);
  std::vector<Cost> volume, absolute(static_cast<std::size_t>(kTileRows + 2 * r) * (kTileCols + 2 * r)),
      vertical(static_cast<std::size_t>(kTileRows) * (kTileCols + 2 * r));
  const std::vector<std::int16_t>& band_lo = in.bands->lo;
  const std::vector<std::int16_t>& band_hi = in.bands->hi;
  const auto coarse_at = [&](int y, int x) {
    return static_cast<std::size_t>(y >> in.level) * in.bands->width + (x >> in.level);  // x, y >= 0
  };
  for (int x0 = 0; x0 < cols; x0 += kTileCols) {
    const int x1 = std::min(cols, x0 + kTileCols), tw = x1 - x0;
    int lo = in.d_max + 1, hi = in.d_min - 1;
    for (int y = y0; y < y1; y += std::min(in.scale, y1 - y)) {
      for (int x = x0; x < x1; x += in.scale) {
        const std::size_t c = coarse_at(y, x);
        if (band_lo[c] > band_hi[c]) continue;
        lo = std::min<int>(lo, band_lo[c]);
        hi = std::max<int>(hi, band_hi[c]);
      }
    }
    hi = std::min(hi, x1 - 1);
    if (lo > hi) continue;
    const int nd = hi - lo + 1, eh = th + 2 * r, ew = tw + 2 * r, slice = th * tw;
    // The block sums of |left − right| for every disparity of the tile's band: per disparity, the absolute
    // differences of the tile grown by the block's half side, summed down the columns, then along the rows.
    volume.resize(static_cast<std::size_t>(nd) * slice);
    for (int k = 0; k < nd; ++k) {
      const int d = lo + k;
      for (int ey = 0; ey < eh; ++ey) {
        const std::int16_t* __restrict l = in.left->ptr<std::int16_t>(y0 + ey) + x0;
        const std::int16_t* __restrict rr = in.right->ptr<std::int16_t>(y0 + ey) + x0 + in.right_left - d;
        Cost* __restrict a = &absolute[static_cast<std::size_t>(ey) * ew];
#pragma omp simd
        for (int ex = 0; ex < ew; ++ex) {
          // max − min: the absolute difference without leaving 16 bits (both sides are within ±pre_filter_cap).
          const std::int16_t high = l[ex] > rr[ex] ? l[ex] : rr[ex], low = l[ex] > rr[ex] ? rr[ex] : l[ex];
          a[ex] = static_cast<Cost>(high - low);
        }
      }
      Cost* __restrict v = vertical.data();
#pragma omp simd
      for (int ex = 0; ex < ew; ++ex) v[ex] = 0;
      for (int j = 0; j <= 2 * r; ++j) {
        const Cost* __restrict a = &absolute[static_cast<std::size_t>(j) * ew];
#pragma omp simd
        for (int ex = 0; ex < ew; ++ex) v[ex] = static_cast<Cost>(v[ex] + a[ex]);
      }
      for (int ty = 1; ty < th; ++ty) {
        const Cost* __restrict above = &vertical[static_cast<std::size_t>(ty - 1) * ew];
        const Cost* __restrict enter = &absolute[static_cast<std::size_t>(ty + 2 * r) * ew];
        const Cost* __restrict leave = &absolute[static_cast<std::size_t>(ty - 1) * ew];
        Cost* __restrict out = &vertical[static_cast<std::size_t>(ty) * ew];
#pragma omp simd
        for (int ex = 0; ex < ew; ++ex) out[ex] = static_cast<Cost>(above[ex] + enter[ex] - leave[ex]);
      }
      Cost* plane = &volume[static_cast<std::size_t>(k) * slice];
      for (int ty = 0; ty < th; ++ty) {
        const Cost* __restrict vin = &vertical[static_cast<std::size_t>(ty) * ew];
        Cost* __restrict out = plane + static_cast<std::size_t>(ty) * tw;
#pragma omp simd
        for (int tx = 0; tx < tw; ++tx) out[tx] = vin[tx];
        for (int j = 1; j <= 2 * r; ++j) {
#pragma omp simd
          for (int tx = 0; tx < tw; ++tx) out[tx] = static_cast<Cost>(out[tx] + vin[tx + j]);
        }
      }
    }
    // Per row of the tile, all its pixels at once: the best disparity of each pixel's own band, and the right
    // pixel each disparity lands on keeps its best match for the left–right check (ties: the lower disparity).
    // Then SGBM's uniqueness test and the sub-pixel offset.
    for (int y = y0; y < y1; ++y) {
      // All of the cost's type (not int, not bool), so that the passes below vectorise over as many lanes as it
      // allows: band offsets and disparity indices are below num_disparities ≤ kMaxImageSide < 2^15.
      Cost plo[kTileCols], phi[kTileCols], best[kTileCols], best_cost[kTileCols], unique[kTileCols], limit[kTileCols];
      for (int tx = 0; tx < tw; ++tx) {
        const std::size_t c = coarse_at(y, x0 + tx);
        // A disparity d matches right pixel x − d, which must lie in the image: x − (cols − 1) ≤ d ≤ x.
        plo[tx] = static_cast<Cost>(std::max<int>(band_lo[c], x0 + tx - (cols - 1)) - lo);
        phi[tx] = static_cast<Cost>(std::min<int>(band_hi[c], x0 + tx) - lo);
        best[tx] = -1;
        best_cost[tx] = std::numeric_limits<Cost>::max();
        unique[tx] = plo[tx] <= phi[tx] ? 1 : 0;
      }
      const std::size_t at = static_cast<std::size_t>(y - y0) * tw;
      Cost* __restrict rc = &right_cost[static_cast<std::size_t>(y - y0) * right_row + in.right_left];
      std::int16_t* __restrict rd = &right_disparity[static_cast<std::size_t>(y - y0) * right_row + in.right_left];
      for (int k = 0; k < nd; ++k) {
        const Cost* __restrict cost = &volume[static_cast<std::size_t>(k) * slice + at];
        const int shift = x0 - lo - k;  // right pixel of tile pixel tx: tx + shift
        const auto d = static_cast<std::int16_t>(lo + k);
        const auto kk = static_cast<Cost>(k);
#pragma omp simd
        for (int tx = 0; tx < tw; ++tx) {  // branch-free, so that it vectorises
          const bool in_band = (kk >= plo[tx]) & (kk <= phi[tx]);
          const Cost c = cost[tx];
          const bool better = in_band & (c < best_cost[tx]);
          best_cost[tx] = better ? c : best_cost[tx];
          best[tx] = better ? kk : best[tx];
          const bool right_better = in_band & (c < rc[tx + shift]);
          rc[tx + shift] = right_better ? c : rc[tx + shift];
          rd[tx + shift] = right_better ? d : rd[tx + shift];
        }
      }
      // SGBM's uniqueness: no disparity more than 1 away may cost less than best · 100 / (100 − ratio).
      for (int tx = 0; tx < tw; ++tx) {
        // Capped at the type's maximum, which no block sum reaches (see `narrow`): the test below is unchanged.
        const std::int64_t exact =
            (static_cast<std::int64_t>(best_cost[tx]) * 100 + (99 - in.uniqueness_ratio)) / (100 - in.uniqueness_ratio);
        limit[tx] = static_cast<Cost>(std::min<std::int64_t>(exact, std::numeric_limits<Cost>::max()));
      }
      for (int k = 0; k < nd; ++k) {
        const Cost* __restrict cost = &volume[static_cast<std::size_t>(k) * slice + at];
        const auto kk = static_cast<Cost>(k);
#pragma omp simd
        for (int tx = 0; tx < tw; ++tx) {
          const bool rival = (kk >= plo[tx]) & (kk <= phi[tx]) & ((kk < best[tx] - 1) | (kk > best[tx] + 1));
          unique[tx] = rival & (cost[tx] < limit[tx]) ? 0 : unique[tx];
        }
      }
      const std::size_t row = static_cast<std::size_t>(y - y0) * cols;
      for (int tx = 0; tx < tw; ++tx) {
        if (!unique[tx]) continue;
        const int k = best[tx];
        float offset = 0.0f;
        if (k > plo[tx] && k < phi[tx]) {
          const int before = volume[static_cast<std::size_t>(k - 1) * slice + at + tx];
          const int after = volume[static_cast<std::size_t>(k + 1) * slice + at + tx];
          const int denominator = before + after - 2 * best_cost[tx];
          if (denominator > 0) offset = 0.5f * static_cast<float>(before - after) / static_cast<float>(denominator);
        }
        best_disparity[row + x0 + tx] = static_cast<std::int16_t>(lo + k);
        best_offset[row + x0 + tx] = offset;
      }
    }
  }
  for (int y = y0; y < y1; ++y) {
    std::int16_t* out = fixed.ptr<std::int16_t>(y);
    const std::size_t row = static_cast<std::size_t>(y - y0) * cols;
    for (int x = 0; x < cols; ++x) {
      const int d = best_disparity[row + x];
      if (d < in.d_min) continue;
      if (in.disp12_max_diff >= 0) {
        const int right = right_disparity[static_cast<std::size_t>(y - y0) * right_row + in.right_left + (x - d)];
        if (right >= 0 && std::abs(right - d) > in.disp12_max_diff) continue;
      }
      const float offset = best_offset[row + x] * 16.0f;  // in (−8, 8): rounded half away from zero
      out[x] = static_cast<std::int16_t>(d * 16 + static_cast<int>(offset + (offset < 0 ? -0.5f : 0.5f)));
    }
  }
}

}  // namespace

ImageF RefineDisparity(const ImageU8& left, const ImageU8& right, const ImageF& coarse, int level,
                       const SgbmParameters& full) {
  full.Validate();
  internal::CheckStereoPair(left, right);
  if (level < 1 || level > kMaxStereoLevel) {
    throw InputError("disparity refinement: level: expected 1 .. " + std::to_string(kMaxStereoLevel) + ", got " +
                     std::to_string(level));
  }
  const int rows = static_cast<int>(left.rows()), cols = static_cast<int>(left.cols());
  int level_rows = rows, level_cols = cols;
  for (int l = 0; l < level; ++l) {
    level_rows = (level_rows + 1) / 2;
    level_cols = (level_cols + 1) / 2;
  }
  if (coarse.rows() != level_rows || coarse.cols() != level_cols) {
    throw InputError("disparity refinement: the coarse disparity is " + std::to_string(coarse.cols()) + " x " +
                     std::to_string(coarse.rows()) + ", level " + std::to_string(level) + " of the " +
                     std::to_string(cols) + " x " + std::to_string(rows) + " pair is " + std::to_string(level_cols) +
                     " x " + std::to_string(level_rows));
  }
  MatchInput in;
  in.rows = rows;
  in.cols = cols;
  in.level = level;
  in.scale = 1 << level;
  in.r = full.block_size / 2;
  in.d_min = full.min_disparity;
  in.d_max = full.min_disparity + full.num_disparities - 1;
  in.uniqueness_ratio = std::clamp(full.uniqueness_ratio, 0, 99);
  in.disp12_max_diff = full.disp12_max_diff;
  const Bands bands =
      SearchBands(coarse, static_cast<float>(SgbmAtLevel(full, level).min_disparity), in.scale, in.d_min, in.d_max);
  in.bands = &bands;
  // The pre-filtered images, padded so that every block of every searched disparity reads inside them: r rows
  // above and below, r columns left and right, and for the right image max(d_max, 0) more on the left and
  // max(−d_min, 0) more on the right (a negative disparity looks right of the pixel; edge pixels repeated).
  cv::Mat lf, rf;
  in.right_left = std::max(in.d_max, 0);
  cv::copyMakeBorder(Prefilter(left, full.pre_filter_cap), lf, in.r, in.r, in.r, in.r, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(Prefilter(right, full.pre_filter_cap), rf, in.r, in.r, in.r + in.right_left,
                     in.r + std::max(-in.d_min, 0), cv::BORDER_REPLICATE);
  in.left = &lf;
  in.right = &rf;
  const std::int16_t invalid16 = static_cast<std::int16_t>((in.d_min - 1) * 16);
  cv::Mat fixed(rows, cols, CV_16S, cv::Scalar(invalid16));  // disparity × 16, as SGBM's
  // A block sum is at most 2 · pre_filter_cap · block_size².
  const bool narrow =
      2.0 * full.pre_filter_cap * full.block_size * full.block_size < std::numeric_limits<std::int16_t>::max();
  const int strips = (rows + kTileRows - 1) / kTileRows;
#pragma omp parallel for schedule(dynamic, 1)
  for (int strip = 0; strip < strips; ++strip) {
    const int y0 = strip * kTileRows, y1 = std::min(rows, y0 + kTileRows);
    if (narrow) {
      MatchStrip<std::int16_t>(in, y0, y1, fixed);
    } else {
      MatchStrip<std::int32_t>(in, y0, y1, fixed);
    }
  }
  if (full.speckle_window_size > 0) {
    cv::filterSpeckles(fixed, invalid16, full.speckle_window_size, 16 * full.speckle_range);
  }
  return internal::DisparityFromFixedPoint(fixed, in.d_min);
}

}  // namespace bestpick::perception
