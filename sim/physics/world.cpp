#include "sim/physics/world.hpp"

#include "sim/physics/near.hpp"
#include "sim/physics/parallel.hpp"
#include "sim/physics/stability.hpp"
#include "sim/physics/tail.hpp"

#include <cmath>
#include <sstream>

#ifdef MAGBEADS_HAVE_OPENMP
#include <omp.h>
#endif

namespace magbeads::sim {

int resolved_threads(int requested, std::size_t beads) {
#ifdef MAGBEADS_HAVE_OPENMP
  // run.threads = 0 picks every core, except for small systems where a thread
  // barrier costs more than the work it shares.  Results do not depend on it.
  return requested > 0 ? requested : beads < 500 ? 1 : omp_get_max_threads();
#else
  (void)requested;
  (void)beads;
  return 1;
#endif
}

World::World(const Model& p, State s) : p_(p), d_(derive(p)), s_(std::move(s)), ke_bound_(kinetic_energy_bound(p)) {
  // A state handed in with faster beads than the drive explains (a test, a file) raises
  // the bound to 100 times its own largest kinetic energy.
  for (std::size_t i = 0; i < s_.size(); ++i)
    ke_bound_ =
        std::max(ke_bound_, 50.0 * (d_.mass * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i]) +
                                    d_.inertia * (s_.wx[i] * s_.wx[i] + s_.wy[i] * s_.wy[i] + s_.wz[i] * s_.wz[i])));
  ctx_.p = &p_;
  ctx_.d = &d_;
  ctx_.box = Box{p_.cell.lx, p_.cell.ly, p_.cell.periodic};
  ctx_.threads = resolved_threads(p_.run.threads, s_.size());
  const double skin = p_.neighbour.skin;
  far_every_ = d_.far_every;
  if (far_every_ > 1) split_ = DipoleSplit::make(p_.magnetic.near_cutoff, p_.magnetic.switch_width);
  near_every_ = d_.near_every;
  if (d_.magnetic_on && p_.magnetic.tail == MagneticParams::Tail::mean_field)
    tail_ = DipoleTail::make(ctx_.box, p_.magnetic.cutoff, s_.size());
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
  pair_tally_.reset(s_.size());
  wall_tally_.reset(s_.size());
  tally_parts_.resize((s_.size() + TallyPart::beads - 1) / TallyPart::beads);
  step_parts_.assign(static_cast<std::size_t>(ctx_.threads), KickCheck{});
  moved_parts_.assign(static_cast<std::size_t>(ctx_.threads), MovedPart{0});
  balance_.reset(ctx_.threads);
  contact_.half = false;
  contact_.cutoff = p_.bead.diameter + skin;
  near_.half = false;
  near_.cutoff = split_.r_out + skin;
  far_own_skin_ = far_every_ > 1 && d_.magnetic_on;
  magnetic_.cutoff = p_.magnetic.cutoff + (far_own_skin_ ? d_.far_skin : skin);
  // The beads are renumbered at the dipole list's builds (neighbour.sort): rebuild() below,
  // or, for a state taken from a running World, here, from the positions of that list's last
  // build, which fixed the running World's order (a pure function of them and the ids).
  if (p_.neighbour.sort && s_.size() > 0) {
    id_.resize(s_.size());
    for (std::size_t i = 0; i < id_.size(); ++i) id_[i] = static_cast<std::int32_t>(i);
  }
  if (s_.has_reference && s_.ref_x.size() == s_.size()) {
    if (!id_.empty()) {
      State at;
      const bool own = far_own_skin_ && s_.far_ref_x.size() == s_.size();
      at.x = own ? s_.far_ref_x : s_.ref_x;
      at.y = own ? s_.far_ref_y : s_.ref_y;
      renumber(at);
    }
    // Rebuild the lists exactly as they were: from the last builds' positions (the far list's
    // own, where it has them).  The state's forces are kept, not re-evaluated: they were
    // computed with the mid-step velocities, which the state no longer holds.  stats() stays
    // empty until the next step.
    State at;
    at.z = s_.z;
    if (far_own_skin_) {
      if (s_.far_ref_x.size() != s_.size()) {
        s_.far_ref_x = s_.ref_x;
        s_.far_ref_y = s_.ref_y;
      }
      at.x = s_.far_ref_x;
      at.y = s_.far_ref_y;
      build_clusters(at, ctx_.box, magnetic_, ctx_.threads);
    }
    at.x = s_.ref_x;
    at.y = s_.ref_y;
    build_lists(at, !far_own_skin_);
    ++rebuilds_;
    ++far_rebuilds_;
    if (near_missing) evaluate_near();
  } else {
    refresh();
  }
}

