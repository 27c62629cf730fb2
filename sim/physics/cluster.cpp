#include "sim/physics/cluster.hpp"
#include "sim/physics/parallel.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace magbeads::sim {

namespace {

// Interleaves the bits of x and y (16 bits each): the Morton key of a bin.
std::uint32_t morton(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint32_t v) {
    v &= 0xFFFF;
    v = (v | (v << 8)) & 0x00FF00FF;
    v = (v | (v << 4)) & 0x0F0F0F0F;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

// Smallest distance along one axis between intervals [a0, a1] and [b0, b1],
// over the periodic images when period > 0.
inline double gap(double a0, double a1, double b0, double b1, double period) {
  auto g = [](double p0, double p1, double q0, double q1) { return std::max(0.0, std::max(q0 - p1, p0 - q1)); };
  double d = g(a0, a1, b0, b1);
  if (period > 0) d = std::min({d, g(a0, a1, b0 + period, b1 + period), g(a0, a1, b0 - period, b1 - period)});
  return d;
}

}  // namespace

std::vector<std::int32_t> morton_order(const State& s, const Box& box, const std::vector<std::int32_t>* tie) {
  const int n = static_cast<int>(s.size());
  const double bin = 1.0e-3;
  const int nbx = std::clamp(static_cast<int>(box.lx / bin), 1, 65535);
  const int nby = std::clamp(static_cast<int>(box.ly / bin), 1, 65535);
  // (key, tie, bead): the tie is the bead's id where given, its index otherwise
  std::vector<std::tuple<std::uint32_t, std::int32_t, std::int32_t>> key(n);
  for (int i = 0; i < n; ++i) {
    const int ix = std::clamp(static_cast<int>(std::floor(s.x[i] / box.lx * nbx)), 0, nbx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor(s.y[i] / box.ly * nby)), 0, nby - 1);
    key[i] = {morton(static_cast<std::uint32_t>(ix), static_cast<std::uint32_t>(iy)), tie ? (*tie)[i] : i, i};
  }
  // (A World with neighbour.sort hands in its beads in this order already: no sort then.)
  if (!std::is_sorted(key.begin(), key.end())) std::sort(key.begin(), key.end());
  std::vector<std::int32_t> order(n);
  for (int k = 0; k < n; ++k) order[k] = std::get<2>(key[k]);
  return order;
}

namespace {

// Bounding box of each cluster in x, y.  On periodic sides a cluster whose beads straddle an
// edge gets a box in shifted coordinates (the Morton order keeps clusters compact, so a
// cluster spans less than half the box).
struct ClusterBoxes {
  std::vector<double> x0, x1, y0, y1;
};

ClusterBoxes cluster_boxes(const State& s, const Box& box, const ClusterList& list, int nc) {
  constexpr int W = ClusterList::width;
  ClusterBoxes b{std::vector<double>(nc), std::vector<double>(nc), std::vector<double>(nc), std::vector<double>(nc)};
  std::vector<double>&x0 = b.x0, &x1 = b.x1, &y0 = b.y0, &y1 = b.y1;
  for (int c = 0; c < nc; ++c) {
    const int first = list.order[c * W];
    double ax = s.x[first], ay = s.y[first];
    x0[c] = x1[c] = ax;
    y0[c] = y1[c] = ay;
    for (int l = 1; l < W; ++l) {
      const int i = list.order[c * W + l];
      if (i < 0) break;
      double dx = s.x[i] - ax, dy = s.y[i] - ay;
      displacement(box, dx, dy);
      x0[c] = std::min(x0[c], ax + dx);
      x1[c] = std::max(x1[c], ax + dx);
      y0[c] = std::min(y0[c], ay + dy);
      y1[c] = std::max(y1[c], ay + dy);
    }
  }
  return b;
}

// A coarse grid of cells about the list range wide over the box.
class CellGrid {
 public:
  CellGrid(const Box& box, double cell)
      : periodic_(box.periodic),
        gx_(std::max(1, static_cast<int>(box.lx / cell))),
        gy_(std::max(1, static_cast<int>(box.ly / cell))),
        cx_(box.lx / gx_),
        cy_(box.ly / gy_) {}
  std::size_t cells() const { return static_cast<std::size_t>(gx_) * gy_; }
  // Visits the cells of the box [a0, a1] x [b0, b1].
  template <class F>
  void for_cells(double a0, double a1, double b0, double b1, F&& f) const {
    int xlo, xhi, ylo, yhi;
    span(a0, a1, cx_, gx_, xlo, xhi);
    span(b0, b1, cy_, gy_, ylo, yhi);
    for (int iy = ylo; iy <= yhi; ++iy)
      for (int ix = xlo; ix <= xhi; ++ix) f(static_cast<std::size_t>(wrap(iy, gy_)) * gx_ + wrap(ix, gx_));
  }

