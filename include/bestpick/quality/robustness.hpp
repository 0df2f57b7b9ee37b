#pragma once
/// \file
/// Robustness r over the 3×3×3 stencil of the sampling grid, and the overall quality Q = q̂^γ·r̂ (see
/// docs/concepts.md, "The offline stage: the grasp set").

#include <cstdint>
#include <vector>

#include "bestpick/grasp/sampling_grid.hpp"

namespace bestpick::quality {

/// Per-sample results of the grid's sweep, indexed by SamplingGrid::Linear().
struct SampleQualities {
  std::vector<std::uint8_t> feasible;  ///< 1 when the open gripper clears the part
  std::vector<double> q;               ///< epsilon quality, −1 when infeasible or not force-closed
};

/// Robustness of the robust samples.
struct RobustSamples {
  std::vector<std::int64_t> samples;  ///< linear indices of the robust samples, ascending
  std::vector<double> r;              ///< their robustness 1 / max(s, s_min)
  double s_min = 0;                   ///< the floor used
  std::int64_t stable = 0;            ///< feasible samples with q > 0
};

/// The sample standard deviation (N − 1) of values.
double SampleStandardDeviation(const double* values, int n);

/// The median of values (the mean of the two middle ones for an even count). \throws Error for no values
double Median(std::vector<double> values);

/// s_min = factor × the median q of the stable samples (0 when there are none).
double RobustnessFloor(const SampleQualities& qualities, double factor);

/// A feasible, stable sample is robust iff all 26 stencil neighbours exist (no wrap in m or j), are feasible and
/// stable; its r = 1 / max(s, s_min), s the sample standard deviation of q over the 27.
/// \param s_min_factor s_min = s_min_factor × median q of the stable samples (bestpick's default 1e-3), > 0
RobustSamples ComputeRobustness(const grasp::SamplingGrid& grid, const SampleQualities& qualities,
                                double s_min_factor = 1e-3);

/// Q = (q / q_max)^γ · (r / r_max); −1 when q <= 0.
double OverallQuality(double q, double r, double q_max, double r_max, double gamma);

}  // namespace bestpick::quality
