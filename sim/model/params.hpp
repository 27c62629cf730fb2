// Design note: the constant model of a magbeads run.
//
// Everything that does not change during a run lives here, apart from the
// mutable State (state.hpp).  Every default is the value of Opsomer et al.,
// PRE 102, 042907 (2020), Sec. II, except the sandpaper's calibration (e_s, alpha),
// which is the point of the paper's own calibration curve that reproduces its
// buckled labyrinth (Calibration below), so a scene file only states what differs.  All quantities are SI; the YAML key
// of each field is its dotted path (section.field), identical to the C++ names.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace magbeads::sim {

/// Physical constants used by the model.
namespace constants {
/// Vacuum permeability mu0 [T m / A] (Eq. 1-2).
inline constexpr double mu0 = 1.25663706212e-6;
/// pi.
inline constexpr double pi = 3.14159265358979323846;
}  // namespace constants

/// Bead material and size (Sec. II).
struct BeadParams {
  double diameter = 1.0e-3;  ///< a [m], bead diameter (Sec. II).
  double density = 7800.0;   ///< rho [kg/m^3], chrome steel (Sec. II).

  /// Bead mass m = rho pi a^3 / 6 [kg] (4.084e-6 kg for the defaults).
  double mass() const { return density * constants::pi * diameter * diameter * diameter / 6.0; }
  /// Moment of inertia of a solid sphere, I = m a^2 / 10 [kg m^2].
  double inertia() const { return mass() * diameter * diameter / 10.0; }
  /// Radius a/2 [m].
  double radius() const { return 0.5 * diameter; }
};

/// The vibrated cell: Lx x Ly x h, floor and lid moving together (Sec. II, Fig. 2).
struct CellParams {
  double lx = 60.0e-3;                 ///< Lx [m], cell length along x (Sec. III).
  double ly = 60.0e-3;                 ///< Ly [m], cell length along y (Sec. III).
  double h = 1.8e-3;                   ///< h [m], floor-to-lid height of the cell, sandpaper included (Sec. III).
  double sandpaper_thickness = 85e-6;  ///< xi [m], the floor contact plane is raised by xi (Sec. II B).
  bool periodic = false;     ///< Periodic sides (minimum image) instead of side walls ("idealized system", Sec. V).
  double frequency = 300.0;  ///< f [Hz], vibration frequency (Sec. II B).
  double gamma = 2.23;       ///< Gamma = A (2 pi f)^2 / g [1], dimensionless acceleration (Sec. II).
  double phase = 0.0;        ///< phi0 [rad], z_cell(t) = A sin(2 pi f t + phi0).

  /// Vibration amplitude A = Gamma g / (2 pi f)^2 [m] (Sec. II), given gravity g [m/s^2].
  double amplitude(double g) const {
    const double w = 2.0 * constants::pi * frequency;
    return gamma * g / (w * w);
  }
};

/// A named calibration of the sandpaper: the pair (e_s, alpha) that Sec. II B calibrates on
/// the single bead of Fig. 3.  Every point of the curve of equal Fig. 3 width passes that
/// calibration, and the main case's buckled phase depends on which one is taken
/// (docs/fidelity.md): stars at the paper's printed (0.7, 0.044), the labyrinth of chains of
/// Fig. 1(b) and Fig. 5 on the curve's chain branch (e_s >= 0.87).
struct Calibration {
  const char* name;       ///< the value of the scene key contact.calibration
  double e_floor;         ///< e_s [1], bead-sandpaper restitution (Sec. II B)
  double floor_tilt_max;  ///< alpha [rad], largest tilt of the sandpaper normal (Eq. 6)
};
namespace calibrations {
/// The default: (0.875, 0.064), on the chain branch of the equal-width curve, chosen among four
/// points of that branch by the rule of docs/fidelity.md (section 6, with the reading of its
/// ramp-rate check that section 7 explains): it keeps Fig. 3's width (with the current fit
/// 1.93 +- 0.08 cm/s against 1.75 +- 0.06 at the printed point, 4 seeds, 10.5 % wider; 8 % with
/// the fit of the choice) and gives the paper's labyrinth at h/a = 1.6-1.8,
/// the same phase with e_s 0.01 lower or higher, alpha 15 % lower or higher, and ramps of 3 and
/// 300 G/s, and N_c = 3.1 with 74 % of the beads in upright triangles at h/a = 2.0 (30 mm patch,
/// 3 seeds).  Its chains are longer than the paper's (N_c up to 9 on the patch against about 5)
/// and its Fig. 3 PDF is fat-tailed (kurtosis 4.0 +- 0.2 against a Gaussian's 3).
inline constexpr Calibration chain_branch{"chain_branch", 0.875, 0.064};
/// The values printed in Sec. II B, (0.7, 0.044): the same Fig. 3 width, but the main case's
/// 30 G/s ramp buckles h/a = 1.6-1.8 into four-bead stars, and the phase depends on the ramp
/// rate (docs/fidelity.md).  Selected in a scene by `contact: {calibration: printed}`.
inline constexpr Calibration printed{"printed", 0.7, 0.044};
}  // namespace calibrations

