// The few SIMD tools of sdeu's hot loops (block ILU solves, the operator's
// block product, the grid deformation's blend): GCC vector extensions, so the
// code is portable C++ that the compiler maps to AVX2 where the CPU has it.
//
// SDEU_MULTIVERSION compiles a function twice, for x86-64-v3 (AVX2, FMA) and
// the baseline, and the loader picks what the CPU runs (GCC function
// multiversioning): vector code where AVX2 exists, still correct where not.
// The kernels a multiversioned function calls are SDEU_INLINE, so they are
// inlined into each clone and get its instruction set.
#pragma once

#include <cstdint>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SDEU_MULTIVERSION __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SDEU_MULTIVERSION
#endif
#define SDEU_INLINE inline __attribute__((always_inline))

namespace sdeu::simd {

typedef double v4d __attribute__((vector_size(32)));
typedef float v4f __attribute__((vector_size(16)));
typedef float v8f __attribute__((vector_size(32)));
typedef int v8i __attribute__((vector_size(32)));

// unaligned loads and stores (memcpy: no aliasing or alignment assumption)
SDEU_INLINE v4d load4(const double *p) {
  v4d v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
SDEU_INLINE void store4(double *p, v4d v) { std::memcpy(p, &v, sizeof v); }
SDEU_INLINE v8f load8(const float *p) {
  v8f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
SDEU_INLINE void store8(float *p, v8f v) { std::memcpy(p, &v, sizeof v); }
SDEU_INLINE double sum(v4d v) { return (v[0] + v[1]) + (v[2] + v[3]); }

// Software prefetch of every 64-byte line that holds a byte of [lo, hi), for
// data read once per pass (locality 0, prefetchnta: the streamed matrix
// blocks should not evict the reused vectors; bench_core_blocks: no slower
// than locality 3, the bfloat16 solve ~10 % faster). The addresses are
// computed as integers, so no pointer leaves its array; a prefetch never
// faults, not even on the line's start before `lo`.
SDEU_INLINE void prefetch_lines(const void *lo, const void *hi) {
  const std::uintptr_t e = reinterpret_cast<std::uintptr_t>(hi);
  for (std::uintptr_t a = reinterpret_cast<std::uintptr_t>(lo) & ~std::uintptr_t(63); a < e; a += 64)
    __builtin_prefetch(reinterpret_cast<const void *>(a), 0, 0);
}

} // namespace sdeu::simd
