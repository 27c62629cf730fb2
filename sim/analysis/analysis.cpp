// Structural analysis of Opsomer et al., PRE 102, 042907 (2020), Sec. III-V; see analysis.hpp.
#include "sim/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "sim/analysis/reference.hpp"
#include "sim/model/params.hpp"
#include "sim/model/state.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim {
namespace {

constexpr double pi = constants::pi;
constexpr double rad_to_deg = 180.0 / pi;

Box box_of(const Snapshot& s) { return Box{s.lx, s.ly, s.periodic}; }

// Horizontal separation r_j - r_i with minimum image on periodic sides [m].
std::array<double, 2> hsep(const Snapshot& s, const Box& box, int i, int j) {
  double dx = s.pos[j][0] - s.pos[i][0], dy = s.pos[j][1] - s.pos[i][1];
  displacement(box, dx, dy);
  return {dx, dy};
}

// Angle of v to e_x in [0, 360) deg.
double angle_deg(double x, double y) {
  double t = std::atan2(y, x) * rad_to_deg;
  if (t < 0.0) t += 360.0;
  if (t >= 360.0) t -= 360.0;
  return t;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(int i, int j) {
    i = find(i), j = find(j);
    if (i != j) parent[std::max(i, j)] = std::min(i, j);
  }
};

// Area of {0 <= X <= x, 0 <= Y <= y} inside the disc of radius r at the origin, x, y >= 0.
double quadrant_area(double x, double y, double r) {
  x = std::min(x, r), y = std::min(y, r);
  if (x * x + y * y <= r * r) return x * y;
  // Primitive of sqrt(r^2 - t^2).
  auto prim = [r](double t) {
    const double u = std::clamp(t / r, -1.0, 1.0);
    return 0.5 * (t * std::sqrt(std::max(0.0, r * r - t * t)) + r * r * std::asin(u));
  };
  const double ts = std::sqrt(std::max(0.0, r * r - y * y));  // where sqrt(r^2 - t^2) = y
  // For t < ts the chord is above y (the strip is cut at y); beyond, the arc bounds it.
  return y * ts + (prim(x) - prim(ts));
}

// Signed version: area of the signed box between 0 and (x, y), sign(x) sign(y) quadrant_area.
double signed_area(double x, double y, double r) {
  const double sx = x < 0.0 ? -1.0 : 1.0, sy = y < 0.0 ? -1.0 : 1.0;
  return sx * sy * quadrant_area(std::abs(x), std::abs(y), r);
}

// Area of the disc of radius r centred at (cx, cy) inside [x0, x1] x [y0, y1] [m^2].
double disc_rect_area(double cx, double cy, double r, double x0, double x1, double y0, double y1) {
  if (r <= 0.0) return 0.0;
  const double a0 = x0 - cx, a1 = x1 - cx, b0 = y0 - cy, b1 = y1 - cy;
  return signed_area(a1, b1, r) - signed_area(a0, b1, r) - signed_area(a1, b0, r) + signed_area(a0, b0, r);
}

// Uniform grid of the horizontal plane for the pair searches: every pair of items closer
// than `range` horizontally (minimum image on periodic sides) lies in the same or in
// neighbouring cells.  Cells are at least range (1 + 1e-6) wide, so rounding in the binning
// or in the distances never matters; along a side with fewer than 3 cells the stencil is the
// whole side (nothing missed, nothing visited twice).  Periodic sides wrap positions into
// [0, L) and the stencil around the box; closed sides clamp beads outside [0, L] into the
// edge cells (clamping keeps neighbouring positions in neighbouring cells).  A side that is
// not a positive finite length, or a range that is not positive, gets one cell; the number of
// cells is capped at about 4 per item (wider cells only add candidates).  The grid only
// proposes candidates: callers apply the brute-force test to each, in the same arithmetic.
class PlaneGrid {
 public:
  template <class Pos>  // pos(p) -> const std::array<double, 3>&, p = 0 .. count - 1
  PlaneGrid(const Box& box, double range, int count, Pos pos) : periodic_(box.periodic) {
    nx_ = cells_along(box.lx, range), ny_ = cells_along(box.ly, range);
    const double limit = 4.0 * count + 16.0;
    if (static_cast<double>(nx_) * ny_ > limit) {
      const double f = std::sqrt(limit / (static_cast<double>(nx_) * ny_));
      nx_ = std::max(1, static_cast<int>(nx_ * f)), ny_ = std::max(1, static_cast<int>(ny_ * f));
    }
    cx_.resize(count), cy_.resize(count);
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (int p = 0; p < count; ++p) {
      const auto& r = pos(p);
      cx_[p] = bin(r[0], box.lx, nx_), cy_[p] = bin(r[1], box.ly, ny_);
      ++start_[cell(cx_[p], cy_[p]) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    item_.resize(count);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int p = 0; p < count; ++p) item_[fill[cell(cx_[p], cy_[p])]++] = p;  // increasing p per cell
  }

  /// f(q) for every item q (p itself included) in the cells around item p's cell.
  template <class F>
  void for_each_near(int p, F&& f) const {
    int xs[3], ys[3];
    const int mx = stencil(cx_[p], nx_, xs), my = stencil(cy_[p], ny_, ys);
    for (int b = 0; b < my; ++b)
      for (int a = 0; a < mx; ++a) {
        const std::size_t c = cell(xs[a], ys[b]);
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(item_[k]);
      }
  }

 private:
  static int cells_along(double l, double range) {
    if (!(range > 0.0) || !(l > 0.0) || !std::isfinite(l)) return 1;
    const double n = std::floor(l / (range * (1.0 + 1e-6)));
    if (!(n >= 1.0)) return 1;
    return static_cast<int>(std::min(n, 1048576.0));
  }
  int bin(double x, double l, int n) const {
    if (n == 1) return 0;
    if (periodic_) x -= l * std::floor(x / l);
    const double k = std::floor(x * (n / l));
    if (!(k >= 0.0)) return 0;  // also NaN: such a bead passes no distance test anyway
    return k > n - 1.0 ? n - 1 : static_cast<int>(k);
  }
  // The distinct cells around cell c along a side of n cells, into out; returns how many.
  int stencil(int c, int n, int* out) const {
    if (n < 3) {
      for (int k = 0; k < n; ++k) out[k] = k;
      return n;
    }
    if (periodic_) {
      out[0] = c == 0 ? n - 1 : c - 1, out[1] = c, out[2] = c == n - 1 ? 0 : c + 1;
      return 3;
    }
    int m = 0;
    for (int k = std::max(0, c - 1); k <= std::min(n - 1, c + 1); ++k) out[m++] = k;
    return m;
  }
  std::size_t cell(int x, int y) const { return static_cast<std::size_t>(y) * nx_ + x; }

  bool periodic_;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cx_, cy_;  // per item, its cell
  std::vector<int> start_;    // CSR: items of cell c are item_[start_[c] .. start_[c + 1])
  std::vector<int> item_;
};

}  // namespace

// ---------------------------------------------------------------------------------------

Neighbours first_neighbours(const Snapshot& s, double tol) {
  Neighbours nb;
  nb.tol = tol;
  nb.cutoff = s.diameter * (1.0 + tol);
  const Box box = box_of(s);
  const int n = static_cast<int>(s.size());
  nb.adjacency.assign(n, {});
  const double c2 = nb.cutoff * nb.cutoff;
  // |r_ij| < cutoff needs a horizontal distance below it: cells of the cutoff.
  const PlaneGrid grid(
      box, nb.cutoff, n, [&](int p) -> const auto& { return s.pos[p]; });
  std::vector<int> found;
  for (int i = 0; i < n; ++i) {
    found.clear();
    grid.for_each_near(i, [&](int j) {
      if (j <= i) return;
      const auto d = hsep(s, box, i, j);
      const double dz = s.pos[j][2] - s.pos[i][2];
      if (d[0] * d[0] + d[1] * d[1] + dz * dz < c2) found.push_back(j);
    });
    std::sort(found.begin(), found.end());  // pairs in the brute-force order (i, then j)
    for (const int j : found) {
      nb.pairs.emplace_back(i, j);
      nb.adjacency[i].push_back(j);
      nb.adjacency[j].push_back(i);
    }
  }
  for (auto& a : nb.adjacency) std::sort(a.begin(), a.end());
  return nb;
}

namespace reference {

Neighbours first_neighbours(const Snapshot& s, double tol) {
  Neighbours nb;
  nb.tol = tol;
  nb.cutoff = s.diameter * (1.0 + tol);
  const Box box = box_of(s);
  const int n = static_cast<int>(s.size());
  nb.adjacency.assign(n, {});
  const double c2 = nb.cutoff * nb.cutoff;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const auto d = hsep(s, box, i, j);
      const double dz = s.pos[j][2] - s.pos[i][2];
      if (d[0] * d[0] + d[1] * d[1] + dz * dz < c2) {
        nb.pairs.emplace_back(i, j);
        nb.adjacency[i].push_back(j);
        nb.adjacency[j].push_back(i);
      }
    }
  for (auto& a : nb.adjacency) std::sort(a.begin(), a.end());
  return nb;
}

}  // namespace reference

