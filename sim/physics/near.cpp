#include "sim/physics/near.hpp"
#include "sim/physics/kick.hpp"
#include "sim/physics/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

namespace magbeads::sim {

namespace {

#if defined(__AVX512F__) && defined(__AVX512VL__)
// The near part of Eq. 2 (laws.hpp) for a register of pairs p at separations r = r_j - r_i,
// subtracted from the sums (ax, ay, az) of the beads i in the lanes of p.in.
template <class V, class Pairs>
inline void near_pairs(const Pairs& p, const law::Dipole<V>& dl, const law::Switch<V>& sw, V dx, V dy, V dz, V& ax,
                       V& ay, V& az) {
  const law::PairCoef<V> f = law::split<false>(law::Eq2<V>(dl.k, dz, p.ir, p.ir2), dl, sw, p.r2, p.ir, p.ir2);
  ax = lanes::fnmadd_in(p.in, f.xy, dx, ax);
  ay = lanes::fnmadd_in(p.in, f.xy, dy, ay);
  az = lanes::fnmadd_in(p.in, f.z, dz, az);
}

// Near force on bead i from its list neighbours idx[b..e), eight at a time: coordinates
// gathered, 1/r from vrsqrt14pd refined by two Newton steps (error ~1e-16), the same
// arithmetic as the cluster kernel's near part (cluster.cpp).
template <bool Periodic>
inline void near_bead_avx512(const double* x, const double* y, const double* z, const std::int32_t* idx, int b, int e,
                             int i, const DipoleLaw& law, const DipoleSplit& sp, double rs2, const Box& box, double& fx,
                             double& fy, double& fz) {
  const __m512d xi = _mm512_set1_pd(x[i]), yi = _mm512_set1_pd(y[i]), zi = _mm512_set1_pd(z[i]);
  const __m512d zero = _mm512_setzero_pd(), vrs2 = _mm512_set1_pd(rs2);
  const law::Dipole<__m512d> dl(law);
  const law::Switch<__m512d> sw(sp);
  const lanes::Sides<__m512d> sides(box.lx, box.ly);
  __m512d ax = zero, ay = zero, az = zero;
  for (int k = b; k < e; k += 8) {
    const __mmask8 lanes = static_cast<__mmask8>(e - k >= 8 ? 0xFF : (1u << (e - k)) - 1u);
    const __m256i j = _mm256_maskz_loadu_epi32(lanes, idx + k);
    __m512d dx = _mm512_sub_pd(_mm512_mask_i32gather_pd(xi, lanes, j, x, 8), xi);
    __m512d dy = _mm512_sub_pd(_mm512_mask_i32gather_pd(yi, lanes, j, y, 8), yi);
    const __m512d dz = _mm512_sub_pd(_mm512_mask_i32gather_pd(zi, lanes, j, z, 8), zi);
    if constexpr (Periodic) sides.wrap(dx, dy);
    // Lanes past the list's end gathered bead i itself: r2 = 0, masked out with the far pairs.
    // (no early exit for empty lanes: the branch mispredicts more than the arithmetic costs)
    near_pairs(lanes::pairs_within(dx, dy, dz, lanes, vrs2), dl, sw, dx, dy, dz, ax, ay, az);
  }
  fx = _mm512_reduce_add_pd(ax);
  fy = _mm512_reduce_add_pd(ay);
  fz = _mm512_reduce_add_pd(az);
}

// Eight rows at once (NearLayout::ell): lane l holds row a0 + l and walks its neighbours one
// column per iteration; the same arithmetic per pair as near_bead_avx512, summed per lane in
// the row's order, with no horizontal sums.  Writes the eight rows' forces to fx, fy, fz.
template <bool Periodic>
inline void near_block_avx512(const double* x, const double* y, const double* z, const std::int32_t* ell, int width,
                              int a0, const DipoleLaw& law, const DipoleSplit& sp, double rs2, const Box& box,
                              double* fx, double* fy, double* fz) {
  const __m512d xi = _mm512_loadu_pd(x + a0), yi = _mm512_loadu_pd(y + a0), zi = _mm512_loadu_pd(z + a0);
  const __m512d zero = _mm512_setzero_pd(), vrs2 = _mm512_set1_pd(rs2);
  const law::Dipole<__m512d> dl(law);
  const law::Switch<__m512d> sw(sp);
  const lanes::Sides<__m512d> sides(box.lx, box.ly);
  __m512d ax = zero, ay = zero, az = zero;
  for (int k = 0; k < width; ++k) {
    const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ell + 8 * k));
    __m512d dx = _mm512_sub_pd(_mm512_i32gather_pd(j, x, 8), xi);
    __m512d dy = _mm512_sub_pd(_mm512_i32gather_pd(j, y, 8), yi);
    const __m512d dz = _mm512_sub_pd(_mm512_i32gather_pd(j, z, 8), zi);
    if constexpr (Periodic) sides.wrap(dx, dy);
    // Padding entries are the row itself: r2 = 0, masked out with the far pairs.
    near_pairs(lanes::pairs_within(dx, dy, dz, 0xFF, vrs2), dl, sw, dx, dy, dz, ax, ay, az);
  }
  _mm512_storeu_pd(fx, ax);
  _mm512_storeu_pd(fy, ay);
  _mm512_storeu_pd(fz, az);
}

