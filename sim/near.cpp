#include "sim/near.hpp"

#include <algorithm>
#include <cmath>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace magbeads::sim {

namespace {

#if defined(__AVX512F__) && defined(__AVX512VL__)
// Near force on bead i from its list neighbours idx[b..e), eight at a time: coordinates
// gathered, 1/r from vrsqrt14pd refined by two Newton steps (error ~1e-16), the same
// arithmetic as the cluster kernel's near part (cluster.cpp).
template <bool Periodic>
inline void near_bead_avx512(const double* x, const double* y, const double* z, const std::int32_t* idx, int b,
                             int e, int i, const DipoleLaw& law, const DipoleSplit& sp, double rs2, const Box& box,
                             double& fx, double& fy, double& fz) {
  const __m512d xi = _mm512_set1_pd(x[i]), yi = _mm512_set1_pd(y[i]), zi = _mm512_set1_pd(z[i]);
  const __m512d one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5), th = _mm512_set1_pd(1.5);
  const __m512d five = _mm512_set1_pd(5.0), two = _mm512_set1_pd(2.0), three = _mm512_set1_pd(3.0);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d vrs2 = _mm512_set1_pd(rs2), kk = _mm512_set1_pd(law.k), k3 = _mm512_set1_pd(law.k / 3.0);
  const __m512d rin = _mm512_set1_pd(sp.r_in), iw = _mm512_set1_pd(sp.inv_w);
  const __m512d six = _mm512_set1_pd(6.0), m15 = _mm512_set1_pd(-15.0), ten = _mm512_set1_pd(10.0);
  const __m512d m30iw = _mm512_set1_pd(-30.0 * sp.inv_w);
  const __m512d vlx = _mm512_set1_pd(box.lx), vly = _mm512_set1_pd(box.ly);
  const __m512d vilx = _mm512_set1_pd(1.0 / box.lx), vily = _mm512_set1_pd(1.0 / box.ly);
  constexpr int rn = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
  __m512d ax = zero, ay = zero, az = zero;
  for (int k = b; k < e; k += 8) {
    const __mmask8 lanes = static_cast<__mmask8>(e - k >= 8 ? 0xFF : (1u << (e - k)) - 1u);
    const __m256i j = _mm256_maskz_loadu_epi32(lanes, idx + k);
    __m512d dx = _mm512_sub_pd(_mm512_mask_i32gather_pd(xi, lanes, j, x, 8), xi);
    __m512d dy = _mm512_sub_pd(_mm512_mask_i32gather_pd(yi, lanes, j, y, 8), yi);
    const __m512d dz = _mm512_sub_pd(_mm512_mask_i32gather_pd(zi, lanes, j, z, 8), zi);
    if constexpr (Periodic) {
      dx = _mm512_fnmadd_pd(vlx, _mm512_roundscale_pd(_mm512_mul_pd(dx, vilx), rn), dx);
      dy = _mm512_fnmadd_pd(vly, _mm512_roundscale_pd(_mm512_mul_pd(dy, vily), rn), dy);
    }
    __m512d r2 = _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dz, dz)));
    // Lanes past the list's end gathered bead i itself: r2 = 0, masked out with the far pairs.
    const __mmask8 in = _mm512_mask_cmp_pd_mask(lanes, r2, vrs2, _CMP_LT_OQ) & _mm512_cmp_pd_mask(r2, zero, _CMP_GT_OQ);
    // (no early exit for empty lanes: the branch mispredicts more than the arithmetic costs)
    r2 = _mm512_mask_blend_pd(in, one, r2);
    __m512d ir = _mm512_rsqrt14_pd(r2);
    const __m512d hr2 = _mm512_mul_pd(half, r2);
    ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), th));
    ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), th));
    const __m512d ir2 = _mm512_mul_pd(ir, ir);
    // Eq. 2: force on j is s [(1 - 5 dz^2/r^2) r + 2 dz e_z], s = K / r^5; on i the opposite.
    const __m512d sv = _mm512_mul_pd(kk, _mm512_mul_pd(_mm512_mul_pd(ir2, ir2), ir));
    const __m512d dz2r2 = _mm512_mul_pd(_mm512_mul_pd(dz, dz), ir2);
    const __m512d cv = _mm512_mul_pd(sv, _mm512_fnmadd_pd(five, dz2r2, one));
    // DipoleSplit near part: S F - U S'(r) r/|r|, u = clamp((r - r_in)/w, 0, 1),
    // S = 1 - u^3 (10 - 15u + 6u^2), S' = -30 u^2 (1 - u)^2 / w, U = (K/3)(1 - 3 dz^2/r^2)/r^3.
    __m512d u = _mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(r2, ir), rin), iw);
    u = _mm512_min_pd(_mm512_max_pd(u, zero), one);
    const __m512d u2 = _mm512_mul_pd(u, u), v = _mm512_sub_pd(one, u);
    const __m512d g = _mm512_mul_pd(_mm512_mul_pd(u2, u), _mm512_fmadd_pd(_mm512_fmadd_pd(six, u, m15), u, ten));
    const __m512d ds = _mm512_mul_pd(m30iw, _mm512_mul_pd(u2, _mm512_mul_pd(v, v)));
    const __m512d uu = _mm512_mul_pd(k3, _mm512_mul_pd(_mm512_fnmadd_pd(three, dz2r2, one), _mm512_mul_pd(ir2, ir)));
    const __m512d gg = _mm512_sub_pd(one, g);  // S
    const __m512d hh = _mm512_mul_pd(_mm512_mul_pd(uu, ds), _mm512_sub_pd(zero, ir));
    const __m512d cf = _mm512_fmadd_pd(gg, cv, hh);
    ax = _mm512_mask3_fnmadd_pd(cf, dx, ax, in);
    ay = _mm512_mask3_fnmadd_pd(cf, dy, ay, in);
    az = _mm512_mask3_fnmadd_pd(_mm512_fmadd_pd(_mm512_mul_pd(two, gg), sv, cf), dz, az, in);
  }
  fx = _mm512_reduce_add_pd(ax);
  fy = _mm512_reduce_add_pd(ay);
  fz = _mm512_reduce_add_pd(az);
}
#endif