void World::refresh() {
  take_edits();
  view_current_ = false;
  rebuild();
  evaluate_forces();
  combine_tally_parts(tally_parts_, stats_);
  stats_.max_overlap_bead = id_of(stats_.max_overlap_bead);
  evaluate_near();
  evaluate_far();
  if (view_edited_) sync_view();
}

const State& World::state() const {
  if (id_.empty()) return s_;
  if (!view_current_) sync_view();
  return view_;
}

State& World::mutable_state() {
  if (id_.empty()) return s_;
  if (!view_current_) sync_view();
  view_edited_ = true;
  return view_;
}

void World::sync_view() const {
  unpermute_state(s_, id_, view_);
  view_current_ = true;
}

void World::take_edits() {
  if (view_edited_) permute_state(view_, id_, s_);
}

void World::renumber(const State& at) {
  const std::vector<std::int32_t> order = morton_order(at, ctx_.box, &id_);
  permute_state_in_place(s_, order, renumber_buf_);
  std::vector<std::int32_t> id(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) id[k] = id_[order[k]];
  id_ = std::move(id);
}

void World::rebuild(bool far) {
  // Without its own skin the dipole list is as old as the others: every rebuild is of all.
  if (!far_own_skin_) far = true;
  set_reference(s_, ctx_.box);
  // Renumbered where the dipole list is built: its clusters are then runs of consecutive beads.
  if (far && !id_.empty()) renumber(s_);
  if (far && far_own_skin_) {
    s_.far_ref_x = s_.ref_x;
    s_.far_ref_y = s_.ref_y;
    build_clusters(s_, ctx_.box, magnetic_, ctx_.threads);
  }
  build_lists(s_, far && !far_own_skin_);
  ++rebuilds_;
  far_rebuilds_ += far;
}

bool World::far_list_stale(const State& s) const {
  if (!far_own_skin_) return false;
  const double lim2 = 0.25 * d_.far_skin * d_.far_skin;
  const lanes::Sides<double> sides(ctx_.box.lx, ctx_.box.ly);
  bool stale = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    double dx = s.x[i] - s.far_ref_x[i], dy = s.y[i] - s.far_ref_y[i];
    if (ctx_.box.periodic) sides.wrap(dx, dy);
    stale |= dx * dx + dy * dy > lim2;
  }
  return stale;
}

// The contact and near lists, and (`far`) the far dipole part's cluster list; then the near
// list in the clusters' current order.
void World::build_lists(const State& at, bool far) {
  // With multiple time stepping the contact list (a + skin) is the near list (r_s + skin)
  // filtered: one grid search for both.
  if (far_every_ > 1 && near_.cutoff >= contact_.cutoff) {
    build_list(at, ctx_.box, near_, ctx_.threads, &contact_);
  } else {
    if (far_every_ > 1) build_list(at, ctx_.box, near_, ctx_.threads);
    build_list(at, ctx_.box, contact_, ctx_.threads);
  }
  index_contact_pairs(contact_, contact_pairs_, ctx_.threads);
  // With B = 0 throughout, the far-field list is never built and the dipole kernel never runs.
  if (far && d_.magnetic_on) build_clusters(at, ctx_.box, magnetic_, ctx_.threads);
  // The near list in the clusters' Morton order (the near part runs only with a field).
  if (far_every_ > 1 && d_.magnetic_on) build_near_layout(near_, magnetic_.order, near_layout_, ctx_.threads);
}

