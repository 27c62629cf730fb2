#include "sim/physics/neighbour.hpp"
#include "sim/physics/reference.hpp"

#include <algorithm>
#include <stdexcept>

#ifdef MAGBEADS_HAVE_OPENMP
#include <omp.h>
#endif

namespace magbeads::sim {

namespace {

// A 2-D grid of square-ish bins covering [0, Lx) x [0, Ly).
struct Grid {
  int nx = 1, ny = 1;
  double cx = 1.0, cy = 1.0;        // bin size [m]
  std::vector<std::int32_t> start;  // nx*ny + 1 bin starts into order
  std::vector<std::int32_t> order;  // bead indices sorted by bin, increasing within a bin
  std::vector<double> xs, ys;       // their positions in that order [m] (read bin by bin)
  // Neighbour bins of bin b, unique and sorted, as runs r = stencil_start[b] ..
  // stencil_start[b + 1] - 1 of consecutive bins [stencil[2r], stencil[2r + 1])
  // (NeighbourList::Stencil's arrays).
  const std::int32_t* stencil_start = nullptr;
  const std::int32_t* stencil = nullptr;

  int bin_of(double x, double y, bool periodic) const {
    int ix = static_cast<int>(std::floor(x / cx));
    int iy = static_cast<int>(std::floor(y / cy));
    if (periodic) {
      ix = ((ix % nx) + nx) % nx;
      iy = ((iy % ny) + ny) % ny;
    } else {
      ix = std::clamp(ix, 0, nx - 1);
      iy = std::clamp(iy, 0, ny - 1);
    }
    return iy * nx + ix;
  }
};

Grid make_grid(const State& s, const Box& box, double cutoff, NeighbourList::Stencil& cache) {
  Grid g;
  // Bins of at least cutoff/2 on a side, searched two bins around: a tighter
  // fit to the search circle than cutoff-sized bins with a 3 x 3 stencil.
  const int reach = 2;
  const double target = cutoff / reach;
  g.nx = std::max(1, static_cast<int>(std::floor(box.lx / target)));
  g.ny = std::max(1, static_cast<int>(std::floor(box.ly / target)));
  g.nx = std::min(g.nx, 4096);
  g.ny = std::min(g.ny, 4096);
  g.cx = box.lx / g.nx;
  g.cy = box.ly / g.ny;
  const int nb = g.nx * g.ny;

  // Counting sort of beads into bins (stable: increasing index within a bin).
  const std::size_t n = s.size();
  std::vector<std::int32_t> bin(n);
  g.start.assign(nb + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    bin[i] = g.bin_of(s.x[i], s.y[i], box.periodic);
    ++g.start[bin[i] + 1];
  }
  for (int b = 0; b < nb; ++b) g.start[b + 1] += g.start[b];
  g.order.resize(n);
  std::vector<std::int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) g.order[fill[bin[i]]++] = static_cast<std::int32_t>(i);
  g.xs.resize(n);
  g.ys.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    g.xs[k] = s.x[g.order[k]];
    g.ys[k] = s.y[g.order[k]];
  }