/// Spring-dashpot contacts with Coulomb-bounded tangential friction (Eq. 3-6, Sec. II B).
struct ContactParams {
  double k_n = 200.0;   ///< k_n [N/m], normal stiffness (Eq. 4, Sec. II B).
  double e_bead = 0.9;  ///< e_g [1], bead-bead restitution (Sec. II B).
  /// e_s [1], bead-sandpaper restitution (Sec. II B).  e_s and alpha (floor_tilt_max) are the
  /// calibration on Fig. 3; the default is calibrations::chain_branch (0.875, 0.064), the
  /// paper's printed (0.7, 0.044) is `contact.calibration: printed` (see Calibration above).
  double e_floor = calibrations::chain_branch.e_floor;
  double e_lid = 0.9;   ///< e [1], bead-lid restitution (Sec. II B).
  double e_side = 0.9;  ///< e [1], bead-side-wall restitution (Sec. II B).
  double mu = 0.5;      ///< mu [1], Coulomb friction coefficient, all contacts (Eq. 5).
  double k_t = 1.0e6;   ///< k_t [N s/m], tangential viscous constant (Eq. 5, Sec. II B).
  /// alpha [rad], largest tilt of the sandpaper normal (Eq. 6); default calibrations::chain_branch.
  double floor_tilt_max = calibrations::chain_branch.floor_tilt_max;

  // Readings of Sec. II that the paper leaves open.  The defaults are one consistent reading
  // (the one every figure scene uses); docs/reproduction.md compares the others with the
  // paper's observations.

  /// What the sandpaper's dashpot (Eq. 4 with e_s) damps.  The overlap delta is measured from
  /// the flat sandpaper plane and the force acts along the tilted normal n (Eq. 6); the paper
  /// does not say which rate enters -gamma_n d(delta)/dt:
  ///  * normal (default): the approach speed along the tilted normal, v_rel . n;
  ///  * vertical: d(delta)/dt of the overlap as it is measured, the vertical v_rel . e_z;
  ///  * relative: the whole relative velocity, -gamma_n v_rel (the spring still along n), so
  ///    the dashpot also takes the bead's horizontal speed at every impact.
  enum class FloorDamping { normal, vertical, relative };
  FloorDamping floor_damping = FloorDamping::normal;
  /// Effective mass with which the wall contacts' gamma_n is computed from e_s and e (Eq. 4):
  /// bead (default: m, a bead against an infinitely heavy wall, which gives the wall exactly
  /// the stated restitution) or pair (m/2, the bead-bead value, as a code that computes one
  /// gamma_n per restitution for every contact would: the paper quotes a single gamma_n).
  /// With pair, the wall contacts' effective restitution is above the stated e_s and e
  /// (e_s = 0.7 acts as 0.778, e = 0.9 as 0.928).
  enum class WallMass { bead, pair };
  WallMass wall_mass = WallMass::bead;
  /// How the sandpaper normal of a new floor contact is drawn within alpha (Eq. 6): cap
  /// (default: uniform over the spherical cap's area, cos(theta) uniform in [cos alpha, 1],
  /// mean tilt 2 alpha / 3) or angle (the polar angle theta uniform in [0, alpha], mean
  /// tilt alpha / 2).  The azimuth is uniform either way; one draw per impact.
  enum class FloorTilt { cap, angle };
  FloorTilt floor_tilt = FloorTilt::cap;
  /// gamma_n [kg/s] of the bead-bead, lid and side-wall contacts taken as a number (Eq. 4);
  /// 0 (default) computes each from its restitution e_bead, e_lid, e_side.  The paper quotes
  /// "e_g = 0.9 (leading to gamma_n = 4.19e-6 Pa s)" (Sec. II B), a value that equals a bead's
  /// mass at 8000 kg/m^3 and gives no restitution 0.9 with k_n = 200 N/m (2 zeta sqrt(k_n m/2)
  /// = 1.35e-3 kg/s does); 4.19e-6 kg/s, its literal reading, makes those contacts nearly
  /// elastic (e = 0.9997).  The sandpaper keeps e_s.
  double gamma_n = 0.0;
  /// Whether the smooth polycarbonate lid has friction (Sec. II: "a unique friction
  /// coefficient mu = 0.5 is considered for all types of contact"): true (default) or false,
  /// a frictionless lid.
  bool lid_friction = true;
};