#if defined(__AVX512DQ__)
// Single precision (magnetic.precision: single): sixteen neighbours per iteration.  The
// separations are taken in double (positions span the cell, separations a few mm: a float
// position would lose ~4e-9 m of each), then the force is evaluated and summed in float:
// 1/r from vrsqrt14ps and one Newton step (~23 bits).
template <bool Periodic>
inline void near_bead_avx512_single(const double* x, const double* y, const double* z, const std::int32_t* idx, int b,
                                    int e, int i, const DipoleLaw& law, const DipoleSplit& sp, double rs2,
                                    const Box& box, double& fx, double& fy, double& fz) {
  const __m512d xi = _mm512_set1_pd(x[i]), yi = _mm512_set1_pd(y[i]), zi = _mm512_set1_pd(z[i]);
  const lanes::Sides<__m512d> sides(box.lx, box.ly);
  const __m512 zero = _mm512_setzero_ps();
  const __m512 vrs2 = _mm512_set1_ps(static_cast<float>(rs2));
  const law::Dipole<__m512> dl(law);
  const law::Switch<__m512> sw(sp);
  // The separation along one axis of eight listed neighbours, in double, wrapped.
  const auto sep = [](const double* c, __m512d ci, __mmask8 m, __m256i j, __m512d len, __m512d ilen) {
    __m512d d = _mm512_sub_pd(_mm512_mask_i32gather_pd(ci, m, j, c, 8), ci);
    if constexpr (Periodic) d = lanes::min_image(d, len, ilen);
    return d;
  };
  const auto join = [](__m512d lo, __m512d hi) {
    return _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_cvtpd_ps(lo)), _mm512_cvtpd_ps(hi), 1);
  };
  const __m512d dzero = _mm512_setzero_pd();
  __m512 ax = zero, ay = zero, az = zero;
  for (int k = b; k < e; k += 16) {
    const __mmask16 lanes = static_cast<__mmask16>(e - k >= 16 ? 0xFFFF : (1u << (e - k)) - 1u);
    const __m512i j = _mm512_maskz_loadu_epi32(lanes, idx + k);
    const __mmask8 mlo = static_cast<__mmask8>(lanes & 0xFF), mhi = static_cast<__mmask8>(lanes >> 8);
    const __m256i jlo = _mm512_castsi512_si256(j), jhi = _mm512_extracti32x8_epi32(j, 1);
    const __m512d dxl = sep(x, xi, mlo, jlo, sides.lx, sides.ilx), dyl = sep(y, yi, mlo, jlo, sides.ly, sides.ily);
    const __m512d dzl = sep(z, zi, mlo, jlo, sides.lx, sides.ilx);
    __m512d dxh = dzero, dyh = dzero, dzh = dzero;
    if (mhi) {
      dxh = sep(x, xi, mhi, jhi, sides.lx, sides.ilx);
      dyh = sep(y, yi, mhi, jhi, sides.ly, sides.ily);
      dzh = sep(z, zi, mhi, jhi, sides.lx, sides.ilx);
    }
    // (dz is not wrapped: sep wraps it only on periodic sides, where |dz| < h << L leaves it as is.)
    const __m512 dx = join(dxl, dxh), dy = join(dyl, dyh), dz = join(dzl, dzh);
    // Lanes past the list's end gathered bead i itself: r2 = 0, masked out with the far pairs.
    near_pairs(lanes::pairs_within(dx, dy, dz, lanes, vrs2), dl, sw, dx, dy, dz, ax, ay, az);
  }
  fx = static_cast<double>(_mm512_reduce_add_ps(ax));
  fy = static_cast<double>(_mm512_reduce_add_ps(ay));
  fz = static_cast<double>(_mm512_reduce_add_ps(az));
}
#endif
#endif