NeighbourDistances neighbour_distances(const Snapshot& s, const Neighbours& nb, double min_dz) {
  NeighbourDistances d;
  const Box box = box_of(s);
  double sz = 0, szz = 0, sr = 0, srr = 0;
  for (const auto& [i, j] : nb.pairs) {
    const double dz = std::abs(s.pos[j][2] - s.pos[i][2]);
    if (dz < min_dz) continue;
    const auto h = hsep(s, box, i, j);
    const double dr = std::hypot(h[0], h[1]);
    sz += dz, szz += dz * dz, sr += dr, srr += dr * dr;
    ++d.pairs;
  }
  if (d.pairs == 0) return d;
  const double m = static_cast<double>(d.pairs);
  d.dz = sz / m, d.drho = sr / m;
  d.dz_std = std::sqrt(std::max(0.0, szz / m - d.dz * d.dz));
  d.drho_std = std::sqrt(std::max(0.0, srr / m - d.drho * d.drho));
  return d;
}

double eq9_dz_over_a(double h_over_a, double xi_over_a) { return h_over_a - xi_over_a - 1.0; }

double eq9_drho_over_a(double h_over_a, double xi_over_a) {
  const double dz = eq9_dz_over_a(h_over_a, xi_over_a);
  if (std::abs(dz) > 1.0) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(1.0 - dz * dz);
}