 private:
  // Cells [lo, hi] along one axis that cover [v0, v1]: clamped on closed sides; on
  // periodic sides at most one period of cells, wrapped when used.
  void span(double v0, double v1, double c, int g, int& lo, int& hi) const {
    lo = static_cast<int>(std::clamp(std::floor(v0 / c), -1e8, 1e8));
    hi = static_cast<int>(std::clamp(std::floor(v1 / c), -1e8, 1e8));
    if (periodic_) {
      hi = std::min(hi, lo + g - 1);
    } else {
      lo = std::clamp(lo, 0, g - 1);
      hi = std::clamp(hi, 0, g - 1);
    }
  }
  static int wrap(int i, int g) { return ((i % g) + g) % g; }

  bool periodic_;
  int gx_, gy_;
  double cx_, cy_;
};

// The grid in compressed-row form: the clusters overlapping each cell, increasing.
struct GridIndex {
  std::vector<std::int32_t> start, item;
};

GridIndex index_clusters(const CellGrid& grid, const ClusterBoxes& b, int nc) {
  GridIndex ix;
  std::vector<std::int32_t>&gstart = ix.start, &gitem = ix.item;
  gstart.assign(grid.cells() + 1, 0);
  for (int c = 0; c < nc; ++c)
    grid.for_cells(b.x0[c], b.x1[c], b.y0[c], b.y1[c], [&](std::size_t g) { ++gstart[g + 1]; });
  for (std::size_t g = 0; g + 1 < gstart.size(); ++g) gstart[g + 1] += gstart[g];
  gitem.resize(gstart.back());
  std::vector<std::int32_t> fill(gstart.begin(), gstart.end() - 1);
  for (int c = 0; c < nc; ++c)
    grid.for_cells(b.x0[c], b.x1[c], b.y0[c], b.y1[c], [&](std::size_t g) { gitem[fill[g]++] = c; });
  return ix;
}

// The search for the j-slots listed with each cluster.
struct PairSearch {
  const ClusterList& list;
  const ClusterBoxes& b;
  const CellGrid& grid;
  const GridIndex& index;
  double reach;                // the list's cutoff widened by a hair (build_clusters)
  double px, py;               // the periods (0 on closed sides)
  std::vector<double> sx, sy;  // the slots' coordinates (0 for padding)