/// One (t, B) point of a piecewise-linear field schedule.
struct FieldPoint {
  double t = 0.0;  ///< time [s]
  double b = 0.0;  ///< field B [T]
};

/// The vertical field B(t) e_z: piecewise linear through points, constant
/// before the first and after the last (Eq. 1).
struct FieldParams {
  /// Schedule points, strictly increasing in t.  The default is the paper's
  /// ramp 0 -> 300 G at 30 G/s, then constant (Sec. III).
  std::vector<FieldPoint> points = paper_ramp();

  /// The paper's ramp: 0 at t = 0 to 300 G (0.03 T) at t = 10 s.
  static std::vector<FieldPoint> paper_ramp();

  /// B(t) [T].
  double at(double t) const;
  /// dB/dt [T/s] at t (right derivative).
  double rate(double t) const;
  /// Largest |B| over the whole schedule [T].
  double max_abs() const;
};

/// Induced dipoles (Eq. 1-2).
struct MagneticParams {
  double chi = 2.98;  ///< chi_m [1], volume susceptibility of AISI 52100 steel (Sec. II).
  /// r_c [m]: pairs farther apart than r_c feel no pair force (Sec. II A), only the tail below.
  /// The paper's is 10 mm (10 a).  Default 6 mm (docs/accuracy.md): with the mean-field tail its force
  /// error against the uncut sum is 2.6e-3, below the paper's 10 a without a tail (4.3e-3),
  /// and the far pair sum costs a third (docs/accuracy.md).
  double cutoff = 6e-3;
  /// What the beads beyond r_c do (not in the paper; docs/accuracy.md): none, the paper's truncation, or
  /// mean_field (the default): they act as a uniform layer of N / (Lx Ly) beads per area at the
  /// beads' mean height (sim/physics/tail.hpp), which pushes beads near a side wall towards it and beads
  /// away from the mean height further from it.  Evaluated with the far part (every far_every
  /// steps).  The paper's numerics: magnetic.cutoff: 10 mm, magnetic.tail: none.
  enum class Tail { none, mean_field };
  Tail tail = Tail::mean_field;
  /// Multiple time stepping (not in the paper; docs/accuracy.md): the dipole sum is split into a near part,
  /// evaluated every step with the contacts, and a far part evaluated every `far_every` steps and
  /// applied as an impulse (r-RESPA, kick-drift-kick).  1 = the paper's direct sum every step;
  /// 0 = auto (the default): the largest k <= 20 whose block k dt stays within a third of the
  /// bead-bead contact period (sim/physics/stability.hpp), 20 for the paper's k_n and dt.  Chosen from the
  /// error-against-run-time front in docs/accuracy.md: at 20 with the split below, the force error
  /// is the paper's 10 a truncation error to 0.1%, and the run about twice as fast.
  int far_every = 0;
  /// r_s [m]: pairs closer than r_s - w belong wholly to the near part, beyond r_s wholly to the far
  /// part; between, the pair potential is split by a smooth switch S(r) (used when far_every != 1).
  double near_cutoff = 2.0e-3;
  /// w [m]: width of the switching region below near_cutoff (used when far_every != 1).
  double switch_width = 0.8e-3;
  /// Arithmetic of the near part's pair forces (used when far_every != 1; not in the
  /// paper): double (the default, and the paper's), or single, where each pair's separation is
  /// taken in double and the force evaluated and summed in single precision, 16 pairs per
  /// AVX-512 instruction instead of 8 (relative force error ~1e-6, docs/accuracy.md).
  enum class Precision { double_, single };
  Precision precision = Precision::double_;
  /// Arithmetic of the far part's pair forces (used when far_every != 1; not in the
  /// paper): double, or single (the default), separations in double and the force evaluated and
  /// summed in float, sixteen pairs per AVX-512 instruction: the force error against the uncut
  /// sum is unchanged to four digits (the float rounding, ~1e-6 of the far part, is far below
  /// the truncation and splitting errors) and the run 6-8% faster (docs/accuracy.md).
  Precision far_precision = Precision::single;
  /// A third level of multiple time stepping (not in the paper; docs/accuracy.md): the near part too is
  /// applied as an impulse, every `near_every` = m steps (m divides far_every; used when
  /// far_every != 1), while contacts, walls and gravity act every step.  The near dipole force
  /// is soft against the contacts (its stiffness 8K/a^5 at 300 G is ~0.4 N/m against
  /// k_n = 200 N/m), so the contacts stay the only fast motion.  1 = near part every step;
  /// 0 = auto (the default): 4, or the largest divisor of far_every below it.  Chosen from
  /// docs/accuracy.md, where its splitting error is measured as the far part's is.
  int near_every = 0;
};

