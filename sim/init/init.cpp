#include "sim/init/init.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/io/snapshot.hpp"
#include "sim/physics/forces.hpp"

namespace magbeads::sim {

namespace {

struct Gap {
  double zlo, zhi;  // range of bead centres [m], lab frame at t = 0
};

Gap gap_of(const Params& p) {
  const Derived d = derive(p);
  const double zc = cell_motion(p.cell, d, 0.0).z;
  const double R = p.bead.radius();
  return {zc + p.cell.sandpaper_thickness + R, zc + p.cell.h - R};
}

}  // namespace

namespace {

// Removes overlaps among beads [0, n) by repeated sweeps that push every
// overlapping pair apart along its axis (Gauss-Seidel, bead order, so the
// result is deterministic).  Returns false when overlaps remain after the
// sweep budget, which happens only near jamming.
bool relax_overlaps(const Params& p, const Gap& g, std::size_t n, State& s) {
  // Pairs closer than `a` count as overlapping; they are pushed apart to
  // `target`, a little farther, so that rounding cannot leave them touching.
  const double a = p.bead.diameter * (1.0 + 1e-7), a2 = a * a, R = p.bead.radius();
  const double target = p.bead.diameter * (1.0 + 1e-6);
  const bool per = p.cell.periodic;
  const Box box{p.cell.lx, p.cell.ly, per};
  const int nx = std::max(1, static_cast<int>(p.cell.lx / a));
  const int ny = std::max(1, static_cast<int>(p.cell.ly / a));
  const double cx = p.cell.lx / nx, cy = p.cell.ly / ny;
  auto clamp_bead = [&](std::size_t i) {
    if (per) {
      s.x[i] -= p.cell.lx * std::floor(s.x[i] / p.cell.lx);
      s.y[i] -= p.cell.ly * std::floor(s.y[i] / p.cell.ly);
    } else {
      s.x[i] = std::clamp(s.x[i], R, p.cell.lx - R);
      s.y[i] = std::clamp(s.y[i], R, p.cell.ly - R);
    }
    s.z[i] = std::clamp(s.z[i], g.zlo, g.zhi);
  };
  std::vector<std::vector<int>> bins(static_cast<std::size_t>(nx) * ny);
  for (int sweep = 0; sweep < 5000; ++sweep) {
    for (auto& b : bins) b.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const int ix = std::clamp(static_cast<int>(s.x[i] / cx), 0, nx - 1);
      const int iy = std::clamp(static_cast<int>(s.y[i] / cy), 0, ny - 1);
      bins[static_cast<std::size_t>(iy) * nx + ix].push_back(static_cast<int>(i));
    }
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      const int ix = std::clamp(static_cast<int>(s.x[i] / cx), 0, nx - 1);
      const int iy = std::clamp(static_cast<int>(s.y[i] / cy), 0, ny - 1);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int jx = ix + dx, jy = iy + dy;
          if (per) {
            jx = (jx + nx) % nx;
            jy = (jy + ny) % ny;
          } else if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) {
            continue;
          }
          for (const int j : bins[static_cast<std::size_t>(jy) * nx + jx]) {
            if (j <= static_cast<int>(i)) continue;
            double ddx = s.x[j] - s.x[i], ddy = s.y[j] - s.y[i];
            double ddz = s.z[j] - s.z[i];
            displacement(box, ddx, ddy);
            const double d2 = ddx * ddx + ddy * ddy + ddz * ddz;
            if (d2 >= a2) continue;
            any = true;
            double d = std::sqrt(d2);
            if (d < 1e-12 * a) {  // coincident: separate along x
              ddx = 1.0;
              ddy = ddz = 0.0;
              d = 1.0;
            }
            const double push = 0.5 * (target - std::sqrt(d2)) / d;
            s.x[i] -= push * ddx;
            s.y[i] -= push * ddy;
            s.z[i] -= push * ddz;
            s.x[j] += push * ddx;
            s.y[j] += push * ddy;
            s.z[j] += push * ddz;
            clamp_bead(i);
            clamp_bead(j);
          }
        }
    }
    if (!any) return true;
  }
  return false;
}

}  // namespace