  // Neighbour bins within `reach`, wrapped on periodic sides, de-duplicated
  // (a small periodic box wraps the stencil onto itself).  One flat array, made once for
  // these bins.
  g.stencil_start = cache.start.data();
  g.stencil = cache.bins.data();
  if (cache.nx == g.nx && cache.ny == g.ny && cache.periodic == box.periodic && !cache.start.empty()) return g;
  cache.nx = g.nx;
  cache.ny = g.ny;
  cache.periodic = box.periodic;
  cache.start.assign(nb + 1, 0);
  cache.bins.clear();
  cache.bins.reserve(static_cast<std::size_t>(nb) * (2 * reach + 1) * (2 * reach + 1));
  std::vector<std::int32_t> st;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      st.clear();
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          int jx = ix + dx, jy = iy + dy;
          if (box.periodic) {
            jx = ((jx % g.nx) + g.nx) % g.nx;
            jy = ((jy % g.ny) + g.ny) % g.ny;
          } else if (jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny) {
            continue;
          }
          st.push_back(jy * g.nx + jx);
        }
      std::sort(st.begin(), st.end());
      st.erase(std::unique(st.begin(), st.end()), st.end());
      // As runs of consecutive bins [lo, hi): their beads lie contiguous in `order`, so a
      // run is one range of candidates (5 ranges instead of 25 bins, most of them holding
      // zero or one bead), visited in the same order.
      for (std::size_t a = 0; a < st.size();) {
        std::size_t b = a + 1;
        while (b < st.size() && st[b] == st[b - 1] + 1) ++b;
        cache.bins.push_back(st[a]);
        cache.bins.push_back(st[b - 1] + 1);
        a = b;
      }
      cache.start[iy * g.nx + ix + 1] = static_cast<std::int32_t>(cache.bins.size() / 2);
    }
  g.stencil_start = cache.start.data();
  g.stencil = cache.bins.data();
  return g;
}

}  // namespace

void build_list(const State& s, const Box& box, NeighbourList& list, int threads, NeighbourList* inner) {
  if (inner && (inner->cutoff > list.cutoff || inner->half != list.half))
    throw std::invalid_argument("build_list: the inner list must be as full as the list and no longer-ranged");
  const int n = static_cast<int>(s.size());
  const double cut2 = list.cutoff * list.cutoff;
  const double in2 = inner ? inner->cutoff * inner->cutoff : -1.0;
  const Grid g = make_grid(s, box, list.cutoff, list.stencil);
  const bool half = list.half;
  // Appends the neighbours of i to buf in a fixed order (stencil bins increasing, beads
  // increasing within a bin).  Branch-free: every candidate is written and the end moves on
  // only for a neighbour (about half the candidates, in no order a branch predictor follows).
  // With an inner list its entries (the same test at the inner cutoff) go to buf2 as well:
  // the pairs of the list within the inner cutoff, in the list's order.
  auto visit = [&](int i, std::vector<std::int32_t>& buf, std::vector<std::int32_t>& buf2) {
    const double xi = s.x[i], yi = s.y[i];
    const int bi = g.bin_of(xi, yi, box.periodic);
    std::size_t most = 0;
    for (int q = g.stencil_start[bi]; q < g.stencil_start[bi + 1]; ++q)
      most += static_cast<std::size_t>(g.start[g.stencil[2 * q + 1]] - g.start[g.stencil[2 * q]]);
    const std::size_t at = buf.size(), at2 = buf2.size();
    buf.resize(at + most);
    if (inner) buf2.resize(at2 + most);
    std::int32_t* const out = buf.data() + at;
    std::int32_t* const out2 = inner ? buf2.data() + at2 : nullptr;
    std::size_t c = 0, c2 = 0;
    for (int q = g.stencil_start[bi]; q < g.stencil_start[bi + 1]; ++q)
      for (int k = g.start[g.stencil[2 * q]], e = g.start[g.stencil[2 * q + 1]]; k < e; ++k) {
        const std::int32_t j = g.order[k];
        double dx = g.xs[k] - xi, dy = g.ys[k] - yi;
        displacement(box, dx, dy);
        const double d2 = dx * dx + dy * dy;
        const bool other = half ? j > i : j != i;
        out[c] = j;
        c += static_cast<std::size_t>((d2 < cut2) & other);
        if (out2) {
          out2[c2] = j;
          c2 += static_cast<std::size_t>((d2 < in2) & other);
        }
      }
    buf.resize(at + c);
    if (inner) buf2.resize(at2 + c2);
  };
  // One visit per bead: each thread fills its own buffer for a contiguous range of rows,
  // then the buffers are joined in row order (the same list for every thread count; it
  // visited twice, to count and then to fill).
  list.offset.assign(n + 1, 0);
  if (inner) inner->offset.assign(n + 1, 0);
#pragma omp parallel num_threads(threads)
  {
#ifdef MAGBEADS_HAVE_OPENMP
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#else
    const int nt = 1, t = 0;
#endif
    const int lo = static_cast<int>(static_cast<long long>(n) * t / nt);
    const int hi = static_cast<int>(static_cast<long long>(n) * (t + 1) / nt);
    std::vector<std::int32_t> buf, buf2;
    auto per_row = [&](const NeighbourList& l) {
      return n > 0 ? (l.index.size() / static_cast<std::size_t>(n) + 4) * static_cast<std::size_t>(hi - lo) : 0;
    };
    buf.reserve(per_row(list));
    if (inner) buf2.reserve(per_row(list));  // (the inner rows are written at the outer's length first)
    for (int i = lo; i < hi; ++i) {
      const std::size_t before = buf.size(), before2 = buf2.size();
      visit(i, buf, buf2);
      list.offset[i + 1] = static_cast<std::int32_t>(buf.size() - before);
      if (inner) inner->offset[i + 1] = static_cast<std::int32_t>(buf2.size() - before2);
    }
#pragma omp barrier
#pragma omp single
    {
      for (int i = 0; i < n; ++i) list.offset[i + 1] += list.offset[i];
      list.index.resize(list.offset[n]);
      if (inner) {
        for (int i = 0; i < n; ++i) inner->offset[i + 1] += inner->offset[i];
        inner->index.resize(inner->offset[n]);
      }
    }
    std::copy(buf.begin(), buf.end(), list.index.begin() + list.offset[lo]);
    if (inner) std::copy(buf2.begin(), buf2.end(), inner->index.begin() + inner->offset[lo]);
  }
}

