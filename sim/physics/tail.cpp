#include "sim/physics/tail.hpp"

#include "sim/physics/parallel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace magbeads::sim {

namespace {

constexpr double kPi = std::numbers::pi;

// Nodes and weights of the G-point Gauss-Legendre rule on [-1, 1] (Newton on P_G).
template <int G>
struct GaussLegendre {
  std::array<double, G> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < (G + 1) / 2; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (G + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = 0.0;
        for (int k = 1; k <= G; ++k) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
        }
        dp = G * (z * p0 - p1) / (z * z - 1.0);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = -z;
      x[G - 1 - i] = z;
      w[i] = w[G - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

const GaussLegendre<16>& rule() {
  static const GaussLegendre<16> r;
  return r;
}

// Distance from (x, y) to the edge of [0, lx] x [0, ly] along (c, s).
double edge_distance(double lx, double ly, double x, double y, double c, double s) {
  double t = INFINITY;
  if (c > 0) t = std::min(t, (lx - x) / c);
  if (c < 0) t = std::min(t, -x / c);
  if (s > 0) t = std::min(t, (ly - y) / s);
  if (s < 0) t = std::min(t, -y / s);
  return std::max(t, 0.0);
}

}  // namespace

TailIntegrals tail_integrals(double lx, double ly, double rc, double x, double y) {
  // rho_0(theta) = max(rc, edge distance) is smooth between the directions of the corners and
  // those where a wall closer than rc is exactly rc away: split there, Gauss-Legendre between.
  std::vector<double> cut = {0.0, 2.0 * kPi};
  auto add = [&](double t) {
    t = std::fmod(t, 2.0 * kPi);
    if (t < 0) t += 2.0 * kPi;
    cut.push_back(t);
  };
  add(std::atan2(-y, -x));
  add(std::atan2(-y, lx - x));
  add(std::atan2(ly - y, -x));
  add(std::atan2(ly - y, lx - x));
  const double wall[4] = {lx - x, ly - y, x, y};  // along theta = 0, pi/2, pi, 3 pi/2
  for (int k = 0; k < 4; ++k)
    if (wall[k] < rc) {
      const double half = std::acos(std::clamp(wall[k] / rc, 0.0, 1.0));
      add(k * 0.5 * kPi - half);
      add(k * 0.5 * kPi + half);
    }
  std::sort(cut.begin(), cut.end());
  const auto& g = rule();
  double ax = 0.0, ay = 0.0, mo = 0.0, po = 0.0;
  for (std::size_t q = 0; q + 1 < cut.size(); ++q) {
    const double t0 = cut[q], t1 = cut[q + 1];
    if (t1 - t0 < 1e-14) continue;
    const double mid = 0.5 * (t0 + t1), half = 0.5 * (t1 - t0);
    for (std::size_t k = 0; k < g.x.size(); ++k) {
      const double t = mid + half * g.x[k], w = half * g.w[k];
      const double c = std::cos(t), s = std::sin(t);
      const double r0 = std::max(rc, edge_distance(lx, ly, x, y, c, s));
      const double i1 = 1.0 / r0;
      ax += w * c * 0.5 * i1 * i1;
      ay += w * s * 0.5 * i1 * i1;
      mo += w * i1 * i1 * i1 / 3.0;
      po += w * i1;
    }
  }
  // The plane beyond rc: A = 0, M = 2 pi / (3 rc^3), Phi = 2 pi / rc; minus the plane outside
  // the cell (A's sign: the missing repulsion from outside pointed away from the wall).
  TailIntegrals r;
  r.ax = ax;
  r.ay = ay;
  r.m = 2.0 * kPi / (3.0 * rc * rc * rc) - mo;
  r.phi = 2.0 * kPi / rc - po;
  return r;
}

DipoleTail DipoleTail::make(const Box& box, double rc, std::size_t beads) {
  DipoleTail t;
  t.on = true;
  t.rc = rc;
  t.density = static_cast<double>(beads) / (box.lx * box.ly);
  t.periodic = box.periodic;
  if (t.periodic) return t;
  // 16 nodes per rc (bilinear error ~ (1/16)^2 / 8 of the tail's variation over rc), at
  // most 513 per side (4 MB of floats; cells of ~10^5 beads then get ~rc/10).
  auto nodes = [&](double l) { return std::clamp(static_cast<int>(std::ceil(l / (rc / 16.0))) + 1, 2, 513); };
  t.nx = nodes(box.lx);
  t.ny = nodes(box.ly);
  t.hx = box.lx / (t.nx - 1);
  t.hy = box.ly / (t.ny - 1);
  t.node.resize(static_cast<std::size_t>(t.nx) * t.ny);
#pragma omp parallel for schedule(dynamic, 4)
  for (int iy = 0; iy < t.ny; ++iy)
    for (int ix = 0; ix < t.nx; ++ix) {
      const TailIntegrals v = tail_integrals(box.lx, box.ly, rc, ix * t.hx, iy * t.hy);
      t.node[static_cast<std::size_t>(iy) * t.nx + ix] = {static_cast<float>(v.ax), static_cast<float>(v.ay),
                                                          static_cast<float>(v.m), static_cast<float>(v.phi)};
    }
  return t;
}

TailIntegrals DipoleTail::at(double x, double y) const {
  TailIntegrals r;
  if (periodic) {
    r.m = 2.0 * kPi / (3.0 * rc * rc * rc);
    r.phi = 2.0 * kPi / rc;
    return r;
  }
  const double u = std::clamp(x / hx, 0.0, nx - 1.0), v = std::clamp(y / hy, 0.0, ny - 1.0);
  const int i = std::min(static_cast<int>(u), nx - 2), j = std::min(static_cast<int>(v), ny - 2);
  const double fu = u - i, fv = v - j;
  const Node& a = node[static_cast<std::size_t>(j) * nx + i];
  const Node& b = node[static_cast<std::size_t>(j) * nx + i + 1];
  const Node& c = node[static_cast<std::size_t>(j + 1) * nx + i];
  const Node& d = node[static_cast<std::size_t>(j + 1) * nx + i + 1];
  const double wa = (1 - fu) * (1 - fv), wb = fu * (1 - fv), wc = (1 - fu) * fv, wd = fu * fv;
  r.ax = wa * a.ax + wb * b.ax + wc * c.ax + wd * d.ax;
  r.ay = wa * a.ay + wb * b.ay + wc * c.ay + wd * d.ay;
  r.m = wa * a.m + wb * b.m + wc * c.m + wd * d.m;
  r.phi = wa * a.phi + wb * b.phi + wc * c.phi + wd * d.phi;
  return r;
}

void add_dipole_tail(const ForceContext& ctx, const DipoleLaw& law, const DipoleTail& tail, const State& s, double* gx,
                     double* gy, double* gz) {
  const int n = static_cast<int>(s.size());
  team(ctx.threads, [&] {
    // Every thread sums the heights itself, in bead order: the same bits everywhere, and no
    // shared scratch (2,291 additions, less than a barrier).
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += s.z[i];
    const double z_mean = n > 0 ? sum / n : 0.0;
    const double kn = law.k * tail.density;
#pragma omp for schedule(static) nowait
    for (int i = 0; i < n; ++i) {
      const TailIntegrals v = tail.at(s.x[i], s.y[i]);
      // Eq. 2 summed over a uniform layer beyond r_c (the note in tail.hpp).
      gx[i] += kn * v.ax;
      gy[i] += kn * v.ay;
      gz[i] += 3.0 * kn * v.m * (s.z[i] - z_mean);
    }
    team_sync();
  });
}

double dipole_tail_energy(const DipoleLaw& law, const DipoleTail& tail, const State& s) {
  const std::size_t n = s.size();
  if (n == 0) return 0.0;
  double mean = 0.0, var = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += s.z[i];
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) var += (s.z[i] - mean) * (s.z[i] - mean);
  var /= static_cast<double>(n);
  double e = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const TailIntegrals v = tail.at(s.x[i], s.y[i]);
    const double dz = s.z[i] - mean;
    e += v.phi / 6.0 - 0.75 * v.m * (dz * dz + var);
  }
  return law.k * tail.density * e;
}

}  // namespace magbeads::sim
