// Design note: the structural analysis of Opsomer et al., PRE 102, 042907 (2020), Sec. III-V.
//
// Everything here is a pure function of a Snapshot (lab-frame positions, SI units), except
// annotate(), which writes the per-bead labels into Snapshot::fields for the renderer.
//
//  * First neighbours (Fig. 6, Eq. 9): beads in contact, |r_ij| < a (1 + tol).
//  * Chains (Fig. 7): connected components of the first-neighbour contact graph.
//  * g(rho) (Fig. 8, Eq. 10): pair correlation of horizontal distances, edge-corrected
//    exactly for closed cells, minimum image for periodic ones; the "top" variant.
//  * Triangles, wedges and herringbone domains (Sec. V, Fig. 9-10).
//  * Stars and chains of the buckled phase (Sec. III-IV, Fig. 5, Fig. 8): the lid fraction,
//    four-bead stars, the chain-size histogram, the upright fraction and the first two peaks
//    of g(rho), which sit d_rho and 2 d_rho out for zigzag chains, sqrt(3) d_rho for stars.
//
// Horizontal distances use the minimum image (neighbour.hpp displacement()) when
// Snapshot::periodic is set.  Pair searches (contacts, g(rho), wedges) take their candidates
// from a uniform grid of the horizontal plane, cells at least the search range wide (wrapped
// on periodic sides, clamped on closed ones), and apply the brute-force test to each in the
// same arithmetic, so they are O(N) and give the results of the O(N^2) loops over all pairs
// bit for bit; those loops stay as the reference the tests compare with (reference.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "sim/io/snapshot.hpp"
#include "sim/model/idealized.hpp"

namespace magbeads::sim {

// ---------------------------------------------------------------------------------------
// First neighbours (Fig. 6, Eq. 9)
// ---------------------------------------------------------------------------------------

/// Default contact tolerance: beads i, j are first neighbours when |r_ij| < a (1 + 0.02).
/// Contacts of the soft-sphere model have |r_ij| <= a (overlap); 2% (20 um for a = 1 mm)
/// admits beads that chatter apart for an instant under the 300 Hz drive (vibration
/// amplitude A = Gamma g / (2 pi f)^2 = 6 um = 0.006 a at the calibrated Gamma = 2.23),
/// while staying far below every non-contact distance that matters: the phi = 0.5
/// hexagonal crystal has spacing 1.35 a, and a top bead pressed against the lid at
/// h = 2 mm above two touching bottom beads would sit at 1.043 a from them.
inline constexpr double default_contact_tol = 0.02;

/// The first-neighbour (contact) graph of a snapshot.
struct Neighbours {
  double tol = default_contact_tol;         ///< relative tolerance used [1]
  double cutoff = 0.0;                      ///< contact distance a (1 + tol) [m]
  std::vector<std::pair<int, int>> pairs;   ///< contact pairs (i, j), i < j, sorted
  std::vector<std::vector<int>> adjacency;  ///< per bead, its contacts in increasing order
};

/// First neighbours (Fig. 6): every pair with 3-D centre distance |r_ij| < a (1 + tol),
/// the horizontal part by minimum image on periodic sides.  a = s.diameter.
Neighbours first_neighbours(const Snapshot& s, double tol = default_contact_tol);

/// Mean and standard deviation (population, over pairs) of the first-neighbour distances.
struct NeighbourDistances {
  double dz = 0.0;        ///< d_z = mean |Delta z| over pairs [m] (Fig. 6 bullets)
  double dz_std = 0.0;    ///< standard deviation of |Delta z| [m] (Fig. 6 error bars)
  double drho = 0.0;      ///< d_rho = mean horizontal distance over pairs [m] (Fig. 6 squares)
  double drho_std = 0.0;  ///< standard deviation of Delta rho [m]
  std::size_t pairs = 0;  ///< number of pairs averaged (0: all fields are 0)
};

/// d_z, d_rho and their spreads (Fig. 6) over the first-neighbour pairs of nb whose
/// |Delta z| >= min_dz [m].  min_dz = 0 (default) takes every contact, as the paper's
/// overline<Delta z> does; min_dz > 0 (e.g. a/4) keeps only the buckled floor-lid pairs,
/// leaving out the flat bottom-bottom contact of each upright triangle.
NeighbourDistances neighbour_distances(const Snapshot& s, const Neighbours& nb, double min_dz = 0.0);

/// Eq. 9a: d_z / a = h/a - xi/a - 1 (first neighbours touching floor and lid alternately).
double eq9_dz_over_a(double h_over_a, double xi_over_a);
/// Eq. 9b: d_rho / a = sqrt(1 - (d_z/a)^2); NaN where |d_z/a| > 1 (no such triangle).
double eq9_drho_over_a(double h_over_a, double xi_over_a);
/// Fig. 6 dashed lines, constraint-free equilateral triangle of side a, top-bottom legs:
/// Delta z / a = sqrt(3)/2 (where Eq. 9a meets it, at h/a = xi/a + 1 + sqrt(3)/2).
double free_triangle_dz_over_a();
/// Fig. 6 dashed lines: Delta rho / a = 1/2 for the top-bottom legs of the free triangle.
/// Averaged over all three contacts of an ideal triangle (bottom-bottom pair included),
/// neighbour_distances() gives d_z/a = 1/sqrt(3) and d_rho/a = 2/3 instead.
double free_triangle_drho_over_a();
/// Sec. III: height above which upright triangles fit, h/a = xi/a + 1 + sqrt(3)/2 (~1.95).
double triangle_threshold_h_over_a(double xi_over_a);

// ---------------------------------------------------------------------------------------
// Chains (Fig. 7)
// ---------------------------------------------------------------------------------------

/// Connected components ("chains") of the contact graph.
struct Chains {
  std::vector<int> id;     ///< per bead, its chain 0..count-1, numbered by smallest bead index
  std::vector<int> size;   ///< per chain, its number of beads
  double mean = 0.0;       ///< N_c: mean chain size over chains, singletons included [1]
  double std_dev = 0.0;    ///< population standard deviation of chain sizes over chains [1]
  double bead_mean = 0.0;  ///< mean size of the chain a bead belongs to (weight average) [1]

