#pragma once
/// \file
/// The down-sampling of a map to the pile model's grid (docs/sensors.md, "The pile model", step 2): a grid cell is
/// the median of the valid pixels of a factor × factor block. The factor follows from the cell size wanted on the
/// bin, the focal length and the map's typical depth, so that a 3 MP sensor map and a 640 × 480 pair give grids of
/// about the same cell size.

#include <cstdint>

#include "bestpick/perception/camera.hpp"
#include "bestpick/perception/image.hpp"

namespace bestpick::perception {

/// The cell size [m] on the bin that the automatic factor aims at: 640 × 480 at fx = 811 px over a bin 1 m away
/// gives 4 (a 160 × 120 grid), the step the pile model has always used there.
inline constexpr double kDefaultCellSize = 0.005;

/// The grid step whose cell covers about `cell_size` at `typical_depth`: max(1, round(cell_size · fx / depth)),
/// capped so that the grid keeps at least 2 × 2 cells of the `width` × `height` map.
/// \throws InputError for a non-positive or non-finite argument
int DownsampleForCell(double fx, double typical_depth, double cell_size, int width, int height);

/// The median depth of the valid pixels (> 0 and finite) on a lattice of at most ~16 k pixels spread over the map
/// (a cheap, deterministic estimate of the distance to the bin), or 0 when none is valid.
double TypicalDepth(const ImageF& depth_m);
double TypicalDepth(const ImageU16& counts, double metres_per_count);
/// The same for any map: the median of the pixels that `invalid` does not mark, on that lattice (0 when none).
double TypicalValue(const ImageF& map, const Mask& invalid);

/// Down-sampling of a map by `factor`: each factor × factor block becomes the median of its valid pixels, or
/// invalid when fewer than half are valid (the upper median of an even count).
/// \throws InputError for factor < 1, a mask of another size or a grid under 2 × 2
void DownsampleMap(const ImageF& map, const Mask& invalid, int factor, ImageF& out, Mask& out_invalid);

/// The same straight from a depth map, in one pass: each block becomes the median of its valid depths (> 0, finite;
/// the lower median of an even count, which is the upper median of inverse depth, so that this equals DownsampleMap
/// of the inverse-depth map) or 0 when fewer than half are valid. The counts form reads a sensor's 16-bit map
/// without converting its millions of pixels first.
/// \throws InputError for factor < 1 or a grid under 2 × 2
ImageF DownsampleDepth(const ImageF& depth_m, int factor);
ImageF DownsampleDepth(const ImageU16& counts, double metres_per_count, int factor);

/// The camera of the grid: grid point (v, u) sits at the centre of its block.
PinholeCamera DownsampledCamera(const PinholeCamera& camera, int factor);

}  // namespace bestpick::perception
