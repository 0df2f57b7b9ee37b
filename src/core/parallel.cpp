#include "bestpick/core/parallel.hpp"

#include <omp.h>

namespace bestpick {

namespace {
// Read once, before any change, so that n <= 0 can go back to it.
const int kDefaultThreads = omp_get_max_threads();
}  // namespace

void SetNumThreads(int n) { omp_set_num_threads(n > 0 ? n : kDefaultThreads); }

int GetNumThreads() { return omp_get_max_threads(); }

}  // namespace bestpick
