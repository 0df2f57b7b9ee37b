// bestpick-bench: the speed of the kernels, each beside its baseline in the same run (the machines are shared and
// noisy: compare the ratios, not single times).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "bench.hpp"
#include "bestpick/core/error.hpp"

namespace bestpick::bench {

std::vector<Benchmark>& Registry() {
  static std::vector<Benchmark> registry;
  return registry;
}

std::vector<std::pair<std::string, ChildFunction>>& ChildRegistry() {
  static std::vector<std::pair<std::string, ChildFunction>> registry;
  return registry;
}

double MedianSeconds(const std::function<void()>& run, int repeats) {
  return AlternatingMedianSeconds({run}, repeats)[0];
}

std::vector<double> AlternatingMedianSeconds(const std::vector<std::function<void()>>& runs, int repeats) {
  std::vector<std::vector<double>> times(runs.size());
  for (int i = 0; i < std::max(repeats, 1); ++i) {
    for (size_t r = 0; r < runs.size(); ++r) {
      const auto start = std::chrono::steady_clock::now();
      runs[r]();
      times[r].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  }
  std::vector<double> medians;
  for (std::vector<double>& t : times) {
    std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
    medians.push_back(t[t.size() / 2]);
  }
  return medians;
}

void PrintRow(const std::string& what, double seconds, const std::string& note) {
  std::printf("%-58s %12.4f ms  %s\n", what.c_str(), seconds * 1e3, note.c_str());
  std::fflush(stdout);
}

std::string Format(const char* format, double a, double b, double c) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

void PrintLine(const std::string& text) {
  std::printf("%s\n", text.c_str());
  std::fflush(stdout);
}

}  // namespace bestpick::bench

int main(int argc, char** argv) {
  using namespace bestpick::bench;
  BenchOptions options;
  std::string filter;
  if (argc >= 3 && std::string(argv[1]) == "--child") {
    for (const auto& [name, run] : ChildRegistry())
      if (name == argv[2]) {
        try {
          return run(std::vector<std::string>(argv + 3, argv + argc));
        } catch (const std::exception& e) {
          std::fprintf(stderr, "bestpick-bench: child %s failed: %s\n", argv[2], e.what());
          return 1;
        }
      }
    return 2;
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--data" && i + 1 < argc) {
      options.data_dir = argv[++i];
    } else if ((arg == "--test-data" || arg == "--shared") && i + 1 < argc) {  // --shared: its older name
      options.test_data_dir = argv[++i];
    } else if (arg == "--filter" && i + 1 < argc) {
      filter = argv[++i];
    } else if (arg == "--quick") {
      options.quick = true;
    } else if (arg == "--list") {
      for (const auto& b : Registry()) std::printf("%s\n", b.name.c_str());
      return 0;
    } else {
      std::fprintf(stderr,
                   "bestpick-bench: error: unknown argument '%s' (usage: bestpick-bench [--data DIR] "
                   "[--test-data DIR] [--filter NAME] [--quick] [--list])\n",
                   arg.c_str());
      return 2;
    }
  }
  try {
    std::printf("%-58s %15s  %s\n", "benchmark", "median", "note");
    int ran = 0;
    for (const auto& b : Registry()) {
      if (!filter.empty() && b.name.find(filter) == std::string::npos) continue;
      PrintLine("== " + b.name);
      b.run(options);
      ++ran;
    }
    if (ran == 0) {
      std::fprintf(stderr, "bestpick-bench: error: no benchmark matches '%s' (see --list)\n", filter.c_str());
      return 2;
    }
  } catch (const bestpick::InputError& e) {
    std::fprintf(stderr, "bestpick-bench: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bestpick-bench: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
