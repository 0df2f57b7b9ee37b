#pragma once
/// \file
/// The number of threads bestpick's parallel loops use (OpenMP). Results never depend on it.

namespace bestpick {

/// Sets the threads of later parallel loops; n <= 0 restores the default (OMP_NUM_THREADS or the core count).
void SetNumThreads(int n);
/// The threads a parallel loop would use now.
int GetNumThreads();

}  // namespace bestpick
