#pragma once
// Vector variants of log and atan2 from glibc's libmvec, so the methods'
// SIMD loops over triangles and polygons vectorise (GCC calls _ZGV*_log and
// _ZGV*_atan2 per group of lanes). Include before any use of the functions.
// Clang (the fuzz build) rejects these declarations and takes the scalar calls.
#if !defined(__clang__)
#pragma omp declare simd notinbranch
extern "C" double log(double) noexcept;
#pragma omp declare simd notinbranch
extern "C" double atan2(double, double) noexcept;
#endif
