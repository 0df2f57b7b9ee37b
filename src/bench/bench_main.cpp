// bestpick-bench: the speed of the kernels, each beside its baseline in the same run (machines are shared and
// noisy: compare the ratios, not single times). Later issues add their kernels here.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bestpick/core/error.hpp"
#include "bestpick/mesh/mass_properties.hpp"
#include "bestpick/mesh/mesh_io.hpp"
#include "bestpick/mesh/topology.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Median wall time of `repeats` runs [s].
double MedianSeconds(const std::function<void()>& run, int repeats) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = Clock::now();
    run();
    times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  return times[times.size() / 2];
}

struct Options {
  std::string data_dir = "data";
  std::string shared_dir = "../shared/data";
  std::string filter;
};

void PrintRow(const std::string& name, double seconds, const std::string& note) {
  std::printf("%-44s %12.3f ms  %s\n", name.c_str(), seconds * 1e3, note.c_str());
}

void BenchMesh(const Options& options) {
  const std::string path = options.shared_dir + "/parts/hexnut_tn06_mm.obj";
  bestpick::mesh::TriangleMesh mesh;
  const double load = MedianSeconds([&] { mesh = bestpick::mesh::LoadMesh(path, "mm"); }, 5);
  PrintRow("mesh: load + weld (hex nut, 4400 triangles)", load, "");
  const double topology = MedianSeconds([&] { bestpick::mesh::AnalyzeTopology(mesh); }, 20);
  PrintRow("mesh: topology check", topology, "");
  const double mass = MedianSeconds([&] { bestpick::mesh::ComputeMassProperties(mesh); }, 20);
  PrintRow("mesh: mass properties", mass, "");
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--data" && i + 1 < argc) {
      options.data_dir = argv[++i];
    } else if (arg == "--shared" && i + 1 < argc) {
      options.shared_dir = argv[++i];
    } else if (arg == "--filter" && i + 1 < argc) {
      options.filter = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bestpick-bench [--data DIR] [--shared DIR] [--filter NAME]\n");
      return 2;
    }
  }
  try {
    std::printf("%-44s %15s  %s\n", "benchmark", "median", "note");
    if (options.filter.empty() || options.filter == "mesh") BenchMesh(options);
  } catch (const bestpick::InputError& e) {
    std::fprintf(stderr, "bestpick-bench: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bestpick-bench: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