/// Time stepping (Sec. II A: constant-step leapfrog).
struct RunParams {
  double dt = 1.0e-5;      ///< Delta t [s], constant time step.
  double duration = 20.0;  ///< simulated time to run [s] (Sec. III: 10 s ramp + 10 s at 300 G).
  double gravity = 9.81;   ///< g [m/s^2], along -z (Sec. II).
  std::uint64_t seed = 1;  ///< seed of every random draw (initial state, sandpaper tilts).
  int threads = 0;         ///< OpenMP threads; 0 = all cores (1 below 500 beads).  Results do not depend on it.
};

/// Neighbour search: cell lists and Verlet lists with a skin.
struct NeighbourParams {
  double skin = 0.5e-3;  ///< Verlet skin [m]; lists are rebuilt when a bead moved more than skin/2 sideways (0.5 mm, as
                         ///< the LAMMPS peer).
  /// Skin of the far dipole part's cluster list [m] (not in the paper; docs/accuracy.md), used when
  /// magnetic.far_every > 1: that list (r_c + far_skin) is checked only before a far
  /// evaluation (every far_every steps) and rebuilt when a bead has moved more than far_skin/2
  /// sideways since its last build, independently of the contact and near lists.  A larger
  /// skin lists more cluster pairs (a far evaluation costs more) and rebuilds the most costly
  /// list less often; 2 mm from docs/benchmarks.md.  With far_every = 1 the dipole list uses
  /// `skin` and is rebuilt with the others; on periodic sides it is shortened to fit half the
  /// cell (Derived::far_skin).
  double far_skin = 2e-3;
  /// Keep the beads in a spatial order inside the World (not in the paper; docs/accuracy.md): at every
  /// rebuild of the dipole list (every rebuild without the split) they are renumbered along a
  /// Morton curve of 1 mm bins (morton_order, sim/physics/cluster.hpp), so that neighbours lie close in
  /// memory and each thread's share of the beads is one compact region of the cell (its
  /// neighbours mostly its own).  Outputs, checkpoints and World::state() keep the beads' ids;
  /// only the order of floating-point sums changes (false: the ids' order throughout).
  bool sort = true;
};

/// How the first State is made.
struct InitParams {
  enum class Kind { random, lattice, file, idealized };
  Kind kind = Kind::random;  ///< random non-overlapping, square lattice, extended-XYZ file, or the idealized triangles
                             ///< (Sec. V).
  int n = 2291;  ///< N [1], number of beads (Sec. III, phi = 0.5 in 60 mm x 60 mm); kind = file takes N from the file
                 ///< (the loader reads it; a stated init.n must agree), kind = idealized from Eq. 11.
  std::string file;    ///< extended-XYZ file for kind = file (positions, velocities if present).
  double speed = 0.0;  ///< rms initial speed per component [m/s] of random velocities.
  /// kind = idealized: n_x [1], top-bead lattice sites per row; L_x = n_x s (Sec. V, Eq. 10-11).
  int n_x = 14;
  /// kind = idealized: n_y [1], pairs of rows; L_y = n_y sqrt(3) s (Sec. V, Eq. 10-11).
  int n_y = 8;
  /// kind = idealized: phi [1], area fraction that sets the mesh s (Eq. 10) and N (Eq. 11).
  double phi = 0.5;
};

