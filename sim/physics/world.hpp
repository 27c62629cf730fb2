// Design note: the time step.
//
// World owns the constant Model (with its Derived quantities), the mutable
// State and the neighbour lists, and advances them with a constant-step
// leapfrog in velocity-Verlet (kick-drift-kick) form (Sec. II A):
//   1. half kick  v += F dt / 2m, omega += T dt / 2I   (forces of the last step)
//   2. drift      x += v dt                            (v is the mid-step velocity)
//   3. rebuild the Verlet lists if a bead moved more than skin/2
//   4. forces     F(x, v, t): walls, gravity, contacts, dipoles at B(t)
//   5. half kick  with the new forces, and check the state is finite and
//      overlaps are within bounds (run by the last force pass on each block of
//      beads it has finished, where it can: sim/physics/kick.hpp).
// With multiple time stepping (magnetic.far_every = k > 1) the dipole sum is split
// (DipoleSplit) and the far part enters as an impulse (r-RESPA): at the start of
// every k-step block v += F_far k dt / 2m, then k steps as above with the near
// forces only, then F_far at the new positions and again v += F_far k dt / 2m.
// With magnetic.near_every = m > 1 the near part too enters as an impulse, the same
// way every m steps inside the far block (m divides k): three levels, with contacts,
// walls and gravity the only forces applied every step.  The mean-field tail beyond r_c
// (magnetic.tail, sim/physics/tail.hpp) belongs to the far part (to the dipole sum when k = 1).
// Between steps at a block boundary the velocities are the synchronised ones.
// Velocity-dependent forces (dashpots, friction) see the mid-step velocity, so
// their full-step impulse F dt acts between two consecutive evaluations; this
// is what makes the implicit tangential law (laws.hpp) non-reversing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/model/params.hpp"
#include "sim/model/state.hpp"
#include "sim/physics/cluster.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/kick.hpp"
#include "sim/physics/near.hpp"
#include "sim/physics/neighbour.hpp"
#include "sim/physics/parallel.hpp"
#include "sim/physics/tail.hpp"

namespace magbeads::sim {

/// Why a step failed; the message says what to change.
enum class StepError {
  none,
  non_finite,  ///< a position or velocity is NaN or Inf: reduce run.dt
  overlap,     ///< an overlap beyond output.max_overlap: stiffer contacts, smaller dt or gentler drive
  energy,      ///< a bead's kinetic energy beyond kinetic_energy_bound() (sim/physics/stability.hpp): a blow-up
};

/// The threads a World of `beads` beads steps on for run.threads = requested: requested, or
/// for 0 every core (OpenMP's count), one below 500 beads; one without OpenMP.
int resolved_threads(int requested, std::size_t beads);

/// Result of a step.
struct StepStatus {
  StepError error = StepError::none;  ///< none when the step succeeded
  int bead = -1;                      ///< the bead concerned
  double t = 0.0;                     ///< simulated time of the failure [s]
  std::string message;                ///< what happened and what to change
  bool ok() const { return error == StepError::none; }
};

/// Energy bookkeeping of a state [J].
struct Energies {
  double translational = 0.0;  ///< sum m v^2 / 2
  double rotational = 0.0;     ///< sum I omega^2 / 2
  double spring = 0.0;         ///< sum k_n delta^2 / 2 over contacts (bead-bead and wall)
  double magnetic = 0.0;       ///< dipolar pair energy within r_c, plus the mean-field tail beyond it (magnetic.tail)
  double gravity = 0.0;        ///< sum m g z
  double total() const { return translational + rotational + spring + magnetic + gravity; }
};

/// A running simulation: f(const Model&, State&).  It keeps the Model only: what a run writes
/// and measures (Params::output, analysis) stays with the run.
class World {
 public:
  /// Takes the model and a state, builds the lists and evaluates the forces.  A state
  /// taken from a running World (has_reference) keeps its list-build positions, so the
  /// new World continues exactly where the old one was.
  World(const Model& p, State s);
  World(const World&) = delete;  // holds pointers into itself (ctx_)
  World& operator=(const World&) = delete;

  /// Advances one time step.
  StepStatus step();
  /// Advances up to n steps, stopping at the first failure.
  StepStatus advance(std::int64_t n);

  const Model& model() const { return p_; }
  const Derived& derived() const { return d_; }
  /// The state with bead i the bead of id i (the order the World was given).  With
  /// neighbour.sort the World keeps its beads in its own order (internal_state()) and this is
  /// a copy made when asked for: the reference stays valid, and current, until the next call
  /// that steps, refreshes or edits the World (ask again after it).  It fills a cache, so two
  /// threads must not call it on one World at once.
  const State& state() const;
  /// Mutable access, in id order, for tests and initial-state tweaks; call refresh() after
  /// editing positions.  Once taken, every later step first takes its edits in (and state()
  /// stays current), so a reference kept from it stays usable.
  State& mutable_state();
  /// The state in the World's own bead order (neighbour.sort), the order of the lists' indices
  /// (contact_list(), near_list(), magnetic_clusters()); internal_state() bead k has id ids()[k]
  /// (ids() empty: the same order as state()).
  const State& internal_state() const { return s_; }
  const std::vector<std::int32_t>& ids() const { return id_; }
  /// Simulated time [s], steps taken and beads (without a copy of the state).
  double time() const { return s_.t; }
  std::int64_t steps() const { return s_.step; }
  std::size_t size() const { return s_.size(); }
  /// Rebuilds the lists and re-evaluates forces after the state was edited.
  void refresh();