void filter_list(const State& s, const Box& box, const NeighbourList& from, NeighbourList& list, int threads) {
  if (list.cutoff > from.cutoff || list.half != from.half)
    throw std::invalid_argument("filter_list: the list must be as full as `from` and no longer-ranged");
  const int n = static_cast<int>(s.size());
  const double cut2 = list.cutoff * list.cutoff;
  auto keep = [&](int i, std::int32_t j) {
    double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
    displacement(box, dx, dy);
    return dx * dx + dy * dy < cut2;
  };
  list.offset.assign(n + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    int c = 0;
    for (int k = from.offset[i]; k < from.offset[i + 1]; ++k) c += keep(i, from.index[k]) ? 1 : 0;
    list.offset[i + 1] = c;
  }
  for (int i = 0; i < n; ++i) list.offset[i + 1] += list.offset[i];
  list.index.resize(list.offset[n]);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    std::int32_t* out = list.index.data() + list.offset[i];
    for (int k = from.offset[i]; k < from.offset[i + 1]; ++k)
      if (keep(i, from.index[k])) *out++ = from.index[k];
  }
}

namespace reference {

std::vector<std::pair<int, int>> brute_force_pairs(const State& s, const Box& box, double cutoff) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(s.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
      displacement(box, dx, dy);
      if (dx * dx + dy * dy < cutoff * cutoff) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace reference

bool needs_rebuild(const State& s, double skin) {
  const double lim2 = 0.25 * skin * skin;
  const std::size_t n = s.size();
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = s.x[i] - s.ref_x[i], dy = s.y[i] - s.ref_y[i];
    any |= dx * dx + dy * dy > lim2;
  }
  return any;
}

void set_reference(State& s, const Box& box) {
  const std::size_t n = s.size();
  s.has_reference = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (box.periodic) {
      s.x[i] -= box.lx * std::floor(s.x[i] / box.lx);
      s.y[i] -= box.ly * std::floor(s.y[i] / box.ly);
      if (s.x[i] >= box.lx) s.x[i] = 0.0;  // floor rounding at the edge
      if (s.y[i] >= box.ly) s.y[i] = 0.0;
    }
    s.ref_x[i] = s.x[i];
    s.ref_y[i] = s.y[i];
  }
}

}  // namespace magbeads::sim
