#pragma once
/// \file
/// Burial (the paper's future work): how much of a part instance's silhouette something nearer the
/// camera covers. A clear pick on a part pinned under others still fails, and the pile model cannot tell: everything
/// behind the surface counts as occupied, the candidate's own instance included.
///
/// The part is ray-cast at its pose through every pixel of the pile model's grid (camera `surface().camera()`), the
/// pixels of the instance's projected bounding box only (RenderPart(), part_render.hpp). The pixels whose centre
/// ray meets it are its silhouette; z_part is the nearest of the part's depths at the pixel's centre and its four
/// corners (a grid pixel's measurement is the median over a block of sensor pixels, so at a step of the part itself,
/// such as its edge seen past a side wall or a pocket beside its rim, the part's own nearer face in the pixel must
/// not count as covering it). A silhouette pixel is
///   - unmeasured when the grid had no measurement there (`measured_depth() == 0`, a hole the fill made up): the
///     fill's made-up depth says nothing about what lies in front, so these pixels are left out of the share and
///     counted apart (Burial::unmeasured());
///   - covered when measured_depth < z_part − tolerance: the sensor saw something in front of the part;
///   - otherwise seen (the measurement is the part itself, within the tolerance, or lies behind it: a pose error).

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bestpick/pile/part_render.hpp"
#include "bestpick/pile/pile_model.hpp"

namespace bestpick::pile {

/// Options of MeasureBurial().
struct BurialOptions {
  /// How much nearer the camera than the part's ray-cast surface [m] a measurement must lie to cover it: above the
  /// sensor's depth noise, the candidate pose's error and the block median's smear over a grid cell on a slanted
  /// face, below a part's thickness (a part lying on the candidate is a few millimetres nearer at least). Finite,
  /// >= 0.
  double tolerance = 0.005;

  /// \throws InputError naming the field for a tolerance that is negative or not finite
  void Validate(const std::string& what = "burial options") const;
};

/// How the silhouette of one part instance on the pile model's grid splits (counts of grid pixels).
struct Burial {
  int silhouette = 0;  ///< pixels whose ray meets the part at its pose
  int measured = 0;    ///< of those, the pixels with a measurement (measured_depth > 0)
  int covered = 0;     ///< of those, the pixels measured nearer than the part by more than the tolerance

  /// covered / measured: the share of the measured silhouette that something nearer the camera covers, in [0, 1];
  /// NaN when no pixel of the silhouette is measured (nothing to judge by, e.g. outside the view).
  double burial() const;
  /// (silhouette − measured) / silhouette: the share of the silhouette the burial cannot judge, in [0, 1]; NaN for
  /// an empty silhouette.
  double unmeasured() const;
};

/// The burial of a part cast by RenderPart() on the grid of `measured_depth` (the pile model's measured_depth(),
/// camera `surface().camera()`). \throws InputError for bad options or a render of another grid's size
Burial MeasureBurial(const PartRender& render, const ImageF& measured_depth, const BurialOptions& options = {});

/// The burial of `part` at `camera_from_part` (any pose: an instance's, a ground-truth one), against the pile
/// model's measured depth: RenderPart() on the model's grid, then the comparison. The counts are the same for any
/// number of threads.
/// \throws InputError for bad options or a non-finite pose; Error for a model without a surface (FromParts())
Burial MeasureBurial(const PileModel& pile, const mesh::PartModel& part, const Eigen::Isometry3d& camera_from_part,
                     const BurialOptions& options = {});

/// MeasureBurial() of the model's part at every instance, in the order of camera_from_parts() (none without one).
std::vector<Burial> MeasureBurials(const PileModel& pile, const BurialOptions& options = {});

}  // namespace bestpick::pile