  // Visits the listed j-slots of cluster c and sorts them: the row does not depend on
  // which thread visits it.
  // `seen` (one per thread) marks the clusters already tested for c: a cluster that
  // overlaps several of the searched cells is tested once.
  void visit(int c, std::vector<std::int32_t>& row, std::vector<std::int32_t>& seen,
             std::vector<std::int32_t>& near) const {
    constexpr int W = ClusterList::width;
    const std::vector<double>&x0 = b.x0, &x1 = b.x1, &y0 = b.y0, &y1 = b.y1;
    const double cut = list.cutoff;
    row.clear();
    near.clear();
    grid.for_cells(x0[c] - reach, x1[c] + reach, y0[c] - reach, y1[c] + reach, [&](std::size_t g) {
      for (std::int32_t q = index.start[g]; q < index.start[g + 1]; ++q) {
        const int d = index.item[q];
        if (seen[d] == c) continue;
        seen[d] = c;
        const double g1 = gap(x0[c], x1[c], x0[d], x1[d], px);
        const double g2 = gap(y0[c], y1[c], y0[d], y1[d], py);
        if (g1 * g1 + g2 * g2 < cut * cut) near.push_back(d);
      }
    });
    // The cells are met in grid order: put the clusters, and so their slots, in increasing order.
    std::sort(near.begin(), near.end());
    // Keep the j-beads of each cluster d that come within reach of c's box (their
    // coordinates copied in slot order, sx/sy: the clusters' beads lie together in memory).
    for (const int d : near)
      for (int m = 0; m < W; ++m) {
        const int k = d * W + m;
        if (list.order[k] < 0) break;
        const double b1 = gap(x0[c], x1[c], sx[k], sx[k], px);
        const double b2 = gap(y0[c], y1[c], sy[k], sy[k], py);
        if (b1 * b1 + b2 * b2 < cut * cut) row.push_back(k);
      }
  }
};

// The slots' x, y in slot order (0 for padding).
void slot_coordinates(const State& s, const ClusterList& list, std::vector<double>& sx, std::vector<double>& sy) {
  sx.assign(list.order.size(), 0.0);
  sy.assign(list.order.size(), 0.0);
  for (std::size_t k = 0; k < list.order.size(); ++k)
    if (list.order[k] >= 0) {
      sx[k] = s.x[list.order[k]];
      sy[k] = s.y[list.order[k]];
    }
}

// One visit per cluster into its own row (the search and its sort are the cost of a
// build: visiting twice, to count and then to fill, doubled it), then the rows joined.
void list_rows(const PairSearch& search, int nc, ClusterList& list, int threads) {
  std::vector<std::vector<std::int32_t>> rows(nc);
  list.offset.assign(nc + 1, 0);
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::int32_t> seen(nc, -1), near;
#pragma omp for schedule(dynamic, 8)
    for (int c = 0; c < nc; ++c) search.visit(c, rows[c], seen, near);
#pragma omp single
    {
      for (int c = 0; c < nc; ++c) list.offset[c + 1] = list.offset[c] + static_cast<std::int32_t>(rows[c].size());
      list.jslot.resize(list.offset[nc]);
    }
#pragma omp for schedule(dynamic, 8)
    for (int c = 0; c < nc; ++c) std::copy(rows[c].begin(), rows[c].end(), list.jslot.begin() + list.offset[c]);
  }
}

// The kernels' buffers, one entry per slot, and each bead's slot.
void reset_slot_buffers(ClusterList& list, int n) {
  list.xs.assign(list.order.size(), 0.0);
  list.ys.assign(list.order.size(), 0.0);
  list.zs.assign(list.order.size(), 0.0);
  list.fxs.assign(list.order.size(), 0.0);
  list.fys.assign(list.order.size(), 0.0);
  list.fzs.assign(list.order.size(), 0.0);
  list.slot.assign(n, -1);
  for (int k = 0; k < n; ++k) list.slot[list.order[k]] = k;
}

}  // namespace

void build_clusters(const State& s, const Box& box, ClusterList& list, int threads) {
  constexpr int W = ClusterList::width;
  const int n = static_cast<int>(s.size());
  // 1. Order beads along a Morton curve of bins about one bead wide.
  const std::vector<std::int32_t> order = morton_order(s, box);
  const int nc = (n + W - 1) / W;
  list.order.assign(static_cast<std::size_t>(nc) * W, -1);
  std::copy(order.begin(), order.end(), list.order.begin());

  // 2. Bounding box of each cluster in x, y.
  const ClusterBoxes boxes = cluster_boxes(s, box, list, nc);

  // 3. Cluster pairs whose boxes come within the list range, found through a
  // coarse grid of cells about the range wide: each cluster is entered in every
  // cell its box overlaps, and cluster c searches the cells that its own box,
  // widened by the range, overlaps.  Each search is as wide as its own cluster, so
  // the few clusters the Morton curve stretches (where it jumps between quadrants;
  // at the top-level jump one spans the whole box) cost only their own rows: O(N)
  // however large the box.  (A search radius from the largest extent of all
  // clusters made every search span the box: O(N^2), 2.5 s per build at 10^5 beads
  // against 0.5 s now; docs/benchmarks.md.)
  const double cut = list.cutoff;
  const CellGrid grid(box, std::max(cut, 1e-6));
  const GridIndex index = index_clusters(grid, boxes, nc);
  // The search box is widened by a hair beyond the range, so that a periodic image
  // whose cell index rounds the other way at a cell edge is still found.
  const double reach = cut * (1.0 + 1e-6);
  PairSearch search{.list = list,
                    .b = boxes,
                    .grid = grid,
                    .index = index,
                    .reach = reach,
                    .px = box.periodic ? box.lx : 0.0,
                    .py = box.periodic ? box.ly : 0.0,
                    .sx = {},
                    .sy = {}};
  slot_coordinates(s, list, search.sx, search.sy);
  list_rows(search, nc, list, threads);
  reset_slot_buffers(list, n);
}

