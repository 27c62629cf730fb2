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
//   pairs_within(dx, dy, dz, live, reach2)   (registers) r^2, the lanes in range, 1/r, 1/r^2
#pragma once

#include <cmath>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace magbeads::sim::lanes {

template <class V>
inline V splat(double x);
template <>
inline double splat<double>(double x) {
  return x;
}
template <>
inline float splat<float>(double x) {
  return static_cast<float>(x);
}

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
inline __m512d splat<__m512d>(double x) {
  return _mm512_set1_pd(x);
}
template <>
inline __m512 splat<__m512>(double x) {
  return _mm512_set1_ps(static_cast<float>(x));
}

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
  ir = _mm512_mul_ps(
      ir, _mm512_fnmadd_ps(_mm512_mul_ps(_mm512_set1_ps(0.5f), r2), _mm512_mul_ps(ir, ir), _mm512_set1_ps(1.5f)));
  ir2 = _mm512_mul_ps(ir, ir);
}

/// Whether a < b in any lane of mask m.
inline bool any_below(__mmask8 m, __m512d a, __m512d b) { return _mm512_mask_cmp_pd_mask(m, a, b, _CMP_LT_OQ) != 0; }
inline bool any_below(__mmask16 m, __m512 a, __m512 b) { return _mm512_mask_cmp_ps_mask(m, a, b, _CMP_LT_OQ) != 0; }

/// c - a b in the lanes of mask m, c elsewhere: a force subtracted from a bead's sums.
inline __m512d fnmadd_in(__mmask8 m, __m512d a, __m512d b, __m512d c) { return _mm512_mask3_fnmadd_pd(a, b, c, m); }
inline __m512 fnmadd_in(__mmask16 m, __m512 a, __m512 b, __m512 c) { return _mm512_mask3_fnmadd_ps(a, b, c, m); }

inline __m512d min_image(__m512d d, __m512d len, __m512d ilen) {
  constexpr int rn = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
  return _mm512_fnmadd_pd(len, _mm512_roundscale_pd(_mm512_mul_pd(d, ilen), rn), d);
}

/// A register of pairs at separations (dx, dy, dz) [m]: r^2, the lanes of `live` with
/// 0 < r^2 < reach2 (`in`: r^2 = 0 is a bead with itself, or padding), and 1/r, 1/r^2 with r^2
/// taken as 1 outside `in` so that they stay finite there.
struct PairsD {
  __m512d r2, ir, ir2;
  __mmask8 in;
};
inline PairsD pairs_within(__m512d dx, __m512d dy, __m512d dz, __mmask8 live, __m512d reach2) {
  PairsD p;
  p.r2 = _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dz, dz)));
  p.in = _mm512_mask_cmp_pd_mask(live, p.r2, reach2, _CMP_LT_OQ) &
         _mm512_cmp_pd_mask(p.r2, _mm512_setzero_pd(), _CMP_GT_OQ);
  p.r2 = _mm512_mask_blend_pd(p.in, _mm512_set1_pd(1.0), p.r2);
  inverse_root(p.r2, p.ir, p.ir2);
  return p;
}
struct PairsF {
  __m512 r2, ir, ir2;
  __mmask16 in;
};
inline PairsF pairs_within(__m512 dx, __m512 dy, __m512 dz, __mmask16 live, __m512 reach2) {
  PairsF p;
  p.r2 = _mm512_fmadd_ps(dx, dx, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dz, dz)));
  p.in = _mm512_mask_cmp_ps_mask(live, p.r2, reach2, _CMP_LT_OQ) &
         _mm512_cmp_ps_mask(p.r2, _mm512_setzero_ps(), _CMP_GT_OQ);
  p.r2 = _mm512_mask_blend_ps(p.in, _mm512_set1_ps(1.0f), p.r2);
  inverse_root(p.r2, p.ir, p.ir2);
  return p;
}
#endif

/// Periodic sides of lengths lx, ly [m] in lanes: the minimum image of a separation.
template <class V>
struct Sides {
  V lx, ly, ilx, ily;
  Sides(double x, double y) : lx(splat<V>(x)), ly(splat<V>(y)), ilx(splat<V>(1.0 / x)), ily(splat<V>(1.0 / y)) {}
  void wrap(V& dx, V& dy) const {
    dx = min_image(dx, lx, ilx);
    dy = min_image(dy, ly, ily);
  }
};

}  // namespace magbeads::sim::lanes
