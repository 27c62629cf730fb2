#include "sim/world.hpp"

#include "sim/near.hpp"
#include "sim/stability.hpp"

#include <cmath>
#include <sstream>

#ifdef MAGBEADS_HAVE_OPENMP
#include <omp.h>
#endif

namespace magbeads::sim {

World::World(const Params& p, State s)
    : p_(p), d_(derive(p)), s_(std::move(s)), ke_bound_(kinetic_energy_bound(p)) {
  // A state handed in with faster beads than the drive explains (a test, a file) raises
  // the bound to 100 times its own largest kinetic energy.
  for (std::size_t i = 0; i < s_.size(); ++i)
    ke_bound_ = std::max(ke_bound_, 50.0 * (d_.mass * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i]) +
                                            d_.inertia * (s_.wx[i] * s_.wx[i] + s_.wy[i] * s_.wy[i] + s_.wz[i] * s_.wz[i])));
  ctx_.p = &p_;
  ctx_.d = &d_;
  ctx_.box = Box{p_.cell.lx, p_.cell.ly, p_.cell.periodic};
#ifdef MAGBEADS_HAVE_OPENMP
  // run.threads = 0 picks every core, except for small systems where a thread
  // barrier costs more than the work it shares.  Results do not depend on it.
  ctx_.threads = p_.run.threads > 0 ? p_.run.threads
                 : s_.size() < 500  ? 1
                                    : omp_get_max_threads();
#else
  ctx_.threads = 1;
#endif
  const double skin = p_.neighbour.skin;
  far_every_ = d_.far_every;
  if (far_every_ > 1) split_ = DipoleSplit::make(p_.magnetic.near_cutoff, p_.magnetic.switch_width);
  near_every_ = d_.near_every;
  if (s_.ffx.size() != s_.size()) {
    s_.ffx.assign(s_.size(), 0.0);
    s_.ffy.assign(s_.size(), 0.0);
    s_.ffz.assign(s_.size(), 0.0);
  }
  // A state without near forces (one of a version-2 checkpoint, made before near_every
  // existed, or handed in by a test) gets them evaluated where it stands, below.
  const bool near_missing = s_.nfx.size() != s_.size();
  if (near_missing) {
    s_.nfx.assign(s_.size(), 0.0);
    s_.nfy.assign(s_.size(), 0.0);
    s_.nfz.assign(s_.size(), 0.0);
  }
  contact_.half = false;
  contact_.cutoff = p_.bead.diameter + skin;
  near_.half = false;
  near_.cutoff = split_.r_out + skin;
  magnetic_.cutoff = p_.magnetic.cutoff + skin;
  if (s_.has_reference && s_.ref_x.size() == s_.size()) {
    // Rebuild the lists exactly as they were: from the last build's positions.  The
    // state's forces are kept, not re-evaluated: they were computed with the mid-step
    // velocities, which the state no longer holds.  stats() stays empty until the next step.
    State at;
    at.x = s_.ref_x;
    at.y = s_.ref_y;
    at.z = s_.z;
    build_lists(at);
    ++rebuilds_;
    if (near_missing) evaluate_near();
  } else {
    refresh();
  }
}

void World::refresh() {
  rebuild();
  evaluate_forces();
  evaluate_near();
  evaluate_far();
}

void World::rebuild() {
  set_reference(s_, ctx_.box);
  build_lists(s_);
  ++rebuilds_;
}

void World::build_lists(const State& at) {
  // With multiple time stepping the contact list (a + skin) is the near list (r_s + skin)
  // filtered: one grid search for both.
  if (far_every_ > 1) build_list(at, ctx_.box, near_, ctx_.threads);
  if (far_every_ > 1 && near_.cutoff >= contact_.cutoff)
    filter_list(at, ctx_.box, near_, contact_, ctx_.threads);
  else
    build_list(at, ctx_.box, contact_, ctx_.threads);
  index_contact_pairs(contact_, contact_pairs_);
  // With B = 0 throughout, the far-field list is never built and the dipole kernel never runs.
  if (d_.magnetic_on) build_clusters(at, ctx_.box, magnetic_, ctx_.threads);
  // The near list in the clusters' Morton order (the near part runs only with a field).
  if (far_every_ > 1 && d_.magnetic_on) build_near_layout(near_, magnetic_.order, near_layout_);
}

void World::evaluate_forces() {
  const std::size_t n = s_.size();
  std::fill_n(s_.fx.begin(), n, 0.0);
  std::fill_n(s_.fy.begin(), n, 0.0);
  std::fill_n(s_.fz.begin(), n, 0.0);
  std::fill_n(s_.tx.begin(), n, 0.0);
  std::fill_n(s_.ty.begin(), n, 0.0);
  std::fill_n(s_.tz.begin(), n, 0.0);
  pair_tally_.reset(n);
  wall_tally_.reset(n);
  add_wall_forces(ctx_, s_.t, s_, wall_tally_);
  add_contact_forces(ctx_, contact_, contact_pairs_, s_, pair_tally_);
  reduce_tallies(pair_tally_, wall_tally_, stats_);
  const double b_now = d_.magnetic_on ? p_.field.at(s_.t) : 0.0;
  if (far_every_ > 1 && near_every_ == 1 && b_now != 0.0)
    add_near_dipole_forces_listed(ctx_, DipoleLaw::make(b_now, d_.moment_per_tesla, p_.magnetic.cutoff), split_,
                                  near_layout_, s_, p_.magnetic.precision == MagneticParams::Precision::single);
  if (d_.magnetic_on && far_every_ == 1) {
    const double b = p_.field.at(s_.t);
    if (b != 0.0) {
      add_dipole_forces_clustered(
          ctx_, DipoleLaw::make(b, d_.moment_per_tesla, p_.magnetic.cutoff), magnetic_, s_);
      ++dipole_calls_;
    }
  }
}

