#include "bestpick/quality/robustness.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bestpick/core/error.hpp"

namespace bestpick::quality {

double SampleStandardDeviation(const double* values, int n) {
  BESTPICK_DEMAND(n >= 2, "a standard deviation needs two values");
  double mean = 0;
  for (int i = 0; i < n; ++i) mean += values[i];
  mean /= n;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += (values[i] - mean) * (values[i] - mean);
  return std::sqrt(sum / (n - 1));
}

double Median(std::vector<double> values) {
  BESTPICK_DEMAND(!values.empty(), "the median of no values");
  const size_t half = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + half, values.end());
  const double upper = values[half];
  if (values.size() % 2) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + half));
}

double RobustnessFloor(const SampleQualities& qualities, double factor) {
  std::vector<double> stable;
  for (size_t i = 0; i < qualities.q.size(); ++i)
    if (qualities.feasible[i] && qualities.q[i] > 0) stable.push_back(qualities.q[i]);
  return stable.empty() ? 0 : factor * Median(std::move(stable));
}

RobustSamples ComputeRobustness(const grasp::SamplingGrid& grid, const SampleQualities& qualities,
                                double s_min_factor) {
  BESTPICK_CHECK_ARG(std::isfinite(s_min_factor) && s_min_factor > 0,
                     "s_min factor must be finite and > 0, got " + std::to_string(s_min_factor));
  BESTPICK_DEMAND(static_cast<std::int64_t>(qualities.q.size()) == grid.num_samples() &&
                      qualities.feasible.size() == qualities.q.size(),
                  "one quality per grid sample");
  RobustSamples out;
  out.s_min = RobustnessFloor(qualities, s_min_factor);
  auto stable = [&](std::int64_t s) { return qualities.feasible[s] && qualities.q[s] > 0; };
  double stencil[27];
  for (std::int64_t s = 0; s < grid.num_samples(); ++s) {
    if (!stable(s)) continue;
    ++out.stable;
    const grasp::GridIndex index = grid.Index(s);
    int n = 0;
    bool robust = true;
    for (int dm = -1; dm <= 1 && robust; ++dm)
      for (int dk = -1; dk <= 1 && robust; ++dk)
        for (int dj = -1; dj <= 1 && robust; ++dj) {
          const auto neighbour = grid.Neighbour(index, dm, dk, dj);
          if (!neighbour) {
            robust = false;
            break;
          }
          const std::int64_t t = grid.Linear(*neighbour);
          if (!stable(t)) {
            robust = false;
            break;
          }
          stencil[n++] = qualities.q[t];
        }
    if (!robust) continue;
    // Sorted first, so that the sum does not depend on the stencil's order: twins visit the same 27 values in
    // another order and must get exactly the same r.
    std::sort(stencil, stencil + 27);
    out.samples.push_back(s);
    out.r.push_back(1.0 / std::max(SampleStandardDeviation(stencil, 27), out.s_min));
  }
  return out;
}

double OverallQuality(double q, double r, double q_max, double r_max, double gamma) {
  if (!(q > 0)) return -1;
  return std::pow(q / q_max, gamma) * (r / r_max);
}

}  // namespace bestpick::quality