void place_random(const Params& p, std::size_t n, State& s) {
  const double a = p.bead.diameter, R = 0.5 * a, a2 = a * a;
  const Gap g = gap_of(p);
  if (g.zhi < g.zlo) throw InitError("init: the gap h - xi is smaller than a bead");
  const bool per = p.cell.periodic;
  const double x0 = per ? 0.0 : R, x1 = per ? p.cell.lx : p.cell.lx - R;
  const double y0 = per ? 0.0 : R, y1 = per ? p.cell.ly : p.cell.ly - R;
  // Random sequential addition: bins of side >= a, so a new bead can only
  // overlap beads in the 3 x 3 x 3 neighbourhood of its bin.
  const int nx = std::max(1, static_cast<int>(p.cell.lx / a));
  const int ny = std::max(1, static_cast<int>(p.cell.ly / a));
  const int nz = std::max(1, static_cast<int>((g.zhi - g.zlo + a) / a));
  const double cx = p.cell.lx / nx, cy = p.cell.ly / ny, cz = (g.zhi - g.zlo + a) / nz;
  std::vector<std::vector<int>> bins(static_cast<std::size_t>(nx) * ny * nz);
  auto bin = [&](int ix, int iy, int iz) -> std::vector<int>& {
    return bins[(static_cast<std::size_t>(iz) * ny + iy) * nx + ix];
  };
  const Box box{p.cell.lx, p.cell.ly, per};
  // Near jamming RSA slows down without bound; after this budget the remaining
  // beads are placed anywhere and the overlaps relaxed away (relax_overlaps).
  const std::uint64_t budget = 50 * static_cast<std::uint64_t>(n) + 1000;
  std::uint64_t attempts = 0;
  std::size_t placed = 0;
  while (placed < n && attempts++ < budget) {
    const double x = x0 + (x1 - x0) * s.rng.uniform();
    const double y = y0 + (y1 - y0) * s.rng.uniform();
    const double z = g.zlo + (g.zhi - g.zlo) * s.rng.uniform();
    const int ix = std::min(nx - 1, static_cast<int>(x / cx));
    const int iy = std::min(ny - 1, static_cast<int>(y / cy));
    const int iz = std::min(nz - 1, static_cast<int>((z - g.zlo) / cz));
    bool ok = true;
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          int jx = ix + dx, jy = iy + dy;
          const int jz = iz + dz;
          if (jz < 0 || jz >= nz) continue;
          if (per) {
            jx = (jx + nx) % nx;
            jy = (jy + ny) % ny;
          } else if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) {
            continue;
          }
          for (const int j : bin(jx, jy, jz)) {
            double ddx = s.x[j] - x, ddy = s.y[j] - y;
            const double ddz = s.z[j] - z;
            displacement(box, ddx, ddy);
            if (ddx * ddx + ddy * ddy + ddz * ddz < a2) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) continue;
    s.x[placed] = x;
    s.y[placed] = y;
    s.z[placed] = z;
    bin(ix, iy, iz).push_back(static_cast<int>(placed));
    ++placed;
  }
  if (placed == n) return;
  for (std::size_t i = placed; i < n; ++i) {
    s.x[i] = x0 + (x1 - x0) * s.rng.uniform();
    s.y[i] = y0 + (y1 - y0) * s.rng.uniform();
    s.z[i] = g.zlo + (g.zhi - g.zlo) * s.rng.uniform();
  }
  if (!relax_overlaps(p, g, n, s)) {
    std::ostringstream m;
    m << "init.kind random: cannot place " << n << " beads without overlap in this cell (too close"
      << " to jamming); use fewer beads (init.n), a larger cell or a taller gap";
    throw InitError(m.str());
  }
}

void place_lattice(const Params& p, std::size_t n, State& s) {
  const double a = p.bead.diameter;
  const Gap g = gap_of(p);
  // Square lattice of nx x ny sites, spacing close to sqrt(Lx Ly / N), filled row by row.
  const double spacing = std::sqrt(p.cell.lx * p.cell.ly / static_cast<double>(n));
  const int nx = std::max(1, static_cast<int>(std::floor(p.cell.lx / spacing)));
  const int ny = static_cast<int>((n + nx - 1) / nx);
  const double sx = p.cell.lx / nx, sy = p.cell.ly / ny;
  const double jitter = 1e-3 * a;  // breaks the lattice's exact symmetry, seeded
  // Sites must stay a bead apart, and half a bead from the side walls, after jitter.
  if (std::min(sx, sy) < a + 2.0 * jitter)
    throw InitError("init.kind lattice: " + std::to_string(n) +
                    " beads do not fit on a single-layer square lattice in this cell;"
                    " use init.kind: random or fewer beads");
  for (std::size_t k = 0; k < n; ++k) {
    const int ix = static_cast<int>(k % nx), iy = static_cast<int>(k / nx);
    s.x[k] = (ix + 0.5) * sx + jitter * (s.rng.uniform() - 0.5);
    s.y[k] = (iy + 0.5) * sy + jitter * (s.rng.uniform() - 0.5);
    s.z[k] = 0.5 * (g.zlo + g.zhi);
  }
}