  /// Field B(t) [T] (Eq. 1).
  double field(double t) const { return p_.field.at(t); }
  /// Cell kinematics z_cell(t), v_cell(t).
  CellMotion cell(double t) const { return cell_motion(p_.cell, d_, t); }
  /// Statistics of the last force evaluation.
  const ForceStats& stats() const { return stats_; }
  /// Energies of the current state (the dipolar part costs one extra pair pass).
  Energies energies() const;
  /// Threads the pair loop uses.
  int threads() const { return ctx_.threads; }
  /// How the step's loops split their work among the threads (adapted to their speeds); mutable
  /// for tests and benchmarks, which may fix a split (results do not depend on it).
  TeamBalance& team_balance() { return balance_; }
  /// Neighbour-list rebuilds so far.
  std::int64_t rebuilds() const { return rebuilds_; }
  /// Of them, rebuilds of the far dipole part's cluster list too (all of them unless it has
  /// its own skin, neighbour.far_skin with magnetic.far_every > 1).
  std::int64_t far_rebuilds() const { return far_rebuilds_; }
  /// Times the dipole kernel ran (0 for a scene with B = 0 throughout).
  std::int64_t dipole_calls() const { return dipole_calls_; }
  /// Verlet list of contact range (a + skin), full.
  const NeighbourList& contact_list() const { return contact_; }
  /// Cluster-pair layout of the dipole sum (r_c + skin, or r_c + far_skin with the near/far
  /// split: then valid only at far evaluations); empty when the field is never on.
  const ClusterList& magnetic_clusters() const { return magnetic_; }
  /// Verlet list of the near dipole part (r_s + skin), full; empty unless magnetic.far_every > 1.
  const NeighbourList& near_list() const { return near_; }
  const Box& box() const { return ctx_.box; }

 private:
  // Every list (`far`), or the contact and near lists only (the far one has its own skin).
  void rebuild(bool far = true);
  // Renumbers s_ along the Morton curve of its positions (neighbour.sort), id_ along with it.
  void renumber(const State& at);
  // The view's edits into s_ (after mutable_state()), and s_ into the view.
  void take_edits();
  void sync_view() const;
  Energies energies_of(const State& s) const;
  int id_of(int k) const { return id_.empty() || k < 0 ? k : id_[k]; }
  void build_lists(const State& at, bool far);
  // Whether a bead has moved more than far_skin/2 since the far list's build.
  bool far_list_stale(const State& s) const;
  // The force passes.  kick: the step's closing kick, which the step's last pass runs on its
  // blocks of beads (sim/physics/kick.hpp) if it is the last; each says whether it ran it.
  bool evaluate_forces(const FusedKick* kick = nullptr);
  void evaluate_far();
  bool evaluate_near(const FusedKick* kick = nullptr);
  struct StepPlan;
  // The step driver (every thread count) and the phases it runs, each by a team
  // (sim/physics/parallel.hpp).  `moved`: bit 1 a bead left its skin (contact and near lists),
  // bit 2 its far skin.
  StepStatus run_steps(std::int64_t nsteps);
  StepPlan plan_for(std::int64_t step) const;
  void kick_and_drift(const StepPlan& k, int& moved);
  void forces_and_closing_kick(const StepPlan& k);
  // The one failure predicate of a step, read by both drivers: which failure (none when the
  // step is sound) from whether every position and velocity is finite, the largest overlap
  // [m] and the largest kinetic energy [J].  check() turns it into the status and message.
  StepError failure(bool finite, double max_overlap, double ke_max) const;
  StepStatus check(bool finite, double ke_max) const;

  Model p_;
  Derived d_;
  State s_;                       // in the World's own order: bead k has id id_[k] (neighbour.sort)
  std::vector<std::int32_t> id_;  // empty without neighbour.sort
  mutable State view_;            // s_ in id order, made when asked for (state())
  mutable bool view_current_ = false;
  bool view_edited_ = false;          // mutable_state() was handed out: view_ is kept in step with s_
  std::vector<double> renumber_buf_;  // renumber()'s scratch, one array of N doubles
  ForceContext ctx_;
  NeighbourList contact_;       // full list at a + skin
  ContactPairs contact_pairs_;  // its one-sided pass's index and scratch
  ClusterList magnetic_;        // cluster pairs at r_c + skin (only when the field is ever on)
  NeighbourList near_;          // full list at r_s + skin for the near dipole part (far_every > 1)
  NearLayout near_layout_;      // near_ in the dipole clusters' Morton order, as the near kernel reads it
  int far_every_ = 1;           // k of the impulse split; 1 = every step, no split
  bool far_own_skin_ = false;   // the far list has its own skin (far_every_ > 1 and a field)
  int near_every_ = 1;          // m of the near part's impulse; 1 = near part every step
  DipoleSplit split_;           // the near/far split when far_every_ > 1
  DipoleTail tail_;             // the mean-field tail beyond r_c (magnetic.tail), with the far part
  ForceStats stats_;
  Tally pair_tally_, wall_tally_;       // per-bead scratch of the force pass
  std::vector<TallyPart> tally_parts_;  // their sums per block of beads, combined into stats_
  // Each thread's part of the closing kick's checks (sim/physics/kick.hpp).
  std::vector<KickCheck> step_parts_;
  KickCheck step_parts_sum() const;
  struct alignas(64) MovedPart {
    int moved;  // bits 1 and 2 of kick_and_drift's `moved`, this thread's beads
  };
  std::vector<MovedPart> moved_parts_;
  TeamBalance balance_;  // the step's share split among its threads (sim/physics/parallel.hpp)
  std::int64_t rebuilds_ = 0;
  std::int64_t far_rebuilds_ = 0;
  std::int64_t dipole_calls_ = 0;
  double ke_bound_ = 0.0;  // [J] per bead, kinetic_energy_bound(p_): beyond it the step has blown up
};

}  // namespace magbeads::sim