namespace {

// Which part of the Eq. 2 sum a kernel adds: all of it, or the far part of a DipoleSplit (the
// near part runs on per-bead lists, near.hpp).
enum class Part { full, far };

// Force on the eight i-beads of one cluster from every j-bead of its listed
// clusters (Eq. 2), portable version: the loop over the eight i-lanes vectorises.
template <bool Periodic, Part P>
void cluster_portable(const ClusterList& L, int c, const DipoleLaw& law, const DipoleSplit& sp, const Box& box,
                      double* fx, double* fy, double* fz) {
  constexpr int W = ClusterList::width;
  const double* xs = L.xs.data();
  const double* ys = L.ys.data();
  const double* zs = L.zs.data();
  double xi[W], yi[W], zi[W], ax[W] = {}, ay[W] = {}, az[W] = {};
  for (int l = 0; l < W; ++l) {
    xi[l] = xs[c * W + l];
    yi[l] = ys[c * W + l];
    zi[l] = zs[c * W + l];
  }
  const lanes::Sides<double> sides(box.lx, box.ly);
  for (int q = L.offset[c]; q < L.offset[c + 1]; ++q) {
    {
      const int k = L.jslot[q];
      const double xj = xs[k], yj = ys[k], zj = zs[k];
#pragma omp simd
      for (int l = 0; l < W; ++l) {
        double dx = xj - xi[l], dy = yj - yi[l];
        const double dz = zj - zi[l];
        if constexpr (Periodic) sides.wrap(dx, dy);
        const double r2 = dx * dx + dy * dy + dz * dz;
        const bool in = r2 < law.rc2 && r2 > 0.0;  // r2 = 0 only for the bead itself
        const double r2s = in ? r2 : 1.0;
        double gx, gy, gz;
        if constexpr (P == Part::far)
          split_dipole_force<true>(law, sp, dx, dy, dz, r2s, gx, gy, gz);
        else
          law.force(dx, dy, dz, r2s, gx, gy, gz);
        ax[l] -= in ? gx : 0.0;
        ay[l] -= in ? gy : 0.0;
        az[l] -= in ? gz : 0.0;
      }
    }
  }
  for (int l = 0; l < W; ++l) {
    fx[l] = ax[l];
    fy[l] = ay[l];
    fz[l] = az[l];
  }
}

#if defined(__AVX512F__)
// Eq. 2 (laws.hpp) for a register of pairs p at separations r = r_j - r_i: the force on j,
// subtracted from the sums (ax, ay, az) of the i-beads in the lanes of p.in; all of it (P =
// full), or its far part.  The far part takes the whole law where every pair lies beyond r_s,
// where u = 1 makes 1 - S = 1 and S' = 0 exactly (the switch would give the same bits): most
// j-beads of a far list are beyond r_s from all eight i-lanes and skip the switch (kernel_bench
// BM_DipoleFarClustered/threads:1: 499 -> 285 us, the full kernel 250).
template <Part P, class V, class Pairs>
inline void far_pairs(const Pairs& p, const law::Dipole<V>& dl, const law::Switch<V>& sw, V rout2, V dx, V dy, V dz,
                      V& ax, V& ay, V& az) {
  const law::Eq2<V> e(dl.k, dz, p.ir, p.ir2);
  const bool plain = P == Part::full || !lanes::any_below(p.in, p.r2, rout2);
  const law::PairCoef<V> f = plain ? law::full(e) : law::split<true>(e, dl, sw, p.r2, p.ir, p.ir2);
  ax = lanes::fnmadd_in(p.in, f.xy, dx, ax);
  ay = lanes::fnmadd_in(p.in, f.xy, dy, ay);
  az = lanes::fnmadd_in(p.in, f.z, dz, az);
}

// The same with AVX-512 intrinsics: 1/r from vrsqrt14pd refined by two Newton
// steps (error ~1e-16, double precision) instead of a division and a square root.
template <bool Periodic, Part P>
void cluster_avx512(const ClusterList& L, int c, const DipoleLaw& law, const DipoleSplit& sp, const Box& box,
                    double* fx, double* fy, double* fz) {
  constexpr int W = ClusterList::width;
  const __m512d xi = _mm512_loadu_pd(L.xs.data() + c * W);
  const __m512d yi = _mm512_loadu_pd(L.ys.data() + c * W);
  const __m512d zi = _mm512_loadu_pd(L.zs.data() + c * W);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d rc2 = _mm512_set1_pd(law.rc2);
  const law::Dipole<__m512d> dl(law);
  const lanes::Sides<__m512d> sides(box.lx, box.ly);
  // Far part only (DipoleSplit): the switch.
  const law::Switch<__m512d> sw(sp);
  const __m512d rout2 = _mm512_set1_pd(sp.r_out * sp.r_out);
  __m512d ax = zero, ay = zero, az = zero;
  for (int q = L.offset[c]; q < L.offset[c + 1]; ++q) {
    {
      const int k = L.jslot[q];
      __m512d dx = _mm512_sub_pd(_mm512_set1_pd(L.xs[k]), xi);
      __m512d dy = _mm512_sub_pd(_mm512_set1_pd(L.ys[k]), yi);
      const __m512d dz = _mm512_sub_pd(_mm512_set1_pd(L.zs[k]), zi);
      if constexpr (Periodic) sides.wrap(dx, dy);
      far_pairs<P>(lanes::pairs_within(dx, dy, dz, 0xFF, rc2), dl, sw, rout2, dx, dy, dz, ax, ay, az);
    }
  }
  _mm512_storeu_pd(fx, ax);
  _mm512_storeu_pd(fy, ay);
  _mm512_storeu_pd(fz, az);
}
#endif

#if defined(__AVX512F__) && defined(__AVX512DQ__)
// The far part in single precision (magnetic.far_precision: single): sixteen lanes, the
// cluster's eight i-beads against two j-beads at once (lanes 0-7 the first, 8-15 the second).
// Separations are taken in double (positions span the cell), then the force is evaluated and
// summed in float: 1/r from vrsqrt14ps and one Newton step (~23 bits).  The two halves are
// added and widened to double at the end.
template <bool Periodic>
void cluster_far_avx512_single(const ClusterList& L, int c, const DipoleLaw& law, const DipoleSplit& sp, const Box& box,
                               double* fx, double* fy, double* fz) {
  constexpr int W = ClusterList::width;
  const __m512d xi = _mm512_loadu_pd(L.xs.data() + c * W);
  const __m512d yi = _mm512_loadu_pd(L.ys.data() + c * W);
  const __m512d zi = _mm512_loadu_pd(L.zs.data() + c * W);
  const lanes::Sides<__m512d> sides(box.lx, box.ly);
  const __m512 zero = _mm512_setzero_ps();
  const __m512 rc2 = _mm512_set1_ps(static_cast<float>(law.rc2));
  const law::Dipole<__m512> dl(law);
  const law::Switch<__m512> sw(sp);
  const __m512 rout2 = _mm512_set1_ps(static_cast<float>(sp.r_out * sp.r_out));
  const auto sep = [&](double cj, __m512d ci, __m512d len, __m512d ilen) {
    __m512d d = _mm512_sub_pd(_mm512_set1_pd(cj), ci);
    if constexpr (Periodic) d = lanes::min_image(d, len, ilen);
    return d;
  };
  const auto join = [](__m512d lo, __m512d hi) {
    return _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_cvtpd_ps(lo)), _mm512_cvtpd_ps(hi), 1);
  };
  __m512 ax = zero, ay = zero, az = zero;
  const int q0 = L.offset[c], q1 = L.offset[c + 1];
  for (int q = q0; q < q1; q += 2) {
    const int ka = L.jslot[q], kb = L.jslot[q + 1 < q1 ? q + 1 : q];
    const __mmask16 lanes = q + 1 < q1 ? 0xFFFF : 0x00FF;
    const __m512 dx = join(sep(L.xs[ka], xi, sides.lx, sides.ilx), sep(L.xs[kb], xi, sides.lx, sides.ilx));
    const __m512 dy = join(sep(L.ys[ka], yi, sides.ly, sides.ily), sep(L.ys[kb], yi, sides.ly, sides.ily));
    const __m512 dz = join(sep(L.zs[ka], zi, sides.lx, sides.ilx), sep(L.zs[kb], zi, sides.lx, sides.ilx));
    // In float, as cluster_avx512.
    far_pairs<Part::far>(lanes::pairs_within(dx, dy, dz, lanes, rc2), dl, sw, rout2, dx, dy, dz, ax, ay, az);
  }
  const auto fold = [](__m512 a) {
    return _mm512_cvtps_pd(_mm256_add_ps(_mm512_castps512_ps256(a), _mm512_extractf32x8_ps(a, 1)));
  };
  _mm512_storeu_pd(fx, fold(ax));
  _mm512_storeu_pd(fy, fold(ay));
  _mm512_storeu_pd(fz, fold(az));
}
#endif