// The force passes below are written for a team (sim/physics/parallel.hpp): called from inside
// run_steps()' parallel region every thread runs them and their loops share the work; called
// from outside (refresh(), the constructor) they open a region of their own.

bool World::evaluate_forces(const FusedKick* kick) {
  const double b_now = d_.magnetic_on ? p_.field.at(s_.t) : 0.0;
  // The contacts are the last of these passes unless a dipole sum comes after them.
  const bool near_here = far_every_ > 1 && near_every_ == 1 && b_now != 0.0;
  const bool sum_here = d_.magnetic_on && far_every_ == 1 && b_now != 0.0;
  if (near_here || sum_here) kick = nullptr;
  team(ctx_.threads, [&] {
    // The wall pass sets every bead's force and torque (walls and gravity: no zeroing pass
    // before it), each thread its own share of the beads, the share every later pass of the
    // step gives it; the tallies, sized once, are overwritten for every bead by the two passes.
    add_wall_forces(ctx_, s_.t, s_, wall_tally_, /*overwrite=*/true);
    add_contact_forces(ctx_, contact_, contact_pairs_, s_, pair_tally_, kick);
    // Each thread sums the tallies of its share's blocks of beads, in bead order, and goes on;
    // the blocks are combined in block order after the region (so the statistics do not
    // depend on the thread count), by the caller: combine_tally_parts(tally_parts_, stats_).
    reduce_tally_parts(pair_tally_, wall_tally_, tally_parts_);
    if (near_here)
      add_near_dipole_forces_listed(ctx_, DipoleLaw::make(b_now, d_.moment_per_tesla, p_.magnetic.cutoff), split_,
                                    near_layout_, s_, p_.magnetic.precision == MagneticParams::Precision::single);
    if (sum_here) {
      const DipoleLaw law = DipoleLaw::make(b_now, d_.moment_per_tesla, p_.magnetic.cutoff);
      add_dipole_forces_clustered(ctx_, law, magnetic_, s_);
      if (tail_.on) add_dipole_tail(ctx_, law, tail_, s_, s_.fx.data(), s_.fy.data(), s_.fz.data());
#pragma omp master
      ++dipole_calls_;
    }
  });
  return kick != nullptr;
}

namespace {
// The forces of one part of the impulse split (the near or the far part) at one time, into its
// own arrays: zeroed, then, with a field, add() adds the part's kernel.  For a team, like the
// passes above.
template <class Add>
void part_forces(int threads, std::vector<double>& gx, std::vector<double>& gy, std::vector<double>& gz, bool field,
                 Add&& add) {
  team(threads, [&] {
    const int n = static_cast<int>(gx.size());
    double* __restrict ox = gx.data();
    double* __restrict oy = gy.data();
    double* __restrict oz = gz.data();
    const Share mine = team_share(n);
#pragma omp simd
    for (int i = mine.begin; i < mine.end; ++i) {
      ox[i] = 0.0;
      oy[i] = 0.0;
      oz[i] = 0.0;
    }
    team_sync();
    if (field) add();
  });
}
}  // namespace

void World::evaluate_far() {
  if (far_every_ == 1) return;
  const double b = p_.field.at(s_.t);
  part_forces(ctx_.threads, s_.ffx, s_.ffy, s_.ffz, b != 0.0, [&] {
    const DipoleLaw law = DipoleLaw::make(b, d_.moment_per_tesla, p_.magnetic.cutoff);
    add_far_dipole_forces_clustered(ctx_, law, split_, magnetic_, s_,
                                    p_.magnetic.far_precision == MagneticParams::Precision::single);
    if (tail_.on) add_dipole_tail(ctx_, law, tail_, s_, s_.ffx.data(), s_.ffy.data(), s_.ffz.data());
#pragma omp master
    ++dipole_calls_;
  });
}