void World::evaluate_far() {
  if (far_every_ == 1) return;
  const std::size_t n = s_.size();
  std::fill_n(s_.ffx.begin(), n, 0.0);
  std::fill_n(s_.ffy.begin(), n, 0.0);
  std::fill_n(s_.ffz.begin(), n, 0.0);
  const double b = p_.field.at(s_.t);
  if (b == 0.0) return;
  add_far_dipole_forces_clustered(ctx_, DipoleLaw::make(b, d_.moment_per_tesla, p_.magnetic.cutoff), split_,
                                  magnetic_, s_);
  ++dipole_calls_;
}

void World::evaluate_near() {
  if (near_every_ == 1) return;
  const std::size_t n = s_.size();
  std::fill_n(s_.nfx.begin(), n, 0.0);
  std::fill_n(s_.nfy.begin(), n, 0.0);
  std::fill_n(s_.nfz.begin(), n, 0.0);
  const double b = p_.field.at(s_.t);
  if (b == 0.0) return;
  add_near_dipole_forces_listed(ctx_, DipoleLaw::make(b, d_.moment_per_tesla, p_.magnetic.cutoff), split_,
                                near_layout_, s_, p_.magnetic.precision == MagneticParams::Precision::single,
                                s_.nfx.data(), s_.nfy.data(), s_.nfz.data());
}

void World::impulse_kick(int every, const std::vector<double>& gx, const std::vector<double>& gy,
                         const std::vector<double>& gz) {
  // Half of the impulse of a block of `every` steps: v += G (every dt / 2) / m (r-RESPA).
  const std::size_t n = s_.size();
  const double hk = 0.5 * every * p_.run.dt / d_.mass;
  double* __restrict vx = s_.vx.data(); double* __restrict vy = s_.vy.data(); double* __restrict vz = s_.vz.data();
  const double* __restrict fx = gx.data(); const double* __restrict fy = gy.data(); const double* __restrict fz = gz.data();
#pragma omp parallel for simd schedule(static) num_threads(ctx_.threads)
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += hk * fx[i]; vy[i] += hk * fy[i]; vz[i] += hk * fz[i];
  }
}

void World::far_kick() { impulse_kick(far_every_, s_.ffx, s_.ffy, s_.ffz); }
void World::near_kick() { impulse_kick(near_every_, s_.nfx, s_.nfy, s_.nfz); }

StepStatus World::step() {
  const std::size_t n = s_.size();
  const double dt = p_.run.dt;
  // 0. Opening impulses of a far block of k steps and of a near block of m steps
  // (multiple time stepping only; m divides k).
  if (far_every_ > 1 && s_.step % far_every_ == 0) far_kick();
  if (near_every_ > 1 && s_.step % near_every_ == 0) near_kick();
  const double hm = 0.5 * dt / d_.mass, hi = 0.5 * dt / d_.inertia;
  double* __restrict x = s_.x.data(); double* __restrict y = s_.y.data(); double* __restrict z = s_.z.data();
  double* __restrict vx = s_.vx.data(); double* __restrict vy = s_.vy.data(); double* __restrict vz = s_.vz.data();
  double* __restrict wx = s_.wx.data(); double* __restrict wy = s_.wy.data(); double* __restrict wz = s_.wz.data();
  const double* __restrict fx = s_.fx.data(); const double* __restrict fy = s_.fy.data(); const double* __restrict fz = s_.fz.data();
  const double* __restrict tx = s_.tx.data(); const double* __restrict ty = s_.ty.data(); const double* __restrict tz = s_.tz.data();

  // 1-2. Half kick with the last forces, then drift with the mid-step velocity.
#pragma omp parallel for simd schedule(static) num_threads(ctx_.threads)
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += hm * fx[i]; vy[i] += hm * fy[i]; vz[i] += hm * fz[i];
    wx[i] += hi * tx[i]; wy[i] += hi * ty[i]; wz[i] += hi * tz[i];
    x[i] += dt * vx[i]; y[i] += dt * vy[i]; z[i] += dt * vz[i];
  }
  ++s_.step;
  s_.t = static_cast<double>(s_.step) * dt;  // no accumulated rounding in t

  // 3. Verlet lists stay valid while every bead is within skin/2 of its reference.
  if (needs_rebuild(s_, p_.neighbour.skin)) rebuild();

  // 4. Forces at the new positions and time.
  evaluate_forces();

  // 5. Second half kick.  Non-finite values are caught on the way: x * 0 is 0 for
  // finite x and NaN for NaN or Inf, so `poison` stays 0 exactly while all is finite.
  double poison = 0.0;
