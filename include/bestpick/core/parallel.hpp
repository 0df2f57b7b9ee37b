#pragma once
/// \file
/// The number of threads bestpick's parallel loops use (OpenMP). Results never depend on it.

namespace bestpick {

/// The most threads SetNumThreads() accepts.
inline constexpr int kMaxThreads = 1024;

/// Sets the threads of later parallel loops; n <= 0 restores the default (OMP_NUM_THREADS or the core count).
/// \throws InputError for n > kMaxThreads
void SetNumThreads(int n);
/// The threads a parallel loop would use now.
int GetNumThreads();

}  // namespace bestpick