bool World::evaluate_near(const FusedKick* kick) {
  if (near_every_ == 1) return false;
  const double b = p_.field.at(s_.t);
  // (without a field the part is zeros: no pass over the beads to take the kick)
  if (b == 0.0) kick = nullptr;
  part_forces(ctx_.threads, s_.nfx, s_.nfy, s_.nfz, b != 0.0, [&] {
    add_near_dipole_forces_listed(ctx_, DipoleLaw::make(b, d_.moment_per_tesla, p_.magnetic.cutoff), split_,
                                  near_layout_, s_, p_.magnetic.precision == MagneticParams::Precision::single,
                                  s_.nfx.data(), s_.nfy.data(), s_.nfz.data(), kick);
  });
  return kick != nullptr;
}

// The step's coefficients: the half kicks, the impulses that open and close the near and
// far blocks (0 away from block edges), and the skin check.
struct World::StepPlan {
  double dt, hm, hi;                            // dt [s], dt / 2m [s/kg], dt / 2I [s/(kg m^2)]
  double cf_open, cn_open, cf_close, cn_close;  // k dt / 2m, m dt / 2m at block edges [s/kg]
  bool open, close;                             // a near or far block opens / closes this step
  bool near_close, far_close;
  bool far_check;   // check the far list's skin (before a far evaluation)
  double lim2;      // (skin / 2)^2 [m^2]
  double lim2_far;  // (far_skin / 2)^2 [m^2]
};

World::StepPlan World::plan_for(std::int64_t step) const {
  const double dt = p_.run.dt;
  // Multiple time stepping (m divides k): a far block of k steps and a near block of m steps
  // open with half their impulse, v += G (k dt / 2) / m, and close with the other half from
  // the forces at the block's end (r-RESPA).  The coefficients are 0 away from block edges.
  const bool far_open = far_every_ > 1 && step % far_every_ == 0;
  const bool near_open = near_every_ > 1 && step % near_every_ == 0;
  const bool far_close = far_every_ > 1 && (step + 1) % far_every_ == 0;
  const bool near_close = near_every_ > 1 && (step + 1) % near_every_ == 0;
  StepPlan plan{};
  plan.dt = dt;
  plan.hm = 0.5 * dt / d_.mass;
  plan.hi = 0.5 * dt / d_.inertia;
  plan.cf_open = far_open ? 0.5 * far_every_ * dt / d_.mass : 0.0;
  plan.cn_open = near_open ? 0.5 * near_every_ * dt / d_.mass : 0.0;
  plan.cf_close = far_close ? 0.5 * far_every_ * dt / d_.mass : 0.0;
  plan.cn_close = near_close ? 0.5 * near_every_ * dt / d_.mass : 0.0;
  plan.open = far_open || near_open;
  plan.close = far_close || near_close;
  plan.near_close = near_close;
  plan.far_close = far_close;
  plan.lim2 = 0.25 * p_.neighbour.skin * p_.neighbour.skin;
  plan.far_check = far_close && far_own_skin_;
  plan.lim2_far = 0.25 * d_.far_skin * d_.far_skin;
  return plan;
}

StepStatus World::step() { return advance(1); }

// The threads' parts of the closing kick's checks, combined (in rank order).
KickCheck World::step_parts_sum() const {
  KickCheck q;
  for (const KickCheck& r : step_parts_) {
    q.poison += r.poison;
    q.ke2 = std::max(q.ke2, r.ke2);
  }
  return q;
}