#pragma omp parallel for simd schedule(static) reduction(+ : poison) num_threads(ctx_.threads)
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += hm * fx[i]; vy[i] += hm * fy[i]; vz[i] += hm * fz[i];
    wx[i] += hi * tx[i]; wy[i] += hi * ty[i]; wz[i] += hi * tz[i];
    poison += (x[i] + y[i] + z[i] + vx[i] + vy[i] + vz[i] + wx[i] + wy[i] + wz[i]) * 0.0;
  }
  // 6. Closing impulses at the end of a near block and of a far block, with the near and
  // far forces at the new positions.
  bool kicked = false;
  if (near_every_ > 1 && s_.step % near_every_ == 0) {
    evaluate_near();
    near_kick();
    kicked = true;
  }
  if (far_every_ > 1 && s_.step % far_every_ == 0) {
    evaluate_far();
    far_kick();
    kicked = true;
  }
  if (kicked)
    for (std::size_t i = 0; i < n; ++i) poison += (vx[i] + vy[i] + vz[i]) * 0.0;
  return check(poison == 0.0);
}

StepStatus World::advance(std::int64_t nsteps) {
  for (std::int64_t k = 0; k < nsteps; ++k) {
    StepStatus st = step();
    if (!st.ok()) return st;
  }
  return {};
}

StepStatus World::check(bool finite) const {
  const std::size_t n = s_.size();
  StepStatus st;
  st.t = s_.t;
  if (!finite) {
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(s_.x[i] + s_.y[i] + s_.z[i] + s_.vx[i] + s_.vy[i] + s_.vz[i] + s_.wx[i] +
                         s_.wy[i] + s_.wz[i])) {
        st.bead = static_cast<int>(i);
        break;
      }
    std::ostringstream m;
    m << "bead " << st.bead << " has a non-finite position or velocity at t = " << s_.t
      << " s (step " << s_.step << "): the step is too large for the stiffest force; reduce run.dt"
      << " (now " << p_.run.dt << " s; contact time " << d_.contact_time_bead << " s)";
    st.error = StepError::non_finite;
    st.message = m.str();
    return st;
  }
  const double a = p_.bead.diameter;
  if (stats_.max_overlap > p_.output.max_overlap * a) {
    std::ostringstream m;
    m << "bead " << stats_.max_overlap_bead << " overlaps by " << stats_.max_overlap / a
      << " a at t = " << s_.t << " s (bound output.max_overlap = " << p_.output.max_overlap
      << " a): the contacts are too soft for the impacts; raise contact.k_n or reduce run.dt,"
      << " or lower the drive (cell.gamma) or field";
    st.error = StepError::overlap;
    st.bead = stats_.max_overlap_bead;
    st.message = m.str();
    return st;
  }
  // Energy blow-up: no bead can hold 100 times the largest energy the drive, gravity and
  // the field could give it (kinetic_energy_bound(), sim/stability.hpp).
  double ke_max = 0.0;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ke = d_.mass * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i]) +
                      d_.inertia * (s_.wx[i] * s_.wx[i] + s_.wy[i] * s_.wy[i] + s_.wz[i] * s_.wz[i]);
    if (ke > ke_max) {
      ke_max = ke;
      worst = i;
    }
  }
  ke_max *= 0.5;
  if (ke_bound_ > 0.0 && ke_max > ke_bound_) {
    const Margins mg = stability_margins(p_);
    std::ostringstream m;
    m << "bead " << worst << " has kinetic energy " << ke_max << " J at t = " << s_.t << " s (step " << s_.step
      << "), beyond the bound " << ke_bound_ << " J (100 times the largest the drive, gravity and field can give"
      << " a bead; docs/stability.md): the integration has blown up; reduce run.dt (now " << p_.run.dt << " s";
    if (mg.max_stable_dt > 0) m << ", the margins allow at most " << mg.max_stable_dt << " s; try half of it";
    m << ") or raise contact.k_n if beads sink into each other";
    st.error = StepError::energy;
    st.bead = static_cast<int>(worst);
    st.message = m.str();
  }
  return st;
}

Energies World::energies() const {
  Energies e;
  const std::size_t n = s_.size();
  for (std::size_t i = 0; i < n; ++i) {
    e.translational += 0.5 * d_.mass * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i]);
    e.rotational += 0.5 * d_.inertia * (s_.wx[i] * s_.wx[i] + s_.wy[i] * s_.wy[i] + s_.wz[i] * s_.wz[i]);
    e.gravity += d_.mass * p_.run.gravity * s_.z[i];
  }
  e.spring = stats_.spring_energy;
  if (d_.magnetic_on) {
    const double b = p_.field.at(s_.t);
    e.magnetic = dipole_energy_clustered(
        ctx_, DipoleLaw::make(b, d_.moment_per_tesla, p_.magnetic.cutoff), magnetic_, s_);
  }
  return e;
}

}  // namespace magbeads::sim