  int count() const { return static_cast<int>(size.size()); }
};

/// Chains (Fig. 7) of nb.  N_c is the number average over components, N / (number of
/// components): an isolated bead is a chain of length 1, so a crystal gives N_c = 1 and a
/// system of triangles N_c = 3, the paper's two reference lines.  The weight average over
/// beads (bead_mean) is also given; it agrees with N_c whenever all chains are equal.
Chains chains(const Snapshot& s, const Neighbours& nb);

// ---------------------------------------------------------------------------------------
// Pair correlation of horizontal distances (Fig. 8, Eq. 10)
// ---------------------------------------------------------------------------------------

/// Histogram of g(rho): bins [k w, (k+1) w), k = 0 .. floor(rho_max / w) - 1.
struct PairCorrelationOptions {
  double bin_width = 0.02e-3;  ///< w [m] (0.02 a for a = 1 mm)
  double rho_max = 6.0e-3;     ///< range [m]; on periodic sides reduced to min(Lx, Ly)/2
};

/// g(rho) on bins; g_std is the spread over snapshots (0 for a single snapshot).
struct PairCorrelation {
  double bin_width = 0.0;     ///< w [m]
  std::vector<double> rho;    ///< bin centres [m]
  std::vector<double> g;      ///< g(rho) [1]
  std::vector<double> g_std;  ///< standard deviation over snapshots [1] (Fig. 8 envelope)
  int samples = 0;            ///< snapshots averaged
};

/// g(rho) of the horizontal distances between the beads of `subset` (all beads when empty),
/// for one snapshot: g_k = sum_i n_i(k) / (rho_0 sum_i A_i(k)), with n_i(k) the number of
/// other subset beads in bin k around bead i and rho_0 = (M - 1) / A for M subset beads.
///  * Periodic sides: minimum image, A = Lx Ly, A_i(k) = pi (r_{k+1}^2 - r_k^2).
///  * Closed sides: bead centres live in the rectangle [a/2, Lx - a/2] x [a/2, Ly - a/2],
///    A = (Lx - a)(Ly - a), and A_i(k) is the EXACT area of the annulus around bead i
///    inside that rectangle (no Ripley weights, no guard zone): every bead is used as a
///    reference and the edge deficit is divided out exactly, so an ideal gas gives g = 1
///    at every rho, edge included.
/// Throws std::invalid_argument for a non-positive bin width or range.
PairCorrelation pair_correlation(const Snapshot& s, const PairCorrelationOptions& opt = {},
                                 const std::vector<int>& subset = {});

/// Mean g over snapshots (bin by bin) with the population standard deviation over them as
/// g_std (Fig. 8 light envelope).  All inputs must have the same bins (else invalid_argument).
PairCorrelation average(const std::vector<PairCorrelation>& gs);

/// g(rho) averaged over snapshots (Fig. 8 solid curves with envelopes).
PairCorrelation pair_correlation(const std::vector<Snapshot>& snaps, const PairCorrelationOptions& opt = {});

/// The top bead (largest z) of every 3-bead chain, in increasing chain order.
std::vector<int> triangle_top_beads(const Snapshot& s, const Chains& c);

/// Fig. 8 "top" curve: g(rho) of the top beads of the 3-bead chains only (contact graph with
/// tolerance tol); its first peak is compared with Eq. 10.
PairCorrelation top_pair_correlation(const Snapshot& s, const PairCorrelationOptions& opt = {},
                                     double tol = default_contact_tol);

/// Centre of the highest bin of g with lo <= rho <= hi [m] (first bin of a tie); NaN if none.
double peak_position(const PairCorrelation& g, double lo, double hi);

// ---------------------------------------------------------------------------------------
// Triangles, wedges, herringbone domains (Sec. V, Fig. 9-10)
// ---------------------------------------------------------------------------------------

/// An upright triangle: a 3-bead chain whose top bead touches both others and rises at
/// least a/2 above the higher of them (ideal: sqrt(3)/2 a; an inverted triangle: 0).
struct Triangle {
  int top = -1;                 ///< top bead
  std::array<int, 2> bottom{};  ///< bottom beads, increasing index
  std::array<double, 2> b{};    ///< b = horizontal r_bottom[1] - r_bottom[0] [m] (min image); sign arbitrary
  bool closed = false;          ///< the two bottom beads touch as well (3 contacts)
  int chain = -1;               ///< its chain id
};

/// Upright triangles among the 3-bead chains of c, in increasing chain order.  With
/// require_closed (default) the two bottom beads must touch too: a triangle is three mutually
/// touching beads, and a bottom-top-bottom zigzag piece of chain (which also has one bead
/// above two, 0.515 a above them at h/a = 1.6) is not one.
std::vector<Triangle> upright_triangles(const Snapshot& s, const Neighbours& nb, const Chains& c,
                                        bool require_closed = true);

/// Criteria for a wedge (Fig. 10a).
struct WedgeOptions {
  /// Two triangles are neighbours when the horizontal distance of their top beads is below
  /// this [m].  0 (default): 1.5 s with s = sqrt(2 A / (sqrt(3) M)), the mesh of a
  /// hexagonal lattice of the M triangles in the cell area A (Eq. 10 when all beads are in
  /// triangles), halfway between the first (s) and second (sqrt(3) s) lattice neighbours.
  double neighbour_cutoff = 0.0;
  /// A neighbouring pair is a wedge when the opening angle between its oriented b and b' is
  /// at most this [deg].  Parallel lines give b' = -b (opening 180 deg, b + b' = 0, no
  /// orientation); 150 deg keeps |b + b'| >= 2 cos(75 deg) |b| = 0.52 |b|.
  double max_opening_deg = 150.0;
};

/// A wedge: two neighbouring triangles, b and b' oriented to point to one another (Fig. 10a):
/// b . d > 0 and b' . d < 0 with d the horizontal vector from top bead t0 to top bead t1.
struct Wedge {
  int t0 = -1, t1 = -1;              ///< indices into the triangle list, t0 < t1
  std::array<double, 2> b0{}, b1{};  ///< oriented b and b' [m]
  double theta_deg = 0.0;            ///< angle of b + b' to e_x in [0, 360) (Fig. 10b)
  double opening_deg = 0.0;          ///< angle between oriented b and b' in [0, 180]; the V opening
  int domain = -1;                   ///< domain_of_angle(theta_deg)
};

/// Every wedge among the triangles (pairs t0 < t1, sorted).
std::vector<Wedge> wedges(const Snapshot& s, const std::vector<Triangle>& tris, const WedgeOptions& opt = {});

/// Herringbone domain of a wedge angle: the six peaks near multiples of 60 deg (Fig. 10b)
/// pair up as aligned / anti-aligned wedges of one director, so theta is folded modulo 180
/// and rounded to the nearest of 0, 60, 120 deg: domain = round((theta mod 180) / 60) mod 3,
/// i.e. 0: theta in [-30, 30) (+180), 1: [30, 90) (+180), 2: [90, 150) (+180).
int domain_of_angle(double theta_deg);

/// Per-bead herringbone domain (Fig. 9 colours): each triangle of at least one wedge gets
/// the domain of its director, half the argument of the mean of exp(2 i theta) over its
/// wedges (a majority vote that also breaks ties and is periodic modulo 180 deg); its three
/// beads carry it.  Every other bead: -1.
std::vector<int> domain_labels(const Snapshot& s, const std::vector<Triangle>& tris, const std::vector<Wedge>& ws);

/// The whole analysis of one snapshot.
struct Structure {
  Neighbours neighbours;
  NeighbourDistances distances;
  Chains chain;
  std::vector<Triangle> triangles;
  std::vector<Wedge> wedge;
  std::vector<int> domain;  ///< per bead, -1 outside every wedge
};

/// Runs first_neighbours, neighbour_distances (min_dz = 0), chains, upright_triangles (closed), wedges
/// and domain_labels, and writes fields["chain"] (chain id) and fields["domain"] (domain,
/// -1 for none) into s so the renderer can colour by them.
Structure annotate(Snapshot& s, double tol = default_contact_tol, const WedgeOptions& opt = {});

// ---------------------------------------------------------------------------------------
// Stars and chains of the buckled phase (Sec. III, Fig. 1b, Fig. 5; Sec. IV, Fig. 8)
// ---------------------------------------------------------------------------------------

/// Default sandpaper thickness xi [m] (Sec. II B), for a snapshot read without its scene.
inline constexpr double default_sandpaper_thickness = 85e-6;

/// Height above the cell bottom z_cell above which a bead centre is "at the lid" [m]:
/// (xi + h) / 2, halfway between the two planes a bead centre can touch, the floor contact
/// plane z_cell + xi (centre at z_cell + xi + a/2) and the lid z_cell + h (centre at
/// z_cell + h - a/2).  A bead of a buckled chain touches floor and lid in turn (Fig. 1b), so
/// its centre sits at one of the two; at h/a = 1.8 they are 0.715 a apart and the
/// threshold is 0.36 a from each.  In a flat phase (h/a = 1.2) the two are only
/// h - xi - a = 0.115 a apart and vibrating beads may cross it now and then.
double lid_threshold(double h, double xi);

/// Per bead, 1 when its centre is at the lid: z - z_cell > lid_threshold(s.h, xi), with
/// z_cell and h of the snapshot (Origin and Lattice of its XYZ frame); else 0.
std::vector<char> lid_beads(const Snapshot& s, double xi = default_sandpaper_thickness);

/// Chain-size histogram bins: sizes 1, 2, ..., chain_size_bins - 1, and chain_size_bins or more.
inline constexpr int chain_size_bins = 12;

/// What tells four-bead stars from zigzag chains in one snapshot.
///  * A star is a lid bead with at least three first neighbours, all of them floor beads
///    (not at the lid): one bead on a tripod of floor beads.  A lid bead inside a zigzag
///    chain has two floor neighbours (one at a chain end), so no bead of a chain is a star.
///  * A star bead is a star's centre or one of its (floor) first neighbours; a floor bead
///    shared by two stars counts once.
///  * chain_sizes[k] (k < chain_size_bins - 1) counts the chains (connected components of the
///    first-neighbour graph, Fig. 7) of k + 1 beads; the last bin those of chain_size_bins or more.
///  * upright_fraction = 3 (upright triangles) / N (Sec. III, Fig. 5: h/a > 1.95).
struct BuckledMeasures {
  int beads = 0;                    ///< N [1]
  int lid_beads = 0;                ///< beads at the lid (lid_beads()) [1]
  double lid_fraction = 0.0;        ///< lid_beads / N [1] (0.5 for zigzag chains, 0.25 for stars, 0 for N = 0)
  int stars = 0;                    ///< star centres [1]
  int star_beads = 0;               ///< distinct beads of stars (centres and their neighbours) [1]
  double star_bead_fraction = 0.0;  ///< star_beads / N [1]
  int upright_triangles = 0;        ///< closed upright triangles (upright_triangles()) [1]
  double upright_fraction = 0.0;    ///< 3 upright_triangles / N [1]
  std::array<int, chain_size_bins> chain_sizes{};  ///< chains per size bin (see above) [1]
  int long_chain_beads = 0;  ///< beads in the chains of the last bin (chain_size_bins or more) [1]
};

/// The measures above from a snapshot's first neighbours nb, their chains c and its upright
/// triangles tris; the lid threshold uses the snapshot's z_cell and h and the sandpaper
/// thickness xi [m].
BuckledMeasures buckled_measures(const Snapshot& s, const Neighbours& nb, const Chains& c,
                                 const std::vector<Triangle>& tris, double xi = default_sandpaper_thickness);

/// Counts of chains per size bin (see BuckledMeasures::chain_sizes).
std::array<int, chain_size_bins> chain_size_histogram(const Chains& c);

/// How g_peaks() finds the first two peaks of g(rho) (Sec. IV, Fig. 8).
struct PeakOptions {
  /// Half width of the triangular smoothing kernel [m]: g is averaged over the bins within
  /// it with weights falling linearly to zero at half_width + one bin (a single-bin spike
  /// keeps its position, and stays the unique maximum).  0.04 mm (0.04 a): 2 bins at the
  /// 0.02 mm bins of `analyze`, 1 bin at a run's 0.04 mm.
  double smooth_half_width = 0.04e-3;
  /// The first peak is the highest local maximum of the smoothed g within d_rho +- this [m].
  double first_window = 0.2e-3;
  /// Without d_rho (no first neighbours) the first peak is searched in [lo, hi] [m]
  /// instead, the range of summary.json's first_peak_over_a.
  double first_lo = 0.5e-3, first_hi = 1.6e-3;
  /// The second peak lies beyond rho_1 + this [m] ...
  double second_gap = 0.25e-3;
  /// ... and at most at this rho [m]: zigzag chains put it at 2 d_rho (1.40 a at h/a = 1.8),
  /// stars at sqrt(3) d_rho (1.21 a, two floor beads of one star).
  double second_max = 2.5e-3;
  /// A second-peak candidate must rise at least this far above the deeper side of the
  /// valleys that separate it from higher ground (topographic prominence, in units of g) [1],
  /// so that the ripples of a flat, noisy g are not taken for a peak.
  double min_prominence = 0.1;
};

/// The first two peaks of g(rho), positions at bin centres and heights of the smoothed g;
/// NaN where not found (null in JSON).
struct GPeaks {
  double rho1 = std::numeric_limits<double>::quiet_NaN();  ///< first-peak position [m]
  double g1 = std::numeric_limits<double>::quiet_NaN();    ///< its height (smoothed g) [1]
  double rho2 = std::numeric_limits<double>::quiet_NaN();  ///< second-peak position [m]
  double g2 = std::numeric_limits<double>::quiet_NaN();    ///< its height (smoothed g) [1]
  double drho = std::numeric_limits<double>::quiet_NaN();  ///< the d_rho used [m] (NaN: none given)