// The same, one neighbour at a time (split_dipole_force, laws.hpp).
template <bool Periodic>
inline void near_bead_portable(const double* x, const double* y, const double* z, const std::int32_t* idx, int b, int e,
                               int i, const DipoleLaw& law, const DipoleSplit& sp, double rs2, const Box& box,
                               double& fx, double& fy, double& fz) {
  const double xi = x[i], yi = y[i], zi = z[i];
  const lanes::Sides<double> sides(box.lx, box.ly);
  fx = fy = fz = 0.0;
  for (int k = b; k < e; ++k) {
    const int j = idx[k];
    double dx = x[j] - xi, dy = y[j] - yi;
    const double dz = z[j] - zi;
    if constexpr (Periodic) sides.wrap(dx, dy);
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 >= rs2 || r2 <= 0.0) continue;
    double gx, gy, gz;
    split_dipole_force<false>(law, sp, dx, dy, dz, r2, gx, gy, gz);
    fx -= gx;
    fy -= gy;
    fz -= gz;
  }
}

// Single precision, one neighbour at a time: the separation in double, the rest in float.
template <bool Periodic>
inline void near_bead_portable_single(const double* x, const double* y, const double* z, const std::int32_t* idx, int b,
                                      int e, int i, const DipoleLaw& law, const DipoleSplit& sp, double rs2,
                                      const Box& box, double& fx, double& fy, double& fz) {
  const double xi = x[i], yi = y[i], zi = z[i];
  const lanes::Sides<double> sides(box.lx, box.ly);
  float ax = 0.0f, ay = 0.0f, az = 0.0f;
  for (int q = b; q < e; ++q) {
    const int j = idx[q];
    double ddx = x[j] - xi, ddy = y[j] - yi;
    if constexpr (Periodic) sides.wrap(ddx, ddy);
    const float dx = static_cast<float>(ddx), dy = static_cast<float>(ddy), dz = static_cast<float>(z[j] - zi);
    const float r2 = dx * dx + dy * dy + dz * dz;
    if (!(r2 < static_cast<float>(rs2)) || r2 <= 0.0f) continue;
    float gx, gy, gz;
    split_dipole_force<false>(law, sp, dx, dy, dz, r2, gx, gy, gz);
    ax -= gx;
    ay -= gy;
    az -= gz;
  }
  fx = ax;
  fy = ay;
  fz = az;
}

