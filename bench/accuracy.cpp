// Error against run time for the accuracy knobs (docs/accuracy.md): the magnetic cutoff, the
// multiple-time-stepping split (far_every, near_cutoff, switch_width) and dt.
//
//   accuracy_bench forces      SETTING...   force error against the uncut direct sum
//   accuracy_bench energy      SETTING...   energy drift of a conservative system
//   accuracy_bench observables SETTING...   d_z, d_rho, N_c of a quenched patch, over seeds
//
// SETTING is "name" or "name|key=value|key=value..." (scene keys, as `magbeads run --set`).
// Each mode prints one CSV row per setting on stdout (header first).  Not a test: it
// measures; bench/accuracy.sh runs it and tools/accuracy_report.py writes docs/accuracy.md.
//
// Force error.  The paper's settings (direct sum within r_c = 10 a, every step) are compared
// with the uncut direct sum over all pairs (double).  With multiple time stepping the force
// is not applied every step, so what is compared is what the integrator applies: the
// impulse over one k-step block, along the run's own trajectory,
//   exact:  dt (F_0/2 + F_1 + ... + F_{k-1} + F_k/2)          (all pairs, every step)
//   r-RESPA: dt (N_0/2 + N_1 + ... + N_k/2) + (k dt/2)(G_0 + G_k)   (near N, far G, cut at r_c)
// and with the near part as an impulse every m steps too (magnetic.near_every = m, m | k),
//   (m dt/2)(N_0 + 2 N_m + 2 N_2m + ... + N_k) + (k dt/2)(G_0 + G_k)
// and the error is rms_i |I_i - I_i^exact| / rms_i |I_i^exact| over beads and blocks, split
// into the truncation part (cut against uncut, both every step) and the splitting part.
// For k = 1 this is the instantaneous force error of the cutoff.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/analysis/analysis.hpp"
#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/cluster.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/near.hpp"
#include "sim/physics/neighbour.hpp"
#include "sim/physics/tail.hpp"
#include "sim/physics/world.hpp"
#include "sim/run/run.hpp"

using namespace magbeads::sim;