// Generated beads get ids in row-major order of 2 mm bins, so that beads close
// in space are close in memory: the pair loop's gathers then hit few cache lines.
void sort_spatially(const Params& p, State& s) {
  const std::size_t n = s.size();
  const double bin = 2.0 * p.bead.diameter;
  const long nx = std::max(1L, static_cast<long>(p.cell.lx / bin));
  std::vector<std::pair<long, std::size_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long ix = std::clamp(static_cast<long>(s.x[i] / bin), 0L, nx - 1);
    const long iy = std::max(0L, static_cast<long>(s.y[i] / bin));
    key[i] = {iy * nx + ix, i};
  }
  std::sort(key.begin(), key.end());
  State t = s;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = key[k].second;
    t.x[k] = s.x[i];
    t.y[k] = s.y[i];
    t.z[k] = s.z[i];
  }
  s.x.swap(t.x);
  s.y.swap(t.y);
  s.z.swap(t.z);
}

State make_initial_state(const Params& p) {
  State s;
  s.rng = Rng(p.run.seed);
  switch (p.init.kind) {
    case InitParams::Kind::random:
      s.resize(static_cast<std::size_t>(p.init.n));
      place_random(p, s.size(), s);
      break;
    case InitParams::Kind::lattice:
      s.resize(static_cast<std::size_t>(p.init.n));
      place_lattice(p, s.size(), s);
      break;
    case InitParams::Kind::idealized: {
      // Sec. V: upright triangles, top beads on the hexagonal lattice of the cell that the
      // scene loader derived from n_x, n_y, phi (validate() checks that cell and N agree).
      Snapshot snap;
      try {
        snap = idealized_triangles(p.init.n_x, p.init.n_y, p.init.phi, p.cell.h, p.run.seed, p.bead.diameter,
                                   p.cell.sandpaper_thickness);
      } catch (const std::invalid_argument& e) {
        throw InitError(std::string("init.kind idealized: ") + e.what());
      }
      if (std::fabs(snap.lx - p.cell.lx) > 1e-9 * snap.lx || std::fabs(snap.ly - p.cell.ly) > 1e-9 * snap.ly ||
          !p.cell.periodic)
        throw InitError(
            "init.kind idealized: the cell must be the lattice's, L_x = n_x s, L_y = n_y sqrt(3) s, "
            "with periodic sides (leave cell.lx, cell.ly, cell.periodic out of the scene)");
      // idealized_triangles() builds the lab frame at z_cell = 0; shift to z_cell(0).
      const double zc = cell_motion(p.cell, derive(p), 0.0).z;
      s.resize(snap.size());
      for (std::size_t i = 0; i < snap.size(); ++i) {
        s.x[i] = snap.pos[i][0];
        s.y[i] = snap.pos[i][1];
        s.z[i] = snap.pos[i][2] + zc;
      }
      break;
    }
    case InitParams::Kind::file: {
      Snapshot snap;
      try {
        snap = read_xyz(p.init.file);
      } catch (const std::exception& e) {
        throw InitError(std::string("init.file: ") + e.what());
      }
      s.resize(snap.size());
      for (std::size_t i = 0; i < snap.size(); ++i) {
        s.x[i] = snap.pos[i][0];
        s.y[i] = snap.pos[i][1];
        s.z[i] = snap.pos[i][2];
        if (!snap.vel.empty()) {
          s.vx[i] = snap.vel[i][0];
          s.vy[i] = snap.vel[i][1];
          s.vz[i] = snap.vel[i][2];
        }
        if (!snap.omega.empty()) {
          s.wx[i] = snap.omega[i][0];
          s.wy[i] = snap.omega[i][1];
          s.wz[i] = snap.omega[i][2];
        }
      }
      break;
    }
  }
  // The idealized state keeps its per-site bead order (bottom, bottom, top).
  if (p.init.kind == InitParams::Kind::random || p.init.kind == InitParams::Kind::lattice) sort_spatially(p, s);
  if (p.init.speed > 0.0)
    for (std::size_t i = 0; i < s.size(); ++i) {
      s.vx[i] = p.init.speed * s.rng.normal();
      s.vy[i] = p.init.speed * s.rng.normal();
      s.vz[i] = p.init.speed * s.rng.normal();
    }
  return s;
}

Snapshot idealized_triangles(int n_x, int n_y, double phi, double h, std::uint64_t seed, double a, double xi) {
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
      const double phi_b = 2.0 * constants::pi * rng.uniform();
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