double free_triangle_dz_over_a() { return std::sqrt(3.0) / 2.0; }
double free_triangle_drho_over_a() { return 0.5; }
double triangle_threshold_h_over_a(double xi_over_a) { return xi_over_a + 1.0 + std::sqrt(3.0) / 2.0; }

// ---------------------------------------------------------------------------------------

Chains chains(const Snapshot& s, const Neighbours& nb) {
  const int n = static_cast<int>(s.size());
  UnionFind uf(n);
  for (const auto& [i, j] : nb.pairs) uf.unite(i, j);
  Chains c;
  c.id.assign(n, -1);
  std::vector<int> root_id(n, -1);
  for (int i = 0; i < n; ++i) {  // roots are the smallest bead of each component
    const int r = uf.find(i);
    if (root_id[r] < 0) {
      root_id[r] = c.count();
      c.size.push_back(0);
    }
    c.id[i] = root_id[r];
    ++c.size[c.id[i]];
  }
  if (c.size.empty()) return c;
  const double k = static_cast<double>(c.size.size());
  double s1 = 0, s2 = 0;
  for (int m : c.size) s1 += m, s2 += static_cast<double>(m) * m;
  c.mean = s1 / k;
  c.std_dev = std::sqrt(std::max(0.0, s2 / k - c.mean * c.mean));
  c.bead_mean = s2 / s1;
  return c;
}