// The pass over rows a = 0..n-1 of a list over positions x, y, z; row a's force is added to
// bead bead[a] of the arrays ox, oy, oz (bead = nullptr: a itself).
template <bool Periodic, bool Single>
void near_rows(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& sp, const double* x, const double* y,
               const double* z, const NeighbourList& L, const std::int32_t* bead, double* ox, double* oy, double* oz) {
  const int n = static_cast<int>(L.offset.size()) - 1;
  const std::int32_t* __restrict idx = L.index.data();
  const std::int32_t* __restrict off = L.offset.data();
  // The near part vanishes beyond r_s (S = 0 there, and S' = 0 from r_s on).
  const double rs2 = std::min(sp.r_out * sp.r_out, law.rc2);
  team(ctx.threads, [&] {
    const Share rows = team_share(n);
    for (int a = rows.begin; a < rows.end; ++a) {
      double fx, fy, fz;
      if constexpr (Single) {
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512DQ__)
        near_bead_avx512_single<Periodic>(x, y, z, idx, off[a], off[a + 1], a, law, sp, rs2, ctx.box, fx, fy, fz);
#else
      near_bead_portable_single<Periodic>(x, y, z, idx, off[a], off[a + 1], a, law, sp, rs2, ctx.box, fx, fy, fz);
#endif
      } else {
#if defined(__AVX512F__) && defined(__AVX512VL__)
        near_bead_avx512<Periodic>(x, y, z, idx, off[a], off[a + 1], a, law, sp, rs2, ctx.box, fx, fy, fz);
#else
      near_bead_portable<Periodic>(x, y, z, idx, off[a], off[a + 1], a, law, sp, rs2, ctx.box, fx, fy, fz);
#endif
      }
      const int i = bead ? bead[a] : a;
      ox[i] += fx;
      oy[i] += fy;
      oz[i] += fz;
    }
    team_sync();
  });
}

template <bool Periodic, bool Single>
void near_laid_out(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& sp, NearLayout& L, State& s,
                   double* ox, double* oy, double* oz, const FusedKick* kick) {
  const int n = static_cast<int>(L.bead.size());
  const std::int32_t* __restrict bead = L.bead.data();
  double* __restrict xs = L.xs.data();
  double* __restrict ys = L.ys.data();
  double* __restrict zs = L.zs.data();
  double* __restrict lfx = L.fx.data();
  double* __restrict lfy = L.fy.data();
  double* __restrict lfz = L.fz.data();
  const std::int32_t* __restrict slot = L.slot.data();
  team(ctx.threads, [&] {
    // (the team_sync after the loop: every copy is in place before any row reads it)
    const Share slots = team_share(n);
    for (int a = slots.begin; a < slots.end; ++a) {
      xs[a] = s.x[bead[a]];
      ys[a] = s.y[bead[a]];
      zs[a] = s.z[bead[a]];
      lfx[a] = 0.0;
      lfy[a] = 0.0;
      lfz[a] = 0.0;
    }
    team_sync();
    // Row a's force into slot a,
    // then to the beads in bead order: the same single addition per bead as a scatter from
    // the rows, the same bits.
#if defined(__AVX512F__) && defined(__AVX512VL__)
    if constexpr (!Single) {
      // Eight rows per register (NearLayout::ell); the team_sync after it: every block is
      // done before the hand-over below.
      const int nb = static_cast<int>(L.ell_off.size()) - 1;
      const std::int32_t* __restrict ell = L.ell.data();
      const std::int32_t* __restrict eoff = L.ell_off.data();
      const double rs2 = std::min(sp.r_out * sp.r_out, law.rc2);
      const Share blocks = team_share(nb);
      for (int b = blocks.begin; b < blocks.end; ++b)
        near_block_avx512<Periodic>(xs, ys, zs, ell + eoff[b], (eoff[b + 1] - eoff[b]) / 8, 8 * b, law, sp, rs2,
                                    ctx.box, lfx + 8 * b, lfy + 8 * b, lfz + 8 * b);
      team_sync();
    } else
#endif
      near_rows<Periodic, Single>(ctx, law, sp, xs, ys, zs, L.list, nullptr, lfx, lfy, lfz);
    // With a fused kick (this part is the step's last), each block of kKickBlock beads gets its
    // closing kick as soon as its forces are handed over (sim/physics/kick.hpp).
    forces_then_kick(s, kick, team_share(n), [&](int b0, int b1) {
      for (int i = b0; i < b1; ++i) {
        ox[i] += lfx[slot[i]];
        oy[i] += lfy[slot[i]];
        oz[i] += lfz[slot[i]];
      }
    });
    team_sync();
  });
}

}  // namespace