// The step driver, the one for every thread count.  Each thread of the team runs a step's
// phases in this order (a run on one thread is a team of one: team() then opens no parallel
// region and team_sync() does nothing, sim/physics/parallel.hpp):
//   plan       the step's coefficients: half kicks, the impulses of the blocks that open or
//              close this step (plan_for)
//   time       t of the step's end (one thread; the drift does not read it, the forces do)
//   drift      opening impulses, half kick, drift, skin check (kick_and_drift)
//   [rebuild]  a bead left its skin: the team leaves its region, the lists are rebuilt
//              between regions, and the team comes back to the same step's forces
//   forces     forces at the new positions and time, the closing kick (forces_and_closing_kick)
//   check      the one failure predicate, failure(), on the threads' combined parts
// One parallel region serves as many steps as run without a rebuild, the phases separated
// by the team's spinning barriers: no region's fork and join a step (each a futex call or two,
// and the wake-up of the other thread, ~3 us on this project's VMs: kernel_bench's Kick
// benchmarks).  The loops split their work by team_share, balanced to the threads' speeds
// (balance_, updated every 16 steps on a team of more than one).
StepStatus World::run_steps(std::int64_t nsteps) {
  TeamBalance* const outer = detail::current_balance;
  detail::current_balance = &balance_;
  const int nt = ctx_.threads;
  std::int64_t done = 0;
  bool pending = false;  // the step `done` has drifted and waits for its forces (after a rebuild)
  StepPlan pending_plan{};
  bool failed = false;
  while (done < nsteps && !failed) {
    const std::int64_t step0 = s_.step;
    int rebuild_flags = 0;
    std::int64_t done_after = done;
    team(nt, [&] {
      const int rank = team_rank();
      std::int64_t k = done, step = step0;
      bool resume = pending;
      std::int64_t mark = nt > 1 ? TeamBalance::ticks() : 0;
      for (;;) {
        StepPlan plan;
        if (resume) {  // the step's drift and rebuild are done; s_.step already counts it
          plan = pending_plan;
        } else {
          plan = plan_for(step);
          // The step's time first (one thread; the others read it after the barrier below).
          if (rank == 0) {
            s_.step = step + 1;
            s_.t = static_cast<double>(s_.step) * p_.run.dt;  // no accumulated rounding in t
          }
          int moved = 0;
          kick_and_drift(plan, moved);
          moved_parts_[rank].moved = moved;
          team_sync();
          moved = 0;
          for (int r = 0; r < nt; ++r) moved |= moved_parts_[r].moved;
          if (moved) {  // every thread leaves; the lists are rebuilt between regions
            if (rank == 0) {
              rebuild_flags = moved;
              pending_plan = plan;
              done_after = k;
            }
            break;
          }
        }
        forces_and_closing_kick(plan);
        team_sync();
        // Every thread reads the parts and takes the same decision; thread 0 keeps the
        // statistics (only it writes them).
        ForceStats st;
        combine_tally_parts(tally_parts_, st);
        const KickCheck q = step_parts_sum();
        const bool bad = failure(q.poison == 0.0, st.max_overlap, 0.5 * q.ke2) != StepError::none;
        if (rank == 0) {
          stats_ = st;
          stats_.max_overlap_bead = id_of(st.max_overlap_bead);
        }
        ++k;
        if (!resume) ++step;
        resume = false;
        if (bad || k == nsteps) {
          if (rank == 0) {
            failed = bad;
            done_after = k;
          }
          break;
        }
        if (nt > 1 && step % 16 == 0) {  // the shares move only while no thread is in a loop
          if (rank == 0) {
            const std::int64_t now = TeamBalance::ticks();
            balance_.add_region(now - mark);
            balance_.update();
            mark = now;
          }
          team_sync();
        }
      }
      if (nt > 1 && rank == 0) balance_.add_region(TeamBalance::ticks() - mark);
    });
    done = done_after;
    pending = rebuild_flags != 0;
    if (pending) rebuild((rebuild_flags & 2) != 0);
  }
  detail::current_balance = outer;
  if (failed) {
    const KickCheck q = step_parts_sum();
    return check(q.poison == 0.0, 0.5 * q.ke2);
  }
  return {};
}

