// Design note: the paper's observables computed during a run (scene section `analysis:`).
//
// A run samples on two cadences, both only inside the averaging window at its end
// (analysis.window, the last 2 s as in the paper; 0 = the whole run):
//   * every analysis.velocity_interval: v_x, v_y of every bead (or of the central region's,
//     analysis.velocity_central) into two histograms (Fig. 3);
//   * every analysis.interval: one snapshot's structure (analysis.hpp): d_z, d_rho, N_c,
//     contacts and triangles (Figs. 6-7), g(rho) and its top-bead variant (Fig. 8), the
//     wedges' theta and opening angles (Fig. 10); the lid fraction, stars, chain-size
//     histogram, upright fraction and the first two peaks of g(rho) (Sec. III-IV).
// Only what the scene switches on is computed.  At the end, write() puts velocity_pdf.csv,
// structure.csv, g_rho.csv, theta.csv and wedges.csv into the run folder, and
// summary_json() the numbers that summary.json reports under "analysis".
// A checkpoint carries every sample taken so far (save_state(), load_state()), so a run
// with analysis resumes bit for bit.  Each record lists its fields once, in fields(f), which
// both directions of the checkpoint codec use (sim/io/checkpoint.hpp): a new field of a record is
// one more f(...) there.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/analysis/analysis.hpp"
#include "sim/model/params.hpp"
#include "sim/physics/world.hpp"

namespace magbeads::sim {

/// Histogram of one velocity component on [-max, max] with its raw moments (Fig. 3).
struct VelocityHistogram {
  double bin = 0.0;                               ///< bin width [m/s]
  double max = 0.0;                               ///< range [-max, max] [m/s]
  std::vector<double> counts;                     ///< samples per bin, bin k = [-max + k bin, -max + (k+1) bin)
  std::int64_t samples = 0;                       ///< every sample, those outside the range included
  std::int64_t outside = 0;                       ///< samples with |v| >= max (counted in the moments, not the bins)
  double s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0;  ///< sums of v, v^2, v^3, v^4 [(m/s)^k]

  /// Empty histogram of ceil(2 max / bin) bins.  Throws std::invalid_argument unless bin, max > 0.
  VelocityHistogram(double bin_width, double range);
  /// Adds one sample v [m/s].
  void add(double v);
  /// Bin centre k [m/s].
  double centre(std::size_t k) const { return -max + (static_cast<double>(k) + 0.5) * bin; }
  /// PDF of bin k [s/m]: counts_k / (samples bin), so the PDF integrates to the in-range fraction.
  double pdf(std::size_t k) const;
  /// Calls f on every field (checkpoints read and write the histogram through this list).
  template <class F>
  void fields(F&& f) {
    f(bin), f(max), f(counts), f(samples), f(outside), f(s1), f(s2), f(s3), f(s4);
  }
};

/// Calls f on every field of one sample's g(rho) (checkpoints read and write it through this list).
template <class F>
void visit_fields(PairCorrelation& g, F&& f) {
  f(g.bin_width), f(g.rho), f(g.g), f(g.g_std), f(g.samples);
}

/// Gaussian fit of a velocity histogram and its moments, with the check of one against the other.
struct GaussianFit {
  double mean = 0.0;             ///< fitted centre mu [m/s]
  double sigma = 0.0;            ///< fitted width sigma [m/s]
  double mean_err = 0.0;         ///< standard error of mu from the fit's Poisson information [m/s]
  double sigma_err = 0.0;        ///< standard error of sigma, likewise [m/s]
  double moment_mean = 0.0;      ///< sample mean [m/s]
  double moment_std = 0.0;       ///< sample standard deviation [m/s]
  double moment_mean_err = 0.0;  ///< its standard error, moment_std / sqrt(samples) [m/s]
  double moment_std_err = 0.0;   ///< standard error of moment_std, moment_std sqrt((kurtosis - 1) / (4 samples)) [m/s]
  double kurtosis = 0.0;         ///< <(v - mean)^4> / <(v - mean)^2>^2 [1]: 3 for a Gaussian, larger for fat tails
  int bins_used = 0;             ///< non-empty bins
  bool fitted = false;           ///< the likelihood has its maximum at a finite mu, sigma (mean, sigma are set)
  bool ok = false;               ///< fitted, and mu and sigma agree with the samples' moments (below)
  std::string problem;           ///< why not ok, in words ("" when ok)
};

/// Fits pdf(v) = exp(-(v - mu)^2 / (2 sigma^2)) / (sqrt(2 pi) sigma) to the histogram by Poisson
/// maximum likelihood: counts_k ~ Poisson(lambda_k), ln lambda_k = b0 + b1 v_k + b2 v_k^2 over every
/// bin (the empty ones say where the PDF is small), by Newton steps started from the samples'
/// moments; mu = -b1 / 2 b2, sigma = sqrt(-1 / 2 b2).  Unlike a least-squares parabola through
/// ln(counts), it is unbiased on sparse histograms (few counts per bin).  Also gives the moments
/// of every sample with their standard errors, and checks the fit against them: the fit is ok
/// only when |mu - mean| and |sigma - sqrt(std^2 + bin^2 / 12)| (binning adds bin^2 / 12 to the
/// variance) are within three standard errors (fit's and moment's in quadrature); otherwise
/// `problem` says which disagrees and by how much (samples outside the histogram's range, bins
/// too coarse, a fit that did not converge).
GaussianFit fit_gaussian(const VelocityHistogram& h);

/// The observables of one run (see the design note).
class RunAnalysis {
 public:
  /// Prepares the histograms and cadences of p.analysis for a run of p.run.duration.
  explicit RunAnalysis(const Params& p);
  /// True when the scene asks for any observable.
  bool enabled() const { return vel_ || structural_; }
  /// Samples what is due after step number `step` of w (t = step dt); cheap when nothing is.
  void sample(const World& w, std::int64_t step);
  /// The first step after `step` at which sample() has something to do (INT64_MAX: none).
  std::int64_t next_due(std::int64_t step) const;
  /// Writes the CSV files of the observables switched on into outdir.
  void write(const std::string& outdir) const;
  /// The names of the files write() writes, in its order (for the run's closing line).
  std::vector<std::string> files() const;
  /// Every sample taken so far, as bytes for a checkpoint (RunCursor::analysis).
  std::string save_state() const;
  /// Continues from save_state()'s bytes, replacing the samples so far.  Throws
  /// CheckpointError (naming `name`) when they are damaged or were written for another
  /// analysis (other observables, bins or record fields).
  void load_state(const std::string& bytes, const std::string& name);
  /// The "analysis" object of summary.json, as JSON text.
  std::string summary_json() const;