// ---------------------------------------------------------------------------------------

namespace {

// g(rho) of one snapshot (see analysis.hpp); brute_force: every pair and every annulus area
// computed, the O(N^2) reference; otherwise the pairs from a grid of cells rho_max wide and the
// annuli of beads far from every wall taken from a table.  The same numbers either way: the
// counts are sums of 2.0 (exact in any order) and the table holds what disc_rect_area returns
// for such a bead, accumulated into area[] in the same order.
PairCorrelation pair_correlation_impl(const Snapshot& s, const PairCorrelationOptions& opt,
                                      const std::vector<int>& subset, bool brute_force) {
  if (!(opt.bin_width > 0.0) || !(opt.rho_max > 0.0))
    throw std::invalid_argument("pair_correlation: bin width and range must be positive");
  double rho_max = opt.rho_max;
  if (s.periodic) rho_max = std::min(rho_max, 0.5 * std::min(s.lx, s.ly));
  const int bins = static_cast<int>(std::floor(rho_max / opt.bin_width + 1e-9));
  PairCorrelation g;
  g.bin_width = opt.bin_width;
  g.samples = 1;
  g.rho.resize(bins);
  g.g.assign(bins, 0.0);
  g.g_std.assign(bins, 0.0);
  for (int k = 0; k < bins; ++k) g.rho[k] = (k + 0.5) * opt.bin_width;

  std::vector<int> idx = subset;
  if (idx.empty()) {
    idx.resize(s.size());
    std::iota(idx.begin(), idx.end(), 0);
  }
  const int m = static_cast<int>(idx.size());
  if (m < 2 || bins == 0) return g;

  const Box box = box_of(s);
  const double w = opt.bin_width, rmax = bins * w;
  std::vector<double> count(bins, 0.0);
  auto add_pair = [&](const std::array<double, 2>& d) {
    const double r = std::hypot(d[0], d[1]);
    if (r >= rmax) return;
    const int k = static_cast<int>(r / w);
    if (k < bins) count[k] += 2.0;  // both beads are references
  };
  if (brute_force) {
    for (int p = 0; p < m; ++p)
      for (int q = p + 1; q < m; ++q) add_pair(hsep(s, box, idx[p], idx[q]));
  } else {
    const PlaneGrid grid(
        box, rmax, m, [&](int p) -> const auto& { return s.pos[idx[p]]; });
    // dx^2 + dy^2 >= rmax^2 (1 + 1e-12) puts hypot (within an ulp) beyond rmax: no hypot needed.
    const double far2 = rmax * rmax * (1.0 + 1e-12);
    for (int p = 0; p < m; ++p)
      grid.for_each_near(p, [&](int q) {
        if (q <= p) return;
        const auto d = hsep(s, box, idx[p], idx[q]);
        if (d[0] * d[0] + d[1] * d[1] < far2) add_pair(d);
      });
  }

  // Sum over references of the area of each annulus that can hold a bead centre.
  std::vector<double> area(bins, 0.0);
  double cell_area;
  if (s.periodic) {
    cell_area = s.lx * s.ly;
    for (int k = 0; k < bins; ++k) area[k] = m * pi * (w * w) * ((k + 1.0) * (k + 1.0) - 1.0 * k * k);
  } else {
    const double r0 = 0.5 * s.diameter;
    const double x0 = r0, x1 = s.lx - r0, y0 = r0, y1 = s.ly - r0;
    if (!(x1 > x0) || !(y1 > y0)) throw std::invalid_argument("pair_correlation: cell narrower than a bead");
    cell_area = (x1 - x0) * (y1 - y0);
    // A disc of radius r whose centre is at least r inside every side: each corner term of
    // disc_rect_area clips to (r, r), whatever the distances, so it returns interior[k].
    std::vector<double> interior;
    if (!brute_force) {
      interior.resize(bins);
      const double far = 2.0 * rmax;
      for (int k = 0; k < bins; ++k) interior[k] = disc_rect_area(0.0, 0.0, (k + 1) * w, -far, far, -far, far);
    }
    for (int p = 0; p < m; ++p) {
      const double cx = s.pos[idx[p]][0], cy = s.pos[idx[p]][1];
      // The same differences disc_rect_area forms; r <= inside means every one clips (NaN: none).
      double inside = std::min({-(x0 - cx), x1 - cx, -(y0 - cy), y1 - cy});
      if (std::isnan(cx) || std::isnan(cy)) inside = -std::numeric_limits<double>::infinity();
      double inner = 0.0;
      for (int k = 0; k < bins; ++k) {
        const double r = (k + 1) * w;
        const double outer = !brute_force && r <= inside ? interior[k] : disc_rect_area(cx, cy, r, x0, x1, y0, y1);
        area[k] += outer - inner;
        inner = outer;
      }
    }
  }
  const double rho0 = (m - 1.0) / cell_area;
  for (int k = 0; k < bins; ++k) g.g[k] = area[k] > 0.0 ? count[k] / (rho0 * area[k]) : 0.0;
  return g;
}

}  // namespace