/// Observables computed during a run on their own cadence (Figs. 3, 6-8, 10), over a
/// trailing averaging window; only those switched on are computed.
struct AnalysisParams {
  double window = 2.0;    ///< [s] averaging window at the end of the run (Eq. 7-8: the last 2 s); 0 = the whole run.
  double interval = 0.1;  ///< [s] between structural samples (structure, g_rho, theta).
  bool velocity_pdf = false;        ///< PDFs of v_x, v_y with a Gaussian fit (Fig. 3) -> velocity_pdf.csv.
  double velocity_interval = 1e-3;  ///< [s] between velocity samples.
  bool velocity_central =
      false;  ///< sample only the beads of the central region (output.central_fraction); false = all beads.
  double velocity_bin = 0.002;  ///< [m/s] histogram bin width of the velocity PDF.
  double velocity_max = 0.3;    ///< [m/s] histogram range [-velocity_max, velocity_max] (outside: counted, reported).
  bool structure = false;       ///< d_z, d_rho (Fig. 6), N_c (Fig. 7), contacts, triangles per sample -> structure.csv.
  bool g_rho =
      false;  ///< g(rho) averaged over samples with its spread, and the top-bead variant (Fig. 8) -> g_rho.csv.
  double g_rho_max = 8e-3;     ///< [m] range of g(rho) (Fig. 8: 8 a).
  double g_rho_bin = 0.04e-3;  ///< [m] bin width of g(rho).
  bool theta = false;          ///< wedge angle theta (Fig. 10b) and opening-angle distributions -> theta.csv.
  double theta_bin =
      5.0 * constants::pi / 180.0;  ///< [rad] bin width of the theta and opening-angle histograms (5 deg).
  double contact_tol = 0.02;        ///< [1] first neighbours: |r_ij| < a (1 + contact_tol) (Fig. 6).
};

/// The colour maps a view may name (ViewSpec::colormap), the one list the scene loader checks
/// against and the renderer draws (render/colormap.cpp): "grey" is "gray".
inline const std::vector<std::string>& colormap_names() {
  static const std::vector<std::string> names{"viridis", "magma", "gray", "grey"};
  return names;
}

/// A colour a view or a panel spec may name (ViewSpec::color, ::background, PanelSpec::background).
struct NamedColor {
  const char* name;    ///< lower case; a value is read without case or blanks ("White" is white)
  std::uint32_t rgba;  ///< 0xRRGGBBAA
};

/// The colour names, the one list the scene loader checks against and the renderer draws
/// (render/colormap.cpp parse_color()); any other colour is written #rgb, #rrggbb or #rrggbbaa.
inline constexpr NamedColor kColorNames[] = {
    {"white", 0xffffffff},  {"black", 0x000000ff},       {"gray", 0x808080ff}, {"grey", 0x808080ff},
    {"red", 0xd62728ff},    {"green", 0x2ca02cff},       {"blue", 0x1f77b4ff}, {"yellow", 0xffdd00ff},
    {"orange", 0xff7f0eff}, {"transparent", 0x00000000},
};