  /// One structure.csv row (Figs. 6-7).
  struct StructureRow {
    double t = 0, b = 0;
    NeighbourDistances d;
    double nc = 0, nc_std = 0, nc_bead = 0;
    int chains = 0, triangles = 0, wedges = 0;
    /// Stars, lid fraction, chain sizes, upright fraction (Sec. III, Fig. 5).
    BuckledMeasures buckled;
    /// The first two peaks of this sample's g(rho) with d_rho = d.drho (Sec. IV; NaN without g_rho).
    GPeaks peaks;
    /// Calls f on every field: checkpoints write and read a row through this one list, so a
    /// new field of the row (or of d) is one more f(...) here.
    template <class F>
    void fields(F&& f) {
      f(t), f(b);
      f(d.dz), f(d.dz_std), f(d.drho), f(d.drho_std), f(d.pairs);
      f(nc), f(nc_std), f(nc_bead);
      f(chains), f(triangles), f(wedges);
      f(buckled.beads), f(buckled.lid_beads), f(buckled.lid_fraction), f(buckled.stars), f(buckled.star_beads);
      f(buckled.star_bead_fraction), f(buckled.upright_triangles), f(buckled.upright_fraction);
      for (int& n : buckled.chain_sizes) f(n);
      f(buckled.long_chain_beads);
      f(peaks.rho1), f(peaks.g1), f(peaks.rho2), f(peaks.g2), f(peaks.drho);
    }
  };
  /// The header line of structure.csv.
  static std::string structure_csv_header();
  /// One line of structure.csv (no newline); a [m] divides the lengths given over a.
  static std::string structure_csv_row(const StructureRow& r, double a);
  /// One wedge seen in a sample (Fig. 10).
  struct WedgeRow {
    double t = 0, theta_deg = 0, opening_deg = 0;
    int domain = -1;
    /// Calls f on every field (checkpoints read and write a wedge through this list).
    template <class F>
    void fields(F&& f) {
      f(t), f(theta_deg), f(opening_deg), f(domain);
    }
  };
  const VelocityHistogram& vx() const { return vx_; }
  const VelocityHistogram& vy() const { return vy_; }
  const std::vector<StructureRow>& structure() const { return rows_; }
  const std::vector<WedgeRow>& wedge_rows() const { return wedges_; }
  /// g(rho) averaged over the samples so far (samples = 0 before the first).
  PairCorrelation g_rho() const { return average_or_empty(g_); }
  /// Top-bead g(rho) averaged over the samples that had at least two triangles.
  PairCorrelation g_top() const { return average_or_empty(g_top_); }

 private:
  static PairCorrelation average_or_empty(const std::vector<PairCorrelation>& gs);
  void sample_structure(const World& w);
  /// Calls f on every piece of sampled state, in checkpoint order (save_state(), load_state()).
  template <class F>
  void state_fields(F&& f);

  Params p_;
  bool vel_ = false, structural_ = false;
  std::int64_t vel_every_ = 0, struct_every_ = 0, first_step_ = 0;
  VelocityHistogram vx_, vy_;
  std::vector<StructureRow> rows_;
  std::vector<PairCorrelation> g_, g_top_;
  std::vector<WedgeRow> wedges_;
};

}  // namespace magbeads::sim