PairCorrelation pair_correlation(const Snapshot& s, const PairCorrelationOptions& opt, const std::vector<int>& subset) {
  return pair_correlation_impl(s, opt, subset, false);
}

PairCorrelation reference::pair_correlation(const Snapshot& s, const PairCorrelationOptions& opt,
                                            const std::vector<int>& subset) {
  return pair_correlation_impl(s, opt, subset, true);
}

PairCorrelation average(const std::vector<PairCorrelation>& gs) {
  if (gs.empty()) return {};
  PairCorrelation out = gs.front();
  const std::size_t bins = out.g.size();
  for (const auto& g : gs)
    if (g.g.size() != bins || g.bin_width != out.bin_width)
      throw std::invalid_argument("average: pair correlations with different bins");
  const double k = static_cast<double>(gs.size());
  out.samples = static_cast<int>(gs.size());
  for (std::size_t b = 0; b < bins; ++b) {
    double s1 = 0, s2 = 0;
    for (const auto& g : gs) s1 += g.g[b], s2 += g.g[b] * g.g[b];
    out.g[b] = s1 / k;
    out.g_std[b] = std::sqrt(std::max(0.0, s2 / k - out.g[b] * out.g[b]));
  }
  return out;
}

PairCorrelation pair_correlation(const std::vector<Snapshot>& snaps, const PairCorrelationOptions& opt) {
  std::vector<PairCorrelation> gs;
  gs.reserve(snaps.size());
  for (const auto& s : snaps) gs.push_back(pair_correlation(s, opt));
  return average(gs);
}

std::vector<int> triangle_top_beads(const Snapshot& s, const Chains& c) {
  std::vector<int> top(c.count(), -1);
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    const int k = c.id[i];
    if (c.size[k] != 3) continue;
    if (top[k] < 0 || s.pos[i][2] > s.pos[top[k]][2]) top[k] = i;
  }
  std::vector<int> out;
  for (int t : top)
    if (t >= 0) out.push_back(t);
  return out;
}

PairCorrelation top_pair_correlation(const Snapshot& s, const PairCorrelationOptions& opt, double tol) {
  const auto tops = triangle_top_beads(s, chains(s, first_neighbours(s, tol)));
  if (tops.size() < 2) {  // not enough tops: empty bins rather than "all beads"
    Snapshot none = s;
    none.pos.resize(0);
    return pair_correlation(none, opt);
  }
  return pair_correlation(s, opt, tops);
}

double peak_position(const PairCorrelation& g, double lo, double hi) {
  double best = -1.0, at = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < g.g.size(); ++k)
    if (g.rho[k] >= lo && g.rho[k] <= hi && g.g[k] > best) best = g.g[k], at = g.rho[k];
  return at;
}

// ---------------------------------------------------------------------------------------

