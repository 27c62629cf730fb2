// Structural analysis of Opsomer et al., PRE 102, 042907 (2020), Sec. III-V; see analysis.hpp.
#include "sim/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "sim/neighbour.hpp"
#include "sim/params.hpp"
#include "sim/state.hpp"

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
  return signed_area(a1, b1, r) - signed_area(a0, b1, r) - signed_area(a1, b0, r) +
         signed_area(a0, b0, r);
}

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

PairCorrelation pair_correlation(const Snapshot& s, const PairCorrelationOptions& opt,
                                 const std::vector<int>& subset) {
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
  for (int p = 0; p < m; ++p)
    for (int q = p + 1; q < m; ++q) {
      const auto d = hsep(s, box, idx[p], idx[q]);
      const double r = std::hypot(d[0], d[1]);
      if (r >= rmax) continue;
      const int k = static_cast<int>(r / w);
      if (k < bins) count[k] += 2.0;  // both beads are references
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
    for (int p = 0; p < m; ++p) {
      const double cx = s.pos[idx[p]][0], cy = s.pos[idx[p]][1];
      double inner = 0.0;
      for (int k = 0; k < bins; ++k) {
        const double outer = disc_rect_area(cx, cy, (k + 1) * w, x0, x1, y0, y1);
        area[k] += outer - inner;
        inner = outer;
      }
    }
  }
  const double rho0 = (m - 1.0) / cell_area;
  for (int k = 0; k < bins; ++k) g.g[k] = area[k] > 0.0 ? count[k] / (rho0 * area[k]) : 0.0;
  return g;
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

double eq10_mesh_over_a(double phi) { return std::sqrt(std::sqrt(3.0) * pi / (2.0 * phi)); }

double peak_position(const PairCorrelation& g, double lo, double hi) {
  double best = -1.0, at = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < g.g.size(); ++k)
    if (g.rho[k] >= lo && g.rho[k] <= hi && g.g[k] > best) best = g.g[k], at = g.rho[k];
  return at;
}

// ---------------------------------------------------------------------------------------

std::vector<Triangle> upright_triangles(const Snapshot& s, const Neighbours& nb, const Chains& c,
                                        bool require_closed) {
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

std::vector<Wedge> wedges(const Snapshot& s, const std::vector<Triangle>& tris, const WedgeOptions& opt) {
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
  for (int p = 0; p < m; ++p)
    for (int q = p + 1; q < m; ++q) {
      const auto d = hsep(s, box, tris[p].top, tris[q].top);
      if (std::hypot(d[0], d[1]) >= cutoff) continue;
      auto b0 = tris[p].b, b1 = tris[q].b;
      if (b0[0] * d[0] + b0[1] * d[1] < 0.0) b0 = {-b0[0], -b0[1]};  // b points to the other one
      if (b1[0] * d[0] + b1[1] * d[1] > 0.0) b1 = {-b1[0], -b1[1]};  // b' points back
      const double n0 = std::hypot(b0[0], b0[1]), n1 = std::hypot(b1[0], b1[1]);
      if (n0 == 0.0 || n1 == 0.0) continue;
      const double c = std::clamp((b0[0] * b1[0] + b0[1] * b1[1]) / (n0 * n1), -1.0, 1.0);
      if (c < cos_max) continue;
      Wedge w;
      w.t0 = p, w.t1 = q;
      w.b0 = b0, w.b1 = b1;
      w.opening_deg = std::acos(c) * rad_to_deg;
      w.theta_deg = angle_deg(b0[0] + b1[0], b0[1] + b1[1]);
      w.domain = domain_of_angle(w.theta_deg);
      out.push_back(w);
    }
  return out;
}

int domain_of_angle(double theta_deg) {
  double f = std::fmod(theta_deg, 180.0);
  if (f < 0.0) f += 180.0;
  return static_cast<int>(std::floor(f / 60.0 + 0.5)) % 3;
}

std::vector<int> domain_labels(const Snapshot& s, const std::vector<Triangle>& tris,
                               const std::vector<Wedge>& ws) {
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

int eq11_bead_count(int n_x, int n_y, double phi) {
  const double s = eq10_mesh_over_a(phi);
  return 3 * static_cast<int>(std::lround(4.0 * phi * n_x * n_y * std::sqrt(3.0) / (3.0 * pi) * s * s));
}

IdealizedCell idealized_cell(int n_x, int n_y, double phi, double a) {
  IdealizedCell c;
  c.s = eq10_mesh_over_a(phi) * a;
  c.lx = n_x * c.s;
  c.ly = n_y * std::sqrt(3.0) * c.s;
  c.n = eq11_bead_count(n_x, n_y, phi);
  return c;
}

Snapshot idealized_triangles(int n_x, int n_y, double phi, double h, std::uint64_t seed, double a,
                             double xi) {
  if (n_x < 1 || n_y < 1 || !(phi > 0.0))
    throw std::invalid_argument("idealized_triangles: need n_x, n_y >= 1 and phi > 0");
  const double rise = std::sqrt(3.0) / 2.0 * a;
  if (h < xi + a + rise)
    throw std::invalid_argument("idealized_triangles: h < xi + (1 + sqrt(3)/2) a, no upright triangle fits");
  const IdealizedCell c = idealized_cell(n_x, n_y, phi, a);
  Snapshot s;
  s.lx = c.lx, s.ly = c.ly, s.h = h, s.diameter = a, s.periodic = true;
  Rng rng(seed);
  const double zb = xi + 0.5 * a, zt = zb + rise;
  const double row = std::sqrt(3.0) / 2.0 * c.s;
  for (int j = 0; j < 2 * n_y; ++j)
    for (int i = 0; i < n_x; ++i) {
      const double x = (i + 0.25 + 0.5 * (j % 2)) * c.s, y = (j + 0.5) * row;
      const double phi_b = 2.0 * pi * rng.uniform();
      const double ux = 0.5 * a * std::cos(phi_b), uy = 0.5 * a * std::sin(phi_b);
      auto wrap = [](double v, double l) {
        const double w = v - l * std::floor(v / l);
        return w < l ? w : 0.0;
      };
      s.pos.push_back({wrap(x - ux, c.lx), wrap(y - uy, c.ly), zb});
      s.pos.push_back({wrap(x + ux, c.lx), wrap(y + uy, c.ly), zb});
      s.pos.push_back({x, y, zt});
    }
  return s;
}

}  // namespace magbeads::sim