// The same, one neighbour at a time (split_dipole_force, forces.hpp).
template <bool Periodic>
inline void near_bead_portable(const double* x, const double* y, const double* z, const std::int32_t* idx, int b,
                               int e, int i, const DipoleLaw& law, const DipoleSplit& sp, double rs2,
                               const Box& box, double& fx, double& fy, double& fz) {
  const double xi = x[i], yi = y[i], zi = z[i];
  const double ilx = 1.0 / box.lx, ily = 1.0 / box.ly;
  fx = fy = fz = 0.0;
  for (int k = b; k < e; ++k) {
    const int j = idx[k];
    double dx = x[j] - xi, dy = y[j] - yi;
    const double dz = z[j] - zi;
    if constexpr (Periodic) {
      dx -= box.lx * std::nearbyint(dx * ilx);
      dy -= box.ly * std::nearbyint(dy * ily);
    }
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 >= rs2 || r2 <= 0.0) continue;
    double gx, gy, gz;
    split_dipole_force<false>(law, sp, dx, dy, dz, r2, gx, gy, gz);
    fx -= gx;
    fy -= gy;
    fz -= gz;
  }
}

template <bool Periodic>
void near_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& sp, const NeighbourList& L,
                 State& s) {
  const int n = static_cast<int>(s.size());
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict z = s.z.data();
  const std::int32_t* __restrict idx = L.index.data();
  const std::int32_t* __restrict off = L.offset.data();
  // The near part vanishes beyond r_s (S = 0 there, and S' = 0 from r_s on).
  const double rs2 = std::min(sp.r_out * sp.r_out, law.rc2);
#pragma omp parallel for schedule(static) num_threads(ctx.threads)
  for (int i = 0; i < n; ++i) {
    double fx, fy, fz;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    near_bead_avx512<Periodic>(x, y, z, idx, off[i], off[i + 1], i, law, sp, rs2, ctx.box, fx, fy, fz);
#else
    near_bead_portable<Periodic>(x, y, z, idx, off[i], off[i + 1], i, law, sp, rs2, ctx.box, fx, fy, fz);
#endif
    s.fx[i] += fx;
    s.fy[i] += fy;
    s.fz[i] += fz;
  }
}

}  // namespace

void add_near_dipole_forces_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                   const NeighbourList& full, State& s) {
  if (ctx.box.periodic)
    near_listed<true>(ctx, law, split, full, s);
  else
    near_listed<false>(ctx, law, split, full, s);
}

}  // namespace magbeads::sim