std::vector<Triangle> upright_triangles(const Snapshot& s, const Neighbours& nb, const Chains& c, bool require_closed) {
  std::vector<std::vector<int>> members(c.count());
  for (int i = 0; i < static_cast<int>(s.size()); ++i)
    if (c.size[c.id[i]] == 3) members[c.id[i]].push_back(i);
  const Box box = box_of(s);
  auto touches = [&](int i, int j) {
    const auto& a = nb.adjacency[i];
    return std::binary_search(a.begin(), a.end(), j);
  };
  std::vector<Triangle> out;
  for (int k = 0; k < c.count(); ++k) {
    const auto& m = members[k];
    if (m.size() != 3) continue;
    int top = m[0];
    for (int i : m)
      if (s.pos[i][2] > s.pos[top][2]) top = i;
    std::array<int, 2> bot{};
    int nbot = 0;
    for (int i : m)
      if (i != top) bot[nbot++] = i;
    const double rise = s.pos[top][2] - std::max(s.pos[bot[0]][2], s.pos[bot[1]][2]);
    if (rise < 0.5 * s.diameter || !touches(top, bot[0]) || !touches(top, bot[1])) continue;
    Triangle t;
    t.top = top;
    t.bottom = bot;
    t.b = hsep(s, box, bot[0], bot[1]);
    t.closed = touches(bot[0], bot[1]);
    if (require_closed && !t.closed) continue;
    t.chain = k;
    out.push_back(t);
  }
  return out;
}

namespace {

// Every wedge among tris, pairs t0 < t1 sorted; brute_force: every pair of triangles (the
// O(M^2) reference), otherwise the pairs from a grid of cells of the neighbour cutoff.
std::vector<Wedge> wedges_impl(const Snapshot& s, const std::vector<Triangle>& tris, const WedgeOptions& opt,
                               bool brute_force) {
  std::vector<Wedge> out;
  const int m = static_cast<int>(tris.size());
  if (m < 2) return out;
  double cutoff = opt.neighbour_cutoff;
  if (!(cutoff > 0.0)) {
    const double area = s.periodic ? s.lx * s.ly : (s.lx - s.diameter) * (s.ly - s.diameter);
    const double mesh = std::sqrt(2.0 * area / (std::sqrt(3.0) * m));
    cutoff = 1.5 * mesh;
  }
  const Box box = box_of(s);
  const double cos_max = std::cos(opt.max_opening_deg / rad_to_deg);
  auto add_pair = [&](int p, int q) {
    const auto d = hsep(s, box, tris[p].top, tris[q].top);
    if (std::hypot(d[0], d[1]) >= cutoff) return;
    auto b0 = tris[p].b, b1 = tris[q].b;
    if (b0[0] * d[0] + b0[1] * d[1] < 0.0) b0 = {-b0[0], -b0[1]};  // b points to the other one
    if (b1[0] * d[0] + b1[1] * d[1] > 0.0) b1 = {-b1[0], -b1[1]};  // b' points back
    const double n0 = std::hypot(b0[0], b0[1]), n1 = std::hypot(b1[0], b1[1]);
    if (n0 == 0.0 || n1 == 0.0) return;
    const double c = std::clamp((b0[0] * b1[0] + b0[1] * b1[1]) / (n0 * n1), -1.0, 1.0);
    if (c < cos_max) return;
    Wedge w;
    w.t0 = p, w.t1 = q;
    w.b0 = b0, w.b1 = b1;
    w.opening_deg = std::acos(c) * rad_to_deg;
    w.theta_deg = angle_deg(b0[0] + b1[0], b0[1] + b1[1]);
    w.domain = domain_of_angle(w.theta_deg);
    out.push_back(w);
  };
  if (brute_force) {
    for (int p = 0; p < m; ++p)
      for (int q = p + 1; q < m; ++q) add_pair(p, q);
    return out;
  }
  const PlaneGrid grid(
      box, cutoff, m, [&](int p) -> const auto& { return s.pos[tris[p].top]; });
  std::vector<int> found;
  for (int p = 0; p < m; ++p) {
    found.clear();
    grid.for_each_near(p, [&](int q) {
      if (q > p) found.push_back(q);
    });
    std::sort(found.begin(), found.end());  // wedges in the brute-force order (t0, then t1)
    for (const int q : found) add_pair(p, q);
  }
  return out;
}

}  // namespace