template <bool Periodic, Part P>
void clustered(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& sp, ClusterList& L, State& s,
               bool single = false) {
  constexpr bool Far = P == Part::far;
  double* __restrict ox = Far ? s.ffx.data() : s.fx.data();
  double* __restrict oy = Far ? s.ffy.data() : s.fy.data();
  double* __restrict oz = Far ? s.ffz.data() : s.fz.data();
  constexpr int W = ClusterList::width;
  const int nslots = static_cast<int>(L.order.size());
  const int nc = L.clusters();
  team(ctx.threads, [&] {
  // Positions into cluster order; padding slots repeat their cluster's first
  // bead (their lanes are computed and discarded).
#pragma omp for schedule(static) nowait
    for (int k = 0; k < nslots; ++k) {
      const int i = L.order[k] >= 0 ? L.order[k] : L.order[(k / W) * W];
      L.xs[k] = s.x[i];
      L.ys[k] = s.y[i];
      L.zs[k] = s.z[i];
    }
    team_sync();
    // Dynamic schedule: clusters near the walls have shorter lists.  Which thread
    // takes a cluster does not change any bead's summation order.
#pragma omp for schedule(dynamic, 4) nowait
    for (int c = 0; c < nc; ++c) {
      alignas(64) double fx[W], fy[W], fz[W];
#if defined(__AVX512F__)
#if defined(__AVX512DQ__)
      if (P == Part::far && single)
        cluster_far_avx512_single<Periodic>(L, c, law, sp, ctx.box, fx, fy, fz);
      else
#endif
        cluster_avx512<Periodic, P>(L, c, law, sp, ctx.box, fx, fy, fz);
#else
    cluster_portable<Periodic, P>(L, c, law, sp, ctx.box, fx, fy, fz);
#endif
      for (int l = 0; l < W; ++l) {
        L.fxs[c * W + l] = fx[l];
        L.fys[c * W + l] = fy[l];
        L.fzs[c * W + l] = fz[l];
      }
    }
    team_sync();
    // To the beads in bead order (the team_sync above: every cluster is done): the
    // same single addition per bead as a scatter from the clusters, the same bits.
    const int n = static_cast<int>(L.slot.size());
#pragma omp for schedule(static) nowait
    for (int i = 0; i < n; ++i) {
      const int k = L.slot[i];
      ox[i] += L.fxs[k];
      oy[i] += L.fys[k];
      oz[i] += L.fzs[k];
    }
    team_sync();
  });
}

}  // namespace