void build_near_layout(const NeighbourList& full, const std::vector<std::int32_t>& order, NearLayout& out,
                       int threads) {
  const int n = static_cast<int>(full.offset.size()) - 1;
  std::vector<std::int32_t> slot(n, -1);
  out.bead.assign(n, -1);
  int a = 0;
  for (const std::int32_t i : order)
    if (i >= 0 && a < n && slot[i] < 0) {
      slot[i] = a;
      out.bead[a++] = i;
    }
  if (a != n) throw std::invalid_argument("build_near_layout: order is not a permutation of the list's beads");
  out.slot = slot;
  out.list.cutoff = full.cutoff;
  out.list.half = full.half;
  out.list.offset.assign(n + 1, 0);
  out.list.index.resize(full.index.size());
  for (int b = 0; b < n; ++b) {
    const int i = out.bead[b];
    out.list.offset[b + 1] = out.list.offset[b] + (full.offset[i + 1] - full.offset[i]);
  }
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (int b = 0; b < n; ++b) {
    const int i = out.bead[b];
    std::int32_t* dst = out.list.index.data() + out.list.offset[b];
    for (int k = full.offset[i]; k < full.offset[i + 1]; ++k) *dst++ = slot[full.index[k]];
  }
  // Blocks of eight rows, column-major, padded with each row's own slot (and the last block's
  // missing rows with their own slots too, which hold no bead: their lanes are discarded).
  const int nb = (n + 7) / 8;
  out.ell_off.assign(nb + 1, 0);
  for (int b = 0; b < nb; ++b) {
    int width = 0;
    for (int l = 0; l < 8 && 8 * b + l < n; ++l)
      width = std::max(width, out.list.offset[8 * b + l + 1] - out.list.offset[8 * b + l]);
    out.ell_off[b + 1] = out.ell_off[b] + 8 * width;
  }
  out.ell.resize(out.ell_off[nb]);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (int b = 0; b < nb; ++b) {
    const int width = (out.ell_off[b + 1] - out.ell_off[b]) / 8;
    for (int l = 0; l < 8; ++l) {
      const int row = 8 * b + l;
      const int len = row < n ? out.list.offset[row + 1] - out.list.offset[row] : 0;
      for (int k = 0; k < width; ++k)
        out.ell[out.ell_off[b] + 8 * k + l] = k < len ? out.list.index[out.list.offset[row] + k] : row;
    }
  }
  const std::size_t padded = static_cast<std::size_t>(nb) * 8;
  out.xs.assign(padded, 0.0);
  out.ys.assign(padded, 0.0);
  out.zs.assign(padded, 0.0);
  out.fx.assign(padded, 0.0);
  out.fy.assign(padded, 0.0);
  out.fz.assign(padded, 0.0);
}

void add_near_dipole_forces_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                   NearLayout& layout, State& s, bool single, double* ox, double* oy, double* oz,
                                   const FusedKick* kick) {
  if (ctx.box.periodic)
    single ? near_laid_out<true, true>(ctx, law, split, layout, s, ox, oy, oz, kick)
           : near_laid_out<true, false>(ctx, law, split, layout, s, ox, oy, oz, kick);
  else
    single ? near_laid_out<false, true>(ctx, law, split, layout, s, ox, oy, oz, kick)
           : near_laid_out<false, false>(ctx, law, split, layout, s, ox, oy, oz, kick);
}

void add_near_dipole_forces_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                   NearLayout& layout, State& s, bool single) {
  add_near_dipole_forces_listed(ctx, law, split, layout, s, single, s.fx.data(), s.fy.data(), s.fz.data());
}

void add_near_dipole_forces_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                   const NeighbourList& full, State& s, bool single) {
  // The bead order laid out (a layout per call: this overload is the reference and the
  // accuracy study's, not the run's), so that both overloads run the same kernel.
  std::vector<std::int32_t> order(s.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int32_t>(i);
  NearLayout layout;
  build_near_layout(full, order, layout);
  add_near_dipole_forces_listed(ctx, law, split, layout, s, single);
}

}  // namespace magbeads::sim