  /// rho_2 / d_rho [1]: 2 for zigzag chains, sqrt(3) for stars (NaN without both).
  double rho2_over_drho() const { return drho > 0.0 ? rho2 / drho : std::numeric_limits<double>::quiet_NaN(); }
  /// g_1 / g_2 [1]: about 4 in the chains of h/a = 1.6-1.8 (Sec. IV).
  double ratio() const { return g1 / g2; }
};

/// g smoothed with the triangular kernel of half width half_width [m] (see PeakOptions),
/// normalised by the weights inside the range at its ends.
std::vector<double> smooth_g(const PairCorrelation& g, double half_width);

/// The first two peaks of g (Sec. IV: at h/a = 1.6-1.8 the peaks of one chain's neighbours
/// lie d_rho apart, the first about four times higher than the second).  On the smoothed g
/// (smooth_g), a local maximum is a bin higher than the bin before it after which the curve
/// falls, at once or past a plateau of equal bins (the plateau's first bin is the peak); the
/// first and last bins never are.
///  1. First peak: the highest local maximum within d_rho +- first_window (when drho > 0),
///     else within [first_lo, first_hi].  None: every field NaN but drho.
///  2. Second peak: the highest local maximum in (rho_1 + second_gap, second_max] whose
///     prominence is at least min_prominence.
/// drho [m] is the mean horizontal first-neighbour distance of the same samples (Fig. 6).
GPeaks g_peaks(const PairCorrelation& g, double drho, const PeakOptions& opt = {});

// ---------------------------------------------------------------------------------------
// The idealized system (Sec. V, Eq. 10-11)
// ---------------------------------------------------------------------------------------

}  // namespace magbeads::sim
