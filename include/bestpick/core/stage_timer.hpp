#pragma once
/// \file
/// Wall times of the stages of a computation, in order (the pile model's, one cycle's), and the timer that
/// records them.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace bestpick {

/// (stage, seconds), in the order the stages ran.
using StageTimes = std::vector<std::pair<std::string, double>>;

/// Appends to `times` the time since construction or since the last Lap(), under the stage's name.
class StageTimer {
 public:
  explicit StageTimer(StageTimes& times) : times_(times), start_(std::chrono::steady_clock::now()) {}

  void Lap(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    times_.emplace_back(stage, std::chrono::duration<double>(now - start_).count());
    start_ = now;
  }

 private:
  StageTimes& times_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace bestpick
