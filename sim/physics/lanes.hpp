// Lane types: the arithmetic the force laws (laws.hpp) are written in, so that each law is
// written once and the scalar reference, the portable kernels and the AVX-512 kernels run
// the same operations in the same order, keeping only their loop shapes apart.
//
// A lane is a double or a float (one pair at a time), or an AVX-512 register of eight
// doubles (__m512d) or sixteen floats (__m512).  GCC and Clang define +, -, * on the
// register types element-wise (_mm512_mul_pd is that operator in their headers), so a law's
// expression is the same text for every lane; what differs is here:
//   splat<V>(x)           x in every lane (a float lane takes float(x))
//   fmadd(a, b, c)        a b + c       fnmadd(a, b, c)   c - a b
//                         (one rounding on AVX-512; for scalars, what the compiler makes of it)
//   vmin, vmax            as minpd / maxpd: the second operand where either is NaN
//   inverse_root(r2, ir, ir2)   1/r and 1/r^2 from r^2: a division and a square root for
//                         scalars; vrsqrt14 refined by Newton steps for registers (two for
//                         double, ~1e-16; one for float, ~23 bits)
//   min_image(d, len, ilen)     d - len round(d / len), ilen = 1/len: the minimum image on
//                         periodic sides of length len [m]
#pragma once

#include <cmath>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace magbeads::sim::lanes {

template <class V>
inline V splat(double x);
template <>
inline double splat<double>(double x) { return x; }
template <>
inline float splat<float>(double x) { return static_cast<float>(x); }

inline double fmadd(double a, double b, double c) { return a * b + c; }
inline double fnmadd(double a, double b, double c) { return c - a * b; }
inline float fmadd(float a, float b, float c) { return a * b + c; }
inline float fnmadd(float a, float b, float c) { return c - a * b; }
inline double vmin(double a, double b) { return a < b ? a : b; }
inline double vmax(double a, double b) { return a > b ? a : b; }
inline float vmin(float a, float b) { return a < b ? a : b; }
inline float vmax(float a, float b) { return a > b ? a : b; }

inline void inverse_root(double r2, double& ir, double& ir2) {
  ir2 = 1.0 / r2;
  ir = std::sqrt(ir2);
}
inline void inverse_root(float r2, float& ir, float& ir2) {
  ir2 = 1.0f / r2;
  ir = std::sqrt(ir2);
}

inline double min_image(double d, double len, double ilen) { return d - len * std::nearbyint(d * ilen); }

#if defined(__AVX512F__)
template <>
inline __m512d splat<__m512d>(double x) { return _mm512_set1_pd(x); }
template <>
inline __m512 splat<__m512>(double x) { return _mm512_set1_ps(static_cast<float>(x)); }

inline __m512d fmadd(__m512d a, __m512d b, __m512d c) { return _mm512_fmadd_pd(a, b, c); }
inline __m512d fnmadd(__m512d a, __m512d b, __m512d c) { return _mm512_fnmadd_pd(a, b, c); }
inline __m512 fmadd(__m512 a, __m512 b, __m512 c) { return _mm512_fmadd_ps(a, b, c); }
inline __m512 fnmadd(__m512 a, __m512 b, __m512 c) { return _mm512_fnmadd_ps(a, b, c); }
inline __m512d vmin(__m512d a, __m512d b) { return _mm512_min_pd(a, b); }
inline __m512d vmax(__m512d a, __m512d b) { return _mm512_max_pd(a, b); }
inline __m512 vmin(__m512 a, __m512 b) { return _mm512_min_ps(a, b); }
inline __m512 vmax(__m512 a, __m512 b) { return _mm512_max_ps(a, b); }

inline void inverse_root(__m512d r2, __m512d& ir, __m512d& ir2) {
  const __m512d hr2 = _mm512_mul_pd(_mm512_set1_pd(0.5), r2), th = _mm512_set1_pd(1.5);
  ir = _mm512_rsqrt14_pd(r2);
  ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), th));
  ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), th));
  ir2 = _mm512_mul_pd(ir, ir);
}
inline void inverse_root(__m512 r2, __m512& ir, __m512& ir2) {
  ir = _mm512_rsqrt14_ps(r2);
  ir = _mm512_mul_ps(ir, _mm512_fnmadd_ps(_mm512_mul_ps(_mm512_set1_ps(0.5f), r2), _mm512_mul_ps(ir, ir),
                                          _mm512_set1_ps(1.5f)));
  ir2 = _mm512_mul_ps(ir, ir);
}

inline __m512d min_image(__m512d d, __m512d len, __m512d ilen) {
  constexpr int rn = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
  return _mm512_fnmadd_pd(len, _mm512_roundscale_pd(_mm512_mul_pd(d, ilen), rn), d);
}
#endif

}  // namespace magbeads::sim::lanes