namespace {
// One loop of kick_and_drift: opening impulses (Open), half kick, drift, and the skin checks
// (Far: the far list's too); bit 1 of `moved` for the skin, bit 2 for the far skin.
struct DriftArrays {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  const double *fx, *fy, *fz, *tx, *ty, *tz, *gfx, *gfy, *gfz, *gnx, *gny, *gnz, *rx, *ry, *frx, *fry;
};
template <bool Open, bool Far>
void drift_loop(int n, const DriftArrays& a, double dt, double hm, double hi, double cf_open, double cn_open,
                double lim2, double lim2_far, const Box& box, int& moved) {
  double* __restrict x = a.x;
  double* __restrict y = a.y;
  double* __restrict z = a.z;
  double* __restrict vx = a.vx;
  double* __restrict vy = a.vy;
  double* __restrict vz = a.vz;
  double* __restrict wx = a.wx;
  double* __restrict wy = a.wy;
  double* __restrict wz = a.wz;
  const double* __restrict fx = a.fx;
  const double* __restrict fy = a.fy;
  const double* __restrict fz = a.fz;
  const double* __restrict tx = a.tx;
  const double* __restrict ty = a.ty;
  const double* __restrict tz = a.tz;
  const double* __restrict gfx = a.gfx;
  const double* __restrict gfy = a.gfy;
  const double* __restrict gfz = a.gfz;
  const double* __restrict gnx = a.gnx;
  const double* __restrict gny = a.gny;
  const double* __restrict gnz = a.gnz;
  const double* __restrict rx = a.rx;
  const double* __restrict ry = a.ry;
  const double* __restrict frx = a.frx;
  const double* __restrict fry = a.fry;
  const double lx = box.lx, ly = box.ly;
  const bool periodic = box.periodic;
  const Share mine = team_share(n);
  int m = 0;
#pragma omp simd reduction(| : m)
  for (int i = mine.begin; i < mine.end; ++i) {
    if constexpr (Open) {
      vx[i] += cf_open * gfx[i];
      vy[i] += cf_open * gfy[i];
      vz[i] += cf_open * gfz[i];
      vx[i] += cn_open * gnx[i];
      vy[i] += cn_open * gny[i];
      vz[i] += cn_open * gnz[i];
    }
    vx[i] += hm * fx[i];
    vy[i] += hm * fy[i];
    vz[i] += hm * fz[i];
    wx[i] += hi * tx[i];
    wy[i] += hi * ty[i];
    wz[i] += hi * tz[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    z[i] += dt * vz[i];
    const double dx = x[i] - rx[i], dy = y[i] - ry[i];
    m |= dx * dx + dy * dy > lim2;
    if constexpr (Far) {
      // (minimum image: the near lists' rebuilds wrap positions into the box)
      double ex = x[i] - frx[i], ey = y[i] - fry[i];
      if (periodic) {
        ex = lanes::min_image(ex, lx, 1.0 / lx);
        ey = lanes::min_image(ey, ly, 1.0 / ly);
      }
      m |= (ex * ex + ey * ey > lim2_far) << 1;
    }
  }
  // (published to the team by the barrier that run_steps() meets before it reads `moved`)
  if (m) __atomic_fetch_or(&moved, m, __ATOMIC_RELAXED);
}
}  // namespace

void World::kick_and_drift(const StepPlan& k, int& moved) {
  const int n = static_cast<int>(s_.size());
  const DriftArrays a{s_.x.data(),   s_.y.data(),     s_.z.data(),     s_.vx.data(),        s_.vy.data(),
                      s_.vz.data(),  s_.wx.data(),    s_.wy.data(),    s_.wz.data(),        s_.fx.data(),
                      s_.fy.data(),  s_.fz.data(),    s_.tx.data(),    s_.ty.data(),        s_.tz.data(),
                      s_.ffx.data(), s_.ffy.data(),   s_.ffz.data(),   s_.nfx.data(),       s_.nfy.data(),
                      s_.nfz.data(), s_.ref_x.data(), s_.ref_y.data(), s_.far_ref_x.data(), s_.far_ref_y.data()};
  // (The loops end without a barrier: run_steps() meets one before it reads `moved`.)
  // Opening impulses, half kick with the last forces, drift with the mid-step velocity; and
  // whether a bead left its skin: the Verlet lists stay valid while every bead is within
  // skin/2 (horizontally) of its position at the last build, the far list within far_skin/2.
  // The impulse arrays are read only at a block's opening (3 steps in 4 with the defaults
  // go without), the far skin only before a far evaluation.
  if (k.open && k.far_check)
    drift_loop<true, true>(n, a, k.dt, k.hm, k.hi, k.cf_open, k.cn_open, k.lim2, k.lim2_far, ctx_.box, moved);
  else if (k.open)
    drift_loop<true, false>(n, a, k.dt, k.hm, k.hi, k.cf_open, k.cn_open, k.lim2, k.lim2_far, ctx_.box, moved);
  else if (k.far_check)
    drift_loop<false, true>(n, a, k.dt, k.hm, k.hi, k.cf_open, k.cn_open, k.lim2, k.lim2_far, ctx_.box, moved);
  else
    drift_loop<false, false>(n, a, k.dt, k.hm, k.hi, k.cf_open, k.cn_open, k.lim2, k.lim2_far, ctx_.box, moved);
}

void World::forces_and_closing_kick(const StepPlan& k) {
  // The closing kick (half kick, and the blocks' closing impulses) runs inside the step's last
  // force pass where it can (sim/physics/kick.hpp): in the contact pass while no block closes (3 steps
  // in 4 with the defaults), in the near part's pass where only a near block closes; else, and
  // where those passes do not run last, in a pass of its own.  The same operations on every
  // bead either way, the same bits.  Non-finite values are caught on the way, and the largest
  // kinetic energy of a bead (times 2) comes out for the blow-up check.
  FusedKick fused;
  fused.kick.hm = k.hm;
  fused.kick.hi = k.hi;
  fused.kick.cn = k.cn_close;
  fused.kick.cf = k.cf_close;
  fused.kick.impulses = k.close;
  fused.kick.mass = d_.mass;
  fused.kick.inertia = d_.inertia;
  fused.checks = step_parts_.data();
  bool kicked = evaluate_forces(k.close ? nullptr : &fused);
  if (k.near_close) kicked = evaluate_near(k.far_close ? nullptr : &fused);
  if (k.far_close) evaluate_far();
  if (kicked) return;
  // (Without a barrier at its end, as kick_and_drift: the body of the step's second team.)
  const Share mine = team_share(static_cast<int>(s_.size()));
  KickCheck check;
  closing_kick(s_, fused.kick, mine.begin, mine.end, check);
  // Each thread's part into its own slot (read after the region: no atomics, no barrier).
  step_parts_[team_rank()] = check;
}

StepStatus World::advance(std::int64_t nsteps) {
  take_edits();
  view_current_ = false;
  const StepStatus st = run_steps(nsteps);
  if (view_edited_) sync_view();
  return st;
}

StepError World::failure(bool finite, double max_overlap, double ke_max) const {
  if (!finite) return StepError::non_finite;
  if (max_overlap > p_.max_overlap * p_.bead.diameter) return StepError::overlap;
  // Energy blow-up: no bead can hold 100 times the largest energy the drive, gravity and
  // the field could give it (kinetic_energy_bound(), sim/physics/stability.hpp).
  if (ke_bound_ > 0.0 && ke_max > ke_bound_) return StepError::energy;
  return StepError::none;
}

StepStatus World::check(bool finite, double ke_max) const {
  const std::size_t n = s_.size();
  StepStatus st;
  st.t = s_.t;
  const StepError e = failure(finite, stats_.max_overlap, ke_max);
  if (e == StepError::non_finite) {
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(s_.x[i] + s_.y[i] + s_.z[i] + s_.vx[i] + s_.vy[i] + s_.vz[i] + s_.wx[i] + s_.wy[i] +
                         s_.wz[i])) {
        st.bead = id_of(static_cast<int>(i));
        break;
      }
    std::ostringstream m;
    m << "bead " << st.bead << " has a non-finite position or velocity at t = " << s_.t << " s (step " << s_.step
      << "): the step is too large for the stiffest force; reduce run.dt"
      << " (now " << p_.run.dt << " s; contact time " << d_.contact_time_bead << " s)";
    st.error = StepError::non_finite;
    st.message = m.str();
    return st;
  }
  const double a = p_.bead.diameter;
  if (e == StepError::overlap) {
    std::ostringstream m;
    m << "bead " << stats_.max_overlap_bead << " overlaps by " << stats_.max_overlap / a << " a at t = " << s_.t
      << " s (bound output.max_overlap = " << p_.max_overlap
      << " a): the contacts are too soft for the impacts; raise contact.k_n or reduce run.dt,"
      << " or lower the drive (cell.gamma) or field";
    st.error = StepError::overlap;
    st.bead = stats_.max_overlap_bead;
    st.message = m.str();
    return st;
  }
  if (e == StepError::energy) {
    // Which bead: the step's closing kick found only the largest energy.
    std::size_t worst = 0;
    double most = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ke = d_.mass * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i]) +
                        d_.inertia * (s_.wx[i] * s_.wx[i] + s_.wy[i] * s_.wy[i] + s_.wz[i] * s_.wz[i]);
      if (ke > most) {
        most = ke;
        worst = i;
      }
    }
    const Margins mg = stability_margins(p_);
    std::ostringstream m;
    m << "bead " << id_of(static_cast<int>(worst)) << " has kinetic energy " << ke_max << " J at t = " << s_.t
      << " s (step " << s_.step << "), beyond the bound " << ke_bound_
      << " J (100 times the largest the drive, gravity and field can give"
      << " a bead; docs/stability.md): the integration has blown up; reduce run.dt (now " << p_.run.dt << " s";
    if (mg.max_stable_dt > 0) m << ", the margins allow at most " << mg.max_stable_dt << " s; try half of it";
    m << ") or raise contact.k_n if beads sink into each other";
    st.error = StepError::energy;
    st.bead = id_of(static_cast<int>(worst));
    st.message = m.str();
  }
  return st;
}

