#pragma once
// bestpick-bench's small framework: each src/bench/bench_<module>.cpp registers its benchmarks with
// BESTPICK_BENCHMARK; main runs them in registration order (or those the filter names) and prints one table.

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace bestpick::bench {

struct BenchOptions {
  std::string data_dir = "data";             ///< the project's data/ (the bench runs from the repository's root)
  std::string test_data_dir = "tests/data";  ///< the third-party meshes of the tests (tests/data/PROVENANCE.md)
  bool quick = false;                        ///< fewer repetitions (for a smoke run)
};

using BenchFunction = std::function<void(const BenchOptions&)>;

struct Benchmark {
  std::string name;
  BenchFunction run;
};

std::vector<Benchmark>& Registry();

struct Registration {
  Registration(const std::string& name, BenchFunction run) { Registry().push_back({name, std::move(run)}); }
};

/// A benchmark's child process: `bestpick-bench --child NAME ARGS...` runs the function registered under NAME with
/// ARGS and exits with what it returns (for measurements that need a process of their own, e.g. peak memory).
using ChildFunction = std::function<int(const std::vector<std::string>& args)>;
std::vector<std::pair<std::string, ChildFunction>>& ChildRegistry();
struct ChildRegistration {
  ChildRegistration(const std::string& name, ChildFunction run) { ChildRegistry().emplace_back(name, std::move(run)); }
};

/// Median wall time [s] of `repeats` runs of `run`.
double MedianSeconds(const std::function<void()>& run, int repeats);
/// The median wall time [s] of each of `runs`, timed in turn within every one of `repeats` rounds (run 0, run 1,
/// …, run 0, run 1, …): a baseline and what is measured against it see the same load on a shared machine, so
/// their ratio holds where times taken one after the other drift apart.
std::vector<double> AlternatingMedianSeconds(const std::vector<std::function<void()>>& runs, int repeats);

/// One row of the table: what, its median time, and a note (a ratio to the baseline, a rate, a count).
void PrintRow(const std::string& what, double seconds, const std::string& note = "");
/// A free-form line (a sub-table header, a figure that is not a time).
void PrintLine(const std::string& text);
/// printf-style text of up to three numbers, for the notes of PrintRow.
std::string Format(const char* format, double a, double b = 0, double c = 0);

}  // namespace bestpick::bench

#define BESTPICK_BENCH_CONCAT_(a, b) a##b
#define BESTPICK_BENCH_CONCAT(a, b) BESTPICK_BENCH_CONCAT_(a, b)
/// Registers `function` (void(const BenchOptions&)) under `name` (the --filter key).
#define BESTPICK_BENCHMARK(name, function) \
  static ::bestpick::bench::Registration BESTPICK_BENCH_CONCAT(bestpick_bench_, __LINE__)(name, function)