std::vector<Wedge> wedges(const Snapshot& s, const std::vector<Triangle>& tris, const WedgeOptions& opt) {
  return wedges_impl(s, tris, opt, false);
}

std::vector<Wedge> reference::wedges(const Snapshot& s, const std::vector<Triangle>& tris, const WedgeOptions& opt) {
  return wedges_impl(s, tris, opt, true);
}

int domain_of_angle(double theta_deg) {
  double f = std::fmod(theta_deg, 180.0);
  if (f < 0.0) f += 180.0;
  return static_cast<int>(std::floor(f / 60.0 + 0.5)) % 3;
}

std::vector<int> domain_labels(const Snapshot& s, const std::vector<Triangle>& tris, const std::vector<Wedge>& ws) {
  std::vector<std::complex<double>> sum(tris.size(), 0.0);
  std::vector<int> seen(tris.size(), 0);
  for (const auto& w : ws) {
    const auto z = std::polar(1.0, 2.0 * w.theta_deg / rad_to_deg);
    sum[w.t0] += z, sum[w.t1] += z;
    ++seen[w.t0], ++seen[w.t1];
  }
  std::vector<int> label(s.size(), -1);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    if (!seen[t]) continue;
    const double director = 0.5 * std::arg(sum[t]) * rad_to_deg;  // (-90, 90]
    const int d = domain_of_angle(director);
    label[tris[t].top] = d;
    label[tris[t].bottom[0]] = d;
    label[tris[t].bottom[1]] = d;
  }
  return label;
}

Structure annotate(Snapshot& s, double tol, const WedgeOptions& opt) {
  Structure st;
  st.neighbours = first_neighbours(s, tol);
  st.distances = neighbour_distances(s, st.neighbours);
  st.chain = chains(s, st.neighbours);
  st.triangles = upright_triangles(s, st.neighbours, st.chain);
  st.wedge = wedges(s, st.triangles, opt);
  st.domain = domain_labels(s, st.triangles, st.wedge);
  s.fields["chain"].assign(st.chain.id.begin(), st.chain.id.end());
  s.fields["domain"].assign(st.domain.begin(), st.domain.end());
  return st;
}

// ---------------------------------------------------------------------------------------

double lid_threshold(double h, double xi) { return 0.5 * (xi + h); }

std::vector<char> lid_beads(const Snapshot& s, double xi) {
  const double above = lid_threshold(s.h, xi);
  std::vector<char> lid(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) lid[i] = s.pos[i][2] - s.z_cell > above ? 1 : 0;
  return lid;
}

std::array<int, chain_size_bins> chain_size_histogram(const Chains& c) {
  std::array<int, chain_size_bins> h{};
  for (const int m : c.size) ++h[static_cast<std::size_t>(std::clamp(m, 1, chain_size_bins) - 1)];
  return h;
}

BuckledMeasures buckled_measures(const Snapshot& s, const Neighbours& nb, const Chains& c,
                                 const std::vector<Triangle>& tris, double xi) {
  BuckledMeasures m;
  const int n = static_cast<int>(s.size());
  m.beads = n;
  const std::vector<char> lid = lid_beads(s, xi);
  // Stars: a lid bead whose >= 3 first neighbours are all off the lid; mark it and them.
  std::vector<char> in_star(s.size(), 0);
  for (int i = 0; i < n; ++i) {
    m.lid_beads += lid[i];
    if (!lid[i]) continue;
    const auto& adj = nb.adjacency[i];
    if (adj.size() < 3 || std::any_of(adj.begin(), adj.end(), [&](int j) { return lid[j] != 0; })) continue;
    ++m.stars;
    in_star[i] = 1;
    for (const int j : adj) in_star[j] = 1;
  }
  for (const char b : in_star) m.star_beads += b;
  m.upright_triangles = static_cast<int>(tris.size());
  m.chain_sizes = chain_size_histogram(c);
  for (const int k : c.size)
    if (k >= chain_size_bins) m.long_chain_beads += k;
  if (n > 0) {
    m.lid_fraction = static_cast<double>(m.lid_beads) / n;
    m.star_bead_fraction = static_cast<double>(m.star_beads) / n;
    m.upright_fraction = 3.0 * m.upright_triangles / n;
  }
  return m;
}