Energies World::energies() const {
  if (view_edited_) {  // edits not yet taken in: the energies of the edited state
    State edited;
    permute_state(view_, id_, edited);
    return energies_of(edited);
  }
  return energies_of(s_);
}

Energies World::energies_of(const State& s) const {
  Energies e;
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    e.translational += 0.5 * d_.mass * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    e.rotational += 0.5 * d_.inertia * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
    e.gravity += d_.mass * p_.run.gravity * s.z[i];
  }
  e.spring = stats_.spring_energy;
  if (d_.magnetic_on) {
    const double b = p_.field.at(s.t);
    const DipoleLaw law = DipoleLaw::make(b, d_.moment_per_tesla, p_.magnetic.cutoff);
    // The far list with its own skin is kept valid only for the far evaluations: between
    // them a bead may have left it, and the energy then takes a list built where it stands.
    if (far_list_stale(s)) {
      ClusterList here;
      here.cutoff = p_.magnetic.cutoff;
      build_clusters(s, ctx_.box, here, ctx_.threads);
      e.magnetic = dipole_energy_clustered(ctx_, law, here, s);
    } else {
      e.magnetic = dipole_energy_clustered(ctx_, law, magnetic_, s);
    }
    if (tail_.on) e.magnetic += dipole_tail_energy(law, tail_, s);
  }
  return e;
}

}  // namespace magbeads::sim