void add_dipole_forces_clustered(const ForceContext& ctx, const DipoleLaw& law, ClusterList& list, State& s) {
  const DipoleSplit none{};
  if (ctx.box.periodic)
    clustered<true, Part::full>(ctx, law, none, list, s);
  else
    clustered<false, Part::full>(ctx, law, none, list, s);
}

void add_far_dipole_forces_clustered(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                     ClusterList& list, State& s, bool single) {
  if (ctx.box.periodic)
    clustered<true, Part::far>(ctx, law, split, list, s, single);
  else
    clustered<false, Part::far>(ctx, law, split, list, s, single);
}

double dipole_energy_clustered(const ForceContext& ctx, const DipoleLaw& law, const ClusterList& L, const State& s) {
  constexpr int W = ClusterList::width;
  double u = 0.0;
  for (int c = 0; c < L.clusters(); ++c)
    for (int q = L.offset[c]; q < L.offset[c + 1]; ++q) {
      const int j = L.order[L.jslot[q]];
      for (int l = 0; l < W; ++l) {
        const int i = L.order[c * W + l];
        if (i < 0) break;
        {
          if (j <= i) continue;  // each unordered pair once
          double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
          const double dz = s.z[j] - s.z[i];
          displacement(ctx.box, dx, dy);
          u += law.energy(dz, dx * dx + dy * dy + dz * dz);
        }
      }
    }
  return u;
}

}  // namespace magbeads::sim