/// One filmed view : what to draw, how, and how often.
/// The renderer turns (Snapshot, ViewSpec) into pixels; nothing here knows GL.
struct ViewSpec {
  enum class Projection { top, side, perspective };
  enum class ColorBy { height, fixed, domain, chain, speed, field };
  std::string name = "top";            ///< output stem: <name>.mp4, <name>/frame_000000.png
  Projection view = Projection::top;   ///< top: orthographic looking down -z; side: orthographic along side_axis
  char side_axis = 'y';                ///< side views look along this axis ('x' or 'y')
  int width = 800;                     ///< image width [px]
  int height = 800;                    ///< image height [px]
  std::vector<double> crop;            ///< [x0, y0, x1, y1] [m] window in cell coordinates; empty = whole cell
  std::vector<double> slab;            ///< [lo, hi] [m] along the viewing axis for side views; empty = all
  ColorBy color_by = ColorBy::height;  ///< bead colouring
  std::string field;                   ///< per-bead field name for color_by = field
  std::string color = "#b0b0b0";       ///< bead colour for color_by = fixed
  std::vector<double> color_range;     ///< [lo, hi] of the colour map (SI of the coloured quantity); empty = default
  std::string colormap = "viridis";    ///< perceptual colour map
  std::string background = "#ffffff";  ///< background colour
  int antialias = 1;             ///< samples per pixel (MSAA); 1 still gives smooth edges (beads blended back to front)
  bool colorbar = false;         ///< draw a colour bar
  bool scalebar = false;         ///< draw a scale bar
  std::string overlay;           ///< text overlay; {t} and {B} are replaced by time [s] and field [G]
  double interval = 1.0 / 30.0;  ///< [s] of simulated time between frames (a camera at fixed rate)
  bool png = false;              ///< write a PNG sequence
  bool mp4 = true;               ///< write an H.264 MP4
  double fps = 30.0;             ///< movie frame rate [1/s of movie time]
  int quality = 23;              ///< H.264 CRF (lower is better)
};

/// A strip chart of a film (FilmSpec): one column of observables.csv or structure.csv
/// (sim/model/columns.hpp) against simulated time, drawn up to the frame's time with a cursor
/// there.  Its axes are fixed for the whole film: time from 0 to run.duration, the value from
/// `range`, else from what the scene knows beforehand (chart_known_range()).
struct ChartSpec {
  std::string column = "B_T";     ///< the CSV column: B_T, epsilon, contacts, lid_fraction, N_c, ...
  int width = 640;                ///< chart width [px]
  int height = 200;               ///< chart height [px]
  std::vector<double> range;      ///< [lo, hi] of the value axis, SI of the column (B_T in T); empty = known range
  std::string color = "#1f5fbf";  ///< colour of the curve
};

/// One panel of a film: a view of the beads or a strip chart, under its label, in the film's
/// grid (render/page.hpp, the layout of `magbeads panel`).
struct FilmPanel {
  enum class Kind { view, chart };
  Kind kind = Kind::view;  ///< which of view and chart the panel draws
  std::string label;       ///< text above the panel; empty = none
  int row_span = 1;        ///< grid rows the panel takes [1]
  int column_span = 1;     ///< grid columns the panel takes [1]
  ViewSpec view;           ///< kind view: what to draw (its own name, interval, fps, mp4, png are the film's)
  ChartSpec chart;         ///< kind chart: what to plot
};

/// A film: views and strip charts together in one frame, laid out in a grid as `magbeads panel`
/// lays out its PNG, filmed at a fixed rate of simulated time like a view (<name>.mp4, segments
/// between checkpoints, resumable).
struct FilmSpec {
  std::string name = "film";           ///< output stem: <name>.mp4, <name>/frame_000000.png
  int width = 0;                       ///< frame width [px]; 0 = the grid's own width (made even)
  int height = 0;                      ///< frame height [px]; 0 = the grid's own height (made even)
  int columns = 2;                     ///< grid columns; panels fill rows left to right
  int padding = 8;                     ///< [px] around and between panels
  int font_size = 18;                  ///< [px] of the labels; charts' text is 3/4 of it
  std::string background = "#ffffff";  ///< page colour
  double interval = 1.0 / 30.0;        ///< [s] of simulated time between frames
  bool png = false;                    ///< write a PNG sequence
  bool mp4 = true;                     ///< write an H.264 MP4
  double fps = 30.0;                   ///< movie frame rate [1/s of movie time]
  int quality = 23;                    ///< H.264 CRF (lower is better)
  std::vector<FilmPanel> panels;       ///< in grid order
};

/// Which off-screen GL backend to use.
enum class GlBackend { osmesa, egl };

