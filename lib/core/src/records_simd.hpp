// Four records of NeighbourLists loaded into AVX registers and transposed there: lane k of x, y,
// z and value from records[index[k]]. Private to findpath::core: the controller's rows and the
// lists' build share it.
#pragma once

#if defined(__AVX__)
#include <immintrin.h>

#include "findpath/core/spatial.hpp"

namespace findpath::simd {

inline void loadRecords(const NeighbourLists::Record* rec, const int* index, __m256d& x, __m256d& y,
                        __m256d& z, __m256d& value) {
  const __m256d r0 = _mm256_load_pd(&rec[index[0]].x), r1 = _mm256_load_pd(&rec[index[1]].x);
  const __m256d r2 = _mm256_load_pd(&rec[index[2]].x), r3 = _mm256_load_pd(&rec[index[3]].x);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);  // x z, y v
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  x = _mm256_permute2f128_pd(t0, t2, 0x20), z = _mm256_permute2f128_pd(t0, t2, 0x31);
  y = _mm256_permute2f128_pd(t1, t3, 0x20), value = _mm256_permute2f128_pd(t1, t3, 0x31);
}

}  // namespace findpath::simd
#endif