namespace {

struct Setting {
  std::string name;
  std::vector<std::string> sets;
};

Setting parse_setting(const std::string& arg) {
  Setting s;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = arg.find('|', a);
    const std::string part = arg.substr(a, b == std::string::npos ? std::string::npos : b - a);
    if (s.name.empty())
      s.name = part;
    else if (!part.empty())
      s.sets.push_back(part);
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return s;
}

// Settings beyond the stability margins (far_every = 50) are measured too, to show why the
// margins refuse them: loaded as with --allow-unstable.
Params load(const std::string& base, const std::vector<std::string>& sets) {
  LoadOptions opt;
  opt.allow_unstable = true;
  return load_scene_text(base, "accuracy_bench", sets, opt);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- forces ------------------------------------------------------------------------------

// The paper's main case under 300 G: N = 2291 in 60 x 60 mm, h = 1.8 mm.
const char* kMainCase = "field: {b: 300 G}\nrun: {threads: 1}\n";  // one thread: the machine may be shared

struct Vec {
  std::vector<double> x, y, z;
  explicit Vec(std::size_t n = 0) : x(n, 0.0), y(n, 0.0), z(n, 0.0) {}
};

// Eq. 2 over every pair, no cutoff (the reference), serial-free: OpenMP over i.
void all_pairs(const State& s, const DipoleLaw& law, const Box& box, Vec& f) {
  const int n = static_cast<int>(s.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    double fx = 0, fy = 0, fz = 0;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
      const double dz = s.z[j] - s.z[i];
      displacement(box, dx, dy);
      double gx, gy, gz;
      law.force(dx, dy, dz, dx * dx + dy * dy + dz * dz, gx, gy, gz);
      fx -= gx;
      fy -= gy;
      fz -= gz;
    }
    f.x[i] = fx;
    f.y[i] = fy;
    f.z[i] = fz;
  }
}

void add_scaled(Vec& acc, const Vec& f, double c) {
  for (std::size_t i = 0; i < acc.x.size(); ++i) {
    acc.x[i] += c * f.x[i];
    acc.y[i] += c * f.y[i];
    acc.z[i] += c * f.z[i];
  }
}

struct Sums {
  double err2 = 0.0, ref2 = 0.0;
  void add(const Vec& a, const Vec& b) {  // a = approximation, b = reference
    for (std::size_t i = 0; i < a.x.size(); ++i) {
      const double ex = a.x[i] - b.x[i], ey = a.y[i] - b.y[i], ez = a.z[i] - b.z[i];
      err2 += ex * ex + ey * ey + ez * ez;
      ref2 += b.x[i] * b.x[i] + b.y[i] * b.y[i] + b.z[i] * b.z[i];
    }
  }
  double rel() const { return std::sqrt(err2 / ref2); }
};

int forces(const std::vector<Setting>& settings) {
  // A patterned state: the main case quenched at 300 G for 0.2 s from the random start.
  Params base = load(kMainCase, {"run.duration=1s"});
  State settled;
  {
    World w(base, make_initial_state(base));
    const StepStatus st = w.advance(20000);
    if (!st.ok()) throw std::runtime_error(st.message);
    settled = w.state();
    settled.has_reference = false;
    settled.step = 0;
    settled.t = 0.0;  // 0.2 s is 60 drive periods: the cell phase is that of t = 0
  }
  std::printf(
      "setting,cutoff_m,far_every,near_cutoff_m,switch_width_m,blocks,err_total,err_truncation,err_split,near_every\n");
  for (const Setting& st : settings) {
    const Params p = load(kMainCase, st.sets);
    const Derived d = derive(p);
    const int k = d.far_every;   // the derived k (0 = auto in the scene)
    const int m = d.near_every;  // near part every step (1) or as an impulse every m steps
    const double dt = p.run.dt;
    const Box box{p.cell.lx, p.cell.ly, p.cell.periodic};
    const DipoleLaw cut = DipoleLaw::make(0.03, d.moment_per_tesla, p.magnetic.cutoff);
    const DipoleLaw uncut = DipoleLaw::make(0.03, d.moment_per_tesla, INFINITY);
    const DipoleSplit split = DipoleSplit::make(p.magnetic.near_cutoff, p.magnetic.switch_width);
    ForceContext ctx{&p, &d, box, 1};
    const DipoleTail tail = p.magnetic.tail == MagneticParams::Tail::mean_field
                                ? DipoleTail::make(box, p.magnetic.cutoff, settled.size())
                                : DipoleTail{};
    World w(p, settled);
    Sums total, trunc, splitting;
    const int blocks = std::max(2, 240 / k);  // about 240 steps of trajectory per setting
    const std::size_t n = settled.size();
    for (int b = 0; b < blocks; ++b) {
      Vec i_ref(n), i_cut(n), i_mts(n);
      for (int q = 0; q <= k; ++q) {
        const State& s = w.state();
        Vec fr(n), fc(n), ff(n), fn(n);
        all_pairs(s, uncut, box, fr);
        ClusterList cl;
        cl.cutoff = p.magnetic.cutoff + p.neighbour.skin;
        build_clusters(s, box, cl, 1);
        State tmp = s;
        std::fill(tmp.fx.begin(), tmp.fx.end(), 0.0);
        std::fill(tmp.fy.begin(), tmp.fy.end(), 0.0);
        std::fill(tmp.fz.begin(), tmp.fz.end(), 0.0);
        add_dipole_forces_clustered(ctx, cut, cl, tmp);
        // The run's cut sum includes the mean-field tail beyond r_c when magnetic.tail has it.
        if (tail.on) add_dipole_tail(ctx, cut, tail, s, tmp.fx.data(), tmp.fy.data(), tmp.fz.data());
        fc.x = tmp.fx;
        fc.y = tmp.fy;
        fc.z = tmp.fz;
        if (k > 1) {
          tmp.ffx.assign(n, 0.0);
          tmp.ffy.assign(n, 0.0);
          tmp.ffz.assign(n, 0.0);
          // The far part as the run computes it (at magnetic.far_precision).
          add_far_dipole_forces_clustered(ctx, cut, split, cl, tmp,
                                          p.magnetic.far_precision == MagneticParams::Precision::single);
          if (tail.on) add_dipole_tail(ctx, cut, tail, s, tmp.ffx.data(), tmp.ffy.data(), tmp.ffz.data());
          ff.x = tmp.ffx;
          ff.y = tmp.ffy;
          ff.z = tmp.ffz;
          // The near part as the run computes it (its list kernel, at magnetic.precision).
          NeighbourList nl;
          nl.half = false;
          nl.cutoff = split.r_out + p.neighbour.skin;
          build_list(s, box, nl, 1);
          State tn = s;
          std::fill(tn.fx.begin(), tn.fx.end(), 0.0);
          std::fill(tn.fy.begin(), tn.fy.end(), 0.0);
          std::fill(tn.fz.begin(), tn.fz.end(), 0.0);
          add_near_dipole_forces_listed(ctx, cut, split, nl, tn,
                                        p.magnetic.precision == MagneticParams::Precision::single);
          fn.x = tn.fx;
          fn.y = tn.fy;
          fn.z = tn.fz;
        } else {
          fn = fc;
        }
        const double wq = (q == 0 || q == k) ? 0.5 * dt : dt;  // trapezoid weights of the k steps
        add_scaled(i_ref, fr, wq);
        add_scaled(i_cut, fc, wq);
        // r-RESPA: near part every step (or m dt / 2 at both ends of each m-step near block),
        // far part k dt / 2 at both ends of the block.
        if (m == 1)
          add_scaled(i_mts, fn, wq);
        else if (q % m == 0)
          add_scaled(i_mts, fn, (q == 0 || q == k ? 0.5 : 1.0) * m * dt);
        if (q == 0 || q == k) add_scaled(i_mts, ff, 0.5 * k * dt);
        if (q < k) {
          const StepStatus ss = w.step();
          if (!ss.ok()) throw std::runtime_error(st.name + ": " + ss.message);  // not expected in ~60 steps
        }
      }
      total.add(i_mts, i_ref);
      trunc.add(i_cut, i_ref);
      splitting.add(i_mts, i_cut);
      splitting.ref2 = total.ref2;
    }
    std::printf("%s,%g,%d,%g,%g,%d,%.4e,%.4e,%.4e,%d\n", st.name.c_str(), p.magnetic.cutoff, k, p.magnetic.near_cutoff,
                p.magnetic.switch_width, blocks, total.rel(), trunc.rel(), k > 1 ? splitting.rel() : 0.0, m);
    std::fflush(stdout);
  }
  return 0;
}

// ---- energy ------------------------------------------------------------------------------

// Conservative: e = 1, mu = 0, no drive, no gravity, flat floor; periodic 40 x 40 mm patch at
// phi = 0.5 (1019 beads) under 300 G, random velocities of 0.1 m/s rms per component; the
// overlap stop is raised to a/2 (undamped impacts overlap more; energy is what is measured).
const char* kConservative =
    "cell: {lx: 40 mm, ly: 40 mm, h: 1.8 mm, periodic: true, gamma: 0}\n"
    "contact: {e_bead: 1, e_floor: 1, e_lid: 1, e_side: 1, mu: 0, floor_tilt_max: 0}\n"
    "run: {gravity: 0, seed: 3, threads: 1}\n"
    "output: {max_overlap: 0.5}\n"
    "init: {n: 1019, speed: 0.1}\n"
    "field: {b: 300 G}\n";

int energy(const std::vector<Setting>& settings) {
  std::printf("setting,steps,ke0_J,max_abs_dE_over_ke0,final_dE_over_ke0,wall_s,status\n");
  std::fflush(stdout);
  for (const Setting& st : settings) {
    const Params p = load(kConservative, st.sets);
    World w(p, make_initial_state(p));
    const double e0 = w.energies().total(), ke0 = w.energies().translational;
    const double duration = std::getenv("ENERGY_DURATION") ? std::atof(std::getenv("ENERGY_DURATION")) : 0.1;  // s
    const long steps = std::lround(duration / p.run.dt);
    const long every = std::lround(1e-3 / p.run.dt);  // sample each ms (a block boundary for k | 100)
    double worst = 0.0, last = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    std::string failed;
    for (long s = 1; s <= steps && failed.empty(); ++s) {
      const StepStatus ss = w.step();
      if (!ss.ok()) {
        failed = ss.message;  // reported in the row: a setting that blows up is a result too
        break;
      }
      if (s % every == 0) {
        last = (w.energies().total() - e0) / ke0;
        worst = std::max(worst, std::abs(last));
      }
    }
    if (!failed.empty()) std::fprintf(stderr, "accuracy_bench energy %s: %s\n", st.name.c_str(), failed.c_str());
    std::printf("%s,%ld,%.4e,%.4e,%.4e,%.2f,%s\n", st.name.c_str(), steps, ke0, worst, last, seconds_since(t0),
                failed.empty() ? "ok" : "failed");
    std::fflush(stdout);
  }
  return 0;
}

// ---- observables -------------------------------------------------------------------------

// A 30 x 30 mm patch of the main case (573 beads, phi = 0.5, h = 1.8 mm) quenched at 300 G.
const char* kPatch = "cell: {lx: 30 mm, ly: 30 mm}\ninit: {n: 573}\nfield: {b: 300 G}\nrun: {threads: 1}\n";

int observables(const std::vector<Setting>& settings, int seeds, double duration) {
  std::fflush(stdout);
  std::printf("setting,seeds,duration_s,dz_over_a,dz_sem,drho_over_a,drho_sem,nc,nc_sem,wall_s_per_run\n");
  for (const Setting& st : settings) {
    std::vector<double> dz, drho, nc;
    double wall = 0.0;
    for (int seed = 1; seed <= seeds; ++seed) {
      std::vector<std::string> sets = st.sets;
      sets.push_back("run.seed=" + std::to_string(seed));
      const Params p = load(kPatch, sets);
      World w(p, make_initial_state(p));
      const auto t0 = std::chrono::steady_clock::now();
      const StepStatus ss = w.advance(std::lround(duration / p.run.dt));
      wall += seconds_since(t0);
      if (!ss.ok()) {
        std::fprintf(stderr, "accuracy_bench observables %s seed %d: %s\n", st.name.c_str(), seed, ss.message.c_str());
        continue;
      }
      const Snapshot snap = take_snapshot(w, false);
      const Neighbours nb = first_neighbours(snap);
      const NeighbourDistances nd = neighbour_distances(snap, nb);
      dz.push_back(nd.dz / p.bead.diameter);
      drho.push_back(nd.drho / p.bead.diameter);
      nc.push_back(chains(snap, nb).mean);
    }
    auto mean_sem = [](const std::vector<double>& v, double& m, double& e) {
      m = 0.0;
      for (double x : v) m += x;
      m /= static_cast<double>(v.size());
      double s2 = 0.0;
      for (double x : v) s2 += (x - m) * (x - m);
      e = v.size() > 1 ? std::sqrt(s2 / static_cast<double>(v.size() - 1) / static_cast<double>(v.size())) : 0.0;
    };
    if (dz.empty()) {
      std::printf("%s,0,%g,,,,,,,\n", st.name.c_str(), duration);
      continue;
    }
    double a, ae, b, be, c, ce;
    mean_sem(dz, a, ae);
    mean_sem(drho, b, be);
    mean_sem(nc, c, ce);
    std::printf("%s,%d,%g,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.2f\n", st.name.c_str(), seeds, duration, a, ae, b, be, c, ce,
                wall / seeds);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: accuracy_bench forces|energy|observables SETTING...\n");
    return 2;
  }
  const std::string mode = argv[1];
  std::vector<Setting> settings;
  for (int i = 2; i < argc; ++i) settings.push_back(parse_setting(argv[i]));
  try {
    if (mode == "forces") return forces(settings);
    if (mode == "energy") return energy(settings);
    if (mode == "observables") {
      const int seeds = std::getenv("SEEDS") ? std::atoi(std::getenv("SEEDS")) : 4;
      const double duration = std::getenv("DURATION") ? std::atof(std::getenv("DURATION")) : 0.4;
      return observables(settings, seeds, duration);
    }
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "accuracy_bench: %s\n", e.what());
    return 3;
  }
  std::fprintf(stderr, "accuracy_bench: unknown mode %s\n", mode.c_str());
  return 2;
}
