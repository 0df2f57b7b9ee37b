#include "bestpick/core/parallel.hpp"

#include <string>

#include <omp.h>

#include "bestpick/core/error.hpp"

namespace bestpick {

namespace {
// Read once, before any change, so that n <= 0 can go back to it.
const int kDefaultThreads = omp_get_max_threads();
}  // namespace

void SetNumThreads(int n) {
  // Each OpenMP thread reserves its stack at once: 100 000 of them exhaust the address space and crash the process.
  if (n > kMaxThreads)
    throw InputError("threads: expected at most " + std::to_string(kMaxThreads) + ", got " + std::to_string(n));
  omp_set_num_threads(n > 0 ? n : kDefaultThreads);
}

int GetNumThreads() { return omp_get_max_threads(); }

}  // namespace bestpick