std::vector<double> smooth_g(const PairCorrelation& g, double half_width) {
  const int bins = static_cast<int>(g.g.size());
  const int h = g.bin_width > 0.0 ? static_cast<int>(std::floor(half_width / g.bin_width + 1e-9)) : 0;
  std::vector<double> out(g.g.size(), 0.0);
  for (int k = 0; k < bins; ++k) {
    double sum = 0.0, wsum = 0.0;
    for (int j = std::max(0, k - h); j <= std::min(bins - 1, k + h); ++j) {
      const double w = h + 1.0 - std::abs(j - k);  // h + 1 at the centre, 1 at +-h
      sum += w * g.g[j], wsum += w;
    }
    out[k] = sum / wsum;
  }
  return out;
}

GPeaks g_peaks(const PairCorrelation& g, double drho, const PeakOptions& opt) {
  GPeaks p;
  if (drho > 0.0) p.drho = drho;
  const int bins = static_cast<int>(g.g.size());
  if (bins < 3 || g.samples == 0) return p;
  const std::vector<double> sg = smooth_g(g, opt.smooth_half_width);
  // A local maximum: higher than the bin before it, and the curve falls after it (at once, or
  // after a plateau of equal bins; a plateau that runs to the end of the range is none).
  auto local_max = [&](int k) {
    if (k == 0 || !(sg[k] > sg[k - 1])) return false;
    int j = k + 1;
    while (j < bins && sg[j] == sg[k]) ++j;
    return j < bins && sg[j] < sg[k];
  };
  // The highest local maximum with lo <= rho <= hi (lo exclusive with open_lo) that passes
  // `keep`; -1 when none.  A tie keeps the first.
  auto highest = [&](double lo, double hi, bool open_lo, auto keep) {
    int best = -1;
    for (int k = 0; k < bins; ++k) {
      const double r = g.rho[k];
      if (r < lo || (open_lo && r <= lo) || r > hi || !local_max(k) || !keep(k)) continue;
      if (best < 0 || sg[k] > sg[best]) best = k;
    }
    return best;
  };
  const double lo1 = drho > 0.0 ? drho - opt.first_window : opt.first_lo;
  const double hi1 = drho > 0.0 ? drho + opt.first_window : opt.first_hi;
  const int k1 = highest(lo1, hi1, false, [](int) { return true; });
  if (k1 < 0) return p;
  p.rho1 = g.rho[k1], p.g1 = sg[k1];
  // Prominence of a local maximum k > k1: its height above the higher of the lowest points
  // on each side before the curve rises above it again (or reaches k1, or the range's end).
  auto prominence = [&](int k) {
    double left = sg[k], right = sg[k];
    for (int i = k - 1; i >= k1 && sg[i] <= sg[k]; --i) left = std::min(left, sg[i]);
    for (int i = k + 1; i < bins && sg[i] <= sg[k]; ++i) right = std::min(right, sg[i]);
    return sg[k] - std::max(left, right);
  };
  const int k2 = highest(p.rho1 + opt.second_gap, opt.second_max, true,
                         [&](int k) { return prominence(k) >= opt.min_prominence; });
  if (k2 < 0) return p;
  p.rho2 = g.rho[k2], p.g2 = sg[k2];
  return p;
}

}  // namespace magbeads::sim
