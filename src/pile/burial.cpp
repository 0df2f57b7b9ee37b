#include "bestpick/pile/burial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bestpick/core/error.hpp"

namespace bestpick::pile {

void BurialOptions::Validate(const std::string& what) const {
  if (!(std::isfinite(tolerance) && tolerance >= 0)) {
    throw InputError(what + ".tolerance: expected metres >= 0, got " + std::to_string(tolerance));
  }
}

double Burial::burial() const {
  return measured > 0 ? static_cast<double>(covered) / measured : std::numeric_limits<double>::quiet_NaN();
}

double Burial::unmeasured() const {
  return silhouette > 0 ? static_cast<double>(silhouette - measured) / silhouette
                        : std::numeric_limits<double>::quiet_NaN();
}

Burial MeasureBurial(const PartRender& render, const ImageF& measured_depth, const BurialOptions& options) {
  options.Validate();
  if (measured_depth.cols() != render.camera.width || measured_depth.rows() != render.camera.height) {
    throw InputError("burial: the measured depth is " + std::to_string(measured_depth.cols()) + " x " +
                     std::to_string(measured_depth.rows()) + ", the render's grid " +
                     std::to_string(render.camera.width) + " x " + std::to_string(render.camera.height) +
                     ": expected the same size");
  }
  const double tolerance = options.tolerance;
  int silhouette = 0, measured = 0, covered = 0;
  for (int j = 0; j < render.rows; ++j) {
    for (int i = 0; i < render.cols; ++i) {
      const double z_centre = render.centre_at(i, j);
      if (!std::isfinite(z_centre)) continue;  // the silhouette: the cells whose centre ray meets the part
      ++silhouette;
      const double z_measured = measured_depth(render.v0 + j, render.u0 + i);
      if (!(z_measured > 0)) continue;
      ++measured;
      // The nearest of the part's depths at the cell's centre and corners (see the file's comment).
      const double z_part = std::min({z_centre, render.corner_at(i, j), render.corner_at(i + 1, j),
                                      render.corner_at(i, j + 1), render.corner_at(i + 1, j + 1)});
      if (z_measured < z_part - tolerance) ++covered;
    }
  }
  return Burial{silhouette, measured, covered};
}

Burial MeasureBurial(const PileModel& pile, const mesh::PartModel& part, const Eigen::Isometry3d& camera_from_part,
                     const BurialOptions& options) {
  options.Validate();
  if (!camera_from_part.matrix().allFinite()) throw InputError("burial: camera_from_part: expected a finite pose");
  if (!pile.has_surface()) throw Error("burial: a model of known parts has no measured depth to judge burial by");
  return MeasureBurial(RenderPart(part, camera_from_part, pile.surface().camera()), pile.measured_depth(), options);
}

std::vector<Burial> MeasureBurials(const PileModel& pile, const BurialOptions& options) {
  std::vector<Burial> out;
  if (pile.part() == nullptr) return out;  // no instance
  out.reserve(pile.camera_from_parts().size());
  for (const Eigen::Isometry3d& camera_from_part : pile.camera_from_parts())
    out.push_back(MeasureBurial(pile, *pile.part(), camera_from_part, options));
  return out;
}

}  // namespace bestpick::pile