/// Cadence and content of the run's outputs.
struct OutputParams {
  double observables_interval = 0.01;   ///< [s] between observables.csv rows.
  double snapshot_interval = 1.0;       ///< [s] between extended-XYZ snapshots; 0 = only the final one.
  bool snapshot_forces = false;         ///< write per-bead forces in snapshots.
  double central_fraction = 0.5;        ///< side of the central region used for Eq. 7-8, as a fraction of Lx, Ly.
  double checkpoint_interval = 0.1;     ///< [s] of simulated time between checkpoints (checkpoint.bin); 0 = none.
  double checkpoint_wall_interval = 0;  ///< [s] of wall-clock time between checkpoints as well; 0 = none.
  GlBackend gl = GlBackend::osmesa;     ///< off-screen GL backend for views.
  std::vector<ViewSpec> views;          ///< filmed views; none = no GL context is ever created.
  std::vector<FilmSpec> films;          ///< filmed layouts of views and charts (none: no GL context either).
  /// Write a VTK time series for ParaView with every snapshot, into vtk/: the beads and their
  /// contact network as XML PolyData (positions [m], velocities [m/s], normal forces [N], ...),
  /// beads.pvd, contacts.pvd, cell.vtp (sim/run/vtk_output.hpp).
  bool vtk = false;
};

/// The model a World steps, f(const Model&, State&): the paper's physics (beads, cell, contacts,
/// field, dipoles) and the step's numerics (time step, lists), with the bound beyond which a
/// step fails.  Nothing here says what a run writes or measures.
struct Model {
  BeadParams bead;
  CellParams cell;
  ContactParams contact;
  FieldParams field;
  MagneticParams magnetic;
  RunParams run;
  NeighbourParams neighbour;
  /// A step fails (the run stops, exit 3) when an overlap exceeds this fraction of a [1]
  /// (scene key output.max_overlap).
  double max_overlap = 0.1;
};

/// A whole scene: the model, and beside it how the first state is made and what the run
/// writes and measures.
struct Params : Model {
  InitParams init;
  OutputParams output;
  AnalysisParams analysis;
};

/// Quantities derived from Params once, used by the step and reported by `check`.
struct Derived {
  double mass = 0;               ///< m [kg]
  double inertia = 0;            ///< I [kg m^2]
  double radius = 0;             ///< a/2 [m]
  double amplitude = 0;          ///< A [m]
  double omega = 0;              ///< 2 pi f [rad/s]
  double gamma_bead = 0;         ///< gamma_n [kg/s], bead-bead (Eq. 4, m_eff = m/2)
  double gamma_floor = 0;        ///< gamma_n [kg/s], bead-floor (m_eff = m)
  double gamma_lid = 0;          ///< gamma_n [kg/s], bead-lid (m_eff = m)
  double gamma_side = 0;         ///< gamma_n [kg/s], bead-side (m_eff = m)
  double contact_time_bead = 0;  ///< t_c [s], bead-bead contact duration
  double contact_time_wall = 0;  ///< t_c [s], bead-wall contact duration (e = e_lid)
  double mt_bead = 0;            ///< m_t [kg], effective tangential mass of a bead-bead contact point (m/7)
  double mt_wall = 0;            ///< m_t [kg], effective tangential mass of a bead-wall contact point (2m/7)
  double moment_per_tesla = 0;   ///< m/B = (pi a^3/6) chi/mu0 [A m^2 / T] (Eq. 1)
  double b_max = 0;              ///< largest |B| of the schedule [T]
  bool magnetic_on = false;      ///< false when B = 0 throughout: the dipole kernel never runs.
  int far_every = 1;   ///< k of the far-field impulse split, magnetic.far_every resolved (0 = auto); 1 without a field
  int near_every = 1;  ///< m of the near-part impulse, magnetic.near_every resolved (0 = auto); divides far_every; 1
                       ///< without the split
  /// Skin of the dipole cluster list [m]: neighbour.far_skin with the near/far split (far_every > 1),
  /// on periodic sides no more than keeps r_c + far_skin within 98% of half the smaller side
  /// (and never below neighbour.skin); neighbour.skin without the split.
  double far_skin = 0.0;
};

/// Damping gamma_n [kg/s] that gives restitution e to a linear spring k [N/m]
/// acting on effective mass m_eff [kg] (Eq. 4, unclamped dashpot):
/// e = exp(-pi zeta / sqrt(1 - zeta^2)), gamma = 2 zeta sqrt(k m_eff).
double damping_for_restitution(double k, double m_eff, double e);
/// Duration [s] of a linear spring-dashpot contact, pi / sqrt(k/m_eff - (gamma/2 m_eff)^2).
double contact_duration(double k, double m_eff, double gamma);

/// Computes the derived quantities of the model.
Derived derive(const Model& p);

}  // namespace magbeads::sim
