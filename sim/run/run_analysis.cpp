#include "sim/run/run_analysis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "sim/io/checkpoint.hpp"
#include "sim/run/run.hpp"

namespace magbeads::sim {

namespace {
constexpr double kPi = constants::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// JSON has no NaN: missing numbers are null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Mean and population standard deviation of a list (NaN, NaN when empty).  Two passes: the
// deviations are summed about the mean, so equal samples give a deviation at rounding level
// (one pass, E[x^2] - m^2, cancels to ~1e-9 of the mean's size).
std::pair<double, double> mean_std(const std::vector<double>& v) {
  if (v.empty()) return {kNaN, kNaN};
  const double n = static_cast<double>(v.size());
  double s1 = 0;
  for (double x : v) s1 += x;
  const double m = s1 / n;
  double s2 = 0;
  for (double x : v) s2 += (x - m) * (x - m);
  return {m, std::sqrt(s2 / n)};
}

// Full-precision CSV number.
std::string csv(double v) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}
}  // namespace

// ---------------------------------------------------------------------------------------
// Velocity PDF (Fig. 3)

VelocityHistogram::VelocityHistogram(double bin_width, double range) : bin(bin_width), max(range) {
  if (!(bin_width > 0) || !(range > 0) || !std::isfinite(range / bin_width))
    throw std::invalid_argument("VelocityHistogram: bin width and range must be > 0");
  counts.assign(static_cast<std::size_t>(std::ceil(2.0 * range / bin_width)), 0.0);
}

void VelocityHistogram::add(double v) {
  ++samples;
  s1 += v, s2 += v * v, s3 += v * v * v, s4 += v * v * v * v;
  const double k = std::floor((v + max) / bin);
  if (!(k >= 0) || k >= static_cast<double>(counts.size())) {
    ++outside;
    return;
  }
  counts[static_cast<std::size_t>(k)] += 1.0;
}

double VelocityHistogram::pdf(std::size_t k) const {
  return samples > 0 ? counts[k] / (static_cast<double>(samples) * bin) : 0.0;
}

namespace {
// The Poisson log-likelihood, up to a constant, of counts c_k with ln lambda_k = beta . (1, x_k, x_k^2).
double poisson_loglik(const std::vector<double>& c, const std::vector<double>& x, const Eigen::Vector3d& beta) {
  double l = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double eta = beta(0) + x[k] * (beta(1) + x[k] * beta(2));
    l += c[k] * eta - std::exp(eta);
  }
  return l;
}

// The samples' moments and their standard errors (as if the samples were independent).
void sample_moments(const VelocityHistogram& h, GaussianFit& f) {
  if (h.samples <= 0) return;
  const double n = static_cast<double>(h.samples);
  const double m = h.s1 / n, m2 = h.s2 / n, m3 = h.s3 / n, m4 = h.s4 / n;
  const double var = std::max(0.0, m2 - m * m);
  const double c4 = m4 - 4 * m * m3 + 6 * m * m * m2 - 3 * m * m * m * m;
  f.moment_mean = m;
  f.moment_std = std::sqrt(var);
  f.kurtosis = var > 0 ? c4 / (var * var) : kNaN;
  f.moment_mean_err = f.moment_std / std::sqrt(n);
  // Var(s^2) = (mu4 - sigma^4) / n, so SE(s) = s sqrt((kurtosis - 1) / (4 n)).
  f.moment_std_err =
      std::isfinite(f.kurtosis) ? f.moment_std * std::sqrt(std::max(0.0, f.kurtosis - 1.0) / (4.0 * n)) : 0.0;
}

// Text of a velocity in cm/s with 3 significant digits, for the check's messages.
std::string cm_per_s(double v) {
  std::ostringstream o;
  o << std::setprecision(3) << v * 100.0;
  return o.str();
}

// The fit against the moments: ok, or `problem` says what disagrees.
void check_fit(const VelocityHistogram& h, GaussianFit& f) {
  const double mean_tol = 3.0 * std::hypot(f.mean_err, f.moment_mean_err);
  const double binned_std = std::sqrt(f.moment_std * f.moment_std + h.bin * h.bin / 12.0);
  const double sigma_tol = 3.0 * std::hypot(f.sigma_err, f.moment_std_err);
  std::string why;
  if (!(std::fabs(f.mean - f.moment_mean) <= mean_tol))
    why = "the fitted mean " + cm_per_s(f.mean) + " cm/s differs from the samples' " + cm_per_s(f.moment_mean) +
          " cm/s by more than three standard errors (" + cm_per_s(mean_tol) + " cm/s)";
  if (!(std::fabs(f.sigma - binned_std) <= sigma_tol))
    why += std::string(why.empty() ? "" : "; ") + "the fitted sigma " + cm_per_s(f.sigma) +
           " cm/s differs from the samples' standard deviation " + cm_per_s(f.moment_std) + " cm/s (" +
           cm_per_s(binned_std) + " cm/s with the bin's width) by more than three standard errors (" +
           cm_per_s(sigma_tol) + " cm/s)";
  if (!why.empty() && h.outside > 0)
    why += "; " + std::to_string(h.outside) + " of the " + std::to_string(h.samples) +
           " samples lie outside the histogram's range +-" + cm_per_s(h.max) + " cm/s (velocity_max)";
  f.ok = why.empty();
  f.problem = why;
}
}  // namespace

GaussianFit fit_gaussian(const VelocityHistogram& h) {
  GaussianFit f;
  sample_moments(h, f);
  // The histogram in units of the bin width (x_k), which keeps the Newton steps well conditioned.
  const std::size_t nb = h.counts.size();
  std::vector<double> x(nb);
  double total = 0.0, first = 0.0;
  for (std::size_t k = 0; k < nb; ++k) {
    x[k] = h.centre(k) / h.bin;
    total += h.counts[k], first += h.counts[k] * x[k];
    f.bins_used += h.counts[k] > 0;
  }
  if (f.bins_used < 3) {
    f.problem = "fewer than 3 non-empty bins";
    return f;
  }
  double second = 0.0;
  for (std::size_t k = 0; k < nb; ++k) second += h.counts[k] * (x[k] - first / total) * (x[k] - first / total);
  const double mu0 = first / total, var0 = second / total;
  // Start from the Gaussian of the binned samples' moments, then Newton steps on the Poisson
  // likelihood: the information A = sum lambda phi phi^T (positive definite for >= 3 bins),
  // the score g = sum (c - lambda) phi, solved by Cholesky.  The likelihood is concave in beta,
  // so halving a step that lowers it always ends in one that does not.
  Eigen::Vector3d beta(std::log(total / std::sqrt(2.0 * kPi * var0)) - mu0 * mu0 / (2.0 * var0), mu0 / var0,
                       -1.0 / (2.0 * var0));
  double loglik = poisson_loglik(h.counts, x, beta);
  Eigen::Matrix3d info;
  bool converged = false;
  for (int iter = 0; iter < 100; ++iter) {
    info.setZero();
    Eigen::Vector3d score = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < nb; ++k) {
      const Eigen::Vector3d phi(1.0, x[k], x[k] * x[k]);
      const double lambda = std::exp(beta.dot(phi));
      info += lambda * phi * phi.transpose();
      score += (h.counts[k] - lambda) * phi;
    }
    const Eigen::LLT<Eigen::Matrix3d> llt(info);
    if (llt.info() != Eigen::Success) break;
    const Eigen::Vector3d step = llt.solve(score);
    // The Newton decrement g . A^-1 g / 2 bounds how far below the maximum the likelihood is.
    if (score.dot(step) < 1e-12 * total) {
      converged = true;
      break;
    }
    double t = 1.0, next = -std::numeric_limits<double>::infinity();
    for (int half = 0; half < 40; ++half, t *= 0.5)
      if ((next = poisson_loglik(h.counts, x, beta + t * step)) >= loglik) break;
    if (!(next >= loglik)) break;
    beta += t * step, loglik = next;
  }
  if (!converged) {
    f.problem = "the likelihood's maximum was not found (no convergence in 100 Newton steps)";
    return f;
  }
  if (!(beta(2) < 0)) {
    f.problem = "the fitted log-parabola opens upwards";
    return f;
  }
  // mu = -b1 / 2 b2, sigma = (-2 b2)^(-1/2); their variances J A^-1 J^T from the information A
  // at the maximum (the loop ends before stepping from it).
  const Eigen::LLT<Eigen::Matrix3d> cov(info);
  const Eigen::Vector3d dmu(0.0, -1.0 / (2.0 * beta(2)), beta(1) / (2.0 * beta(2) * beta(2)));
  const Eigen::Vector3d dsigma(0.0, 0.0, std::pow(-2.0 * beta(2), -1.5));
  f.mean = -beta(1) / (2.0 * beta(2)) * h.bin;
  f.sigma = std::sqrt(-1.0 / (2.0 * beta(2))) * h.bin;
  f.mean_err = std::sqrt(std::max(0.0, dmu.dot(cov.solve(dmu)))) * h.bin;
  f.sigma_err = std::sqrt(std::max(0.0, dsigma.dot(cov.solve(dsigma)))) * h.bin;
  f.fitted = std::isfinite(f.mean) && std::isfinite(f.sigma);
  if (!f.fitted) {
    f.problem = "the fit gave a non-finite mean or width";
    return f;
  }
  check_fit(h, f);
  return f;
}

// ---------------------------------------------------------------------------------------
// RunAnalysis

RunAnalysis::RunAnalysis(const Params& p)
    : p_(p),
      vel_(p.analysis.velocity_pdf),
      structural_(p.analysis.structure || p.analysis.g_rho || p.analysis.theta),
      vx_(p.analysis.velocity_bin, p.analysis.velocity_max),
      vy_(p.analysis.velocity_bin, p.analysis.velocity_max) {
  const double dt = p.run.dt;
  vel_every_ = std::max<std::int64_t>(1, std::llround(p.analysis.velocity_interval / dt));
  struct_every_ = std::max<std::int64_t>(1, std::llround(p.analysis.interval / dt));
  // The window is the last analysis.window of the run (0: all of it), in whole steps.
  const double t0 = p.analysis.window > 0 ? std::max(0.0, p.run.duration - p.analysis.window) : 0.0;
  first_step_ = static_cast<std::int64_t>(std::ceil(t0 / dt - 1e-9));
}

PairCorrelation RunAnalysis::average_or_empty(const std::vector<PairCorrelation>& gs) {
  return gs.empty() ? PairCorrelation{} : average(gs);
}

std::int64_t RunAnalysis::next_due(std::int64_t step) const {
  const std::int64_t from = std::max(step + 1, first_step_);
  auto next = [&](std::int64_t every) { return (from + every - 1) / every * every; };
  std::int64_t due = INT64_MAX;
  if (vel_) due = std::min(due, next(vel_every_));
  if (structural_) due = std::min(due, next(struct_every_));
  return due;
}

void RunAnalysis::sample(const World& w, std::int64_t step) {
  if (step < first_step_) return;
  if (vel_ && step % vel_every_ == 0) {
    const State& s = w.state();
    const double f = p_.output.central_fraction;
    const double x0 = 0.5 * (1 - f) * p_.cell.lx, x1 = 0.5 * (1 + f) * p_.cell.lx;
    const double y0 = 0.5 * (1 - f) * p_.cell.ly, y1 = 0.5 * (1 + f) * p_.cell.ly;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (p_.analysis.velocity_central && (s.x[i] < x0 || s.x[i] > x1 || s.y[i] < y0 || s.y[i] > y1)) continue;
      vx_.add(s.vx[i]);
      vy_.add(s.vy[i]);
    }
  }
  if (structural_ && step % struct_every_ == 0) sample_structure(w);
}

void RunAnalysis::sample_structure(const World& w) {
  const Snapshot snap = take_snapshot(w, false);
  const AnalysisParams& ap = p_.analysis;
  const Neighbours nb = first_neighbours(snap, ap.contact_tol);
  const Chains ch = chains(snap, nb);
  const std::vector<Triangle> tris = upright_triangles(snap, nb, ch);
  std::vector<Wedge> ws;
  if (ap.theta || ap.structure) ws = wedges(snap, tris);
  if (ap.structure) {
    StructureRow r;
    r.t = snap.time;
    r.b = snap.b;
    r.d = neighbour_distances(snap, nb);
    r.nc = ch.mean;
    r.nc_std = ch.std_dev;
    r.nc_bead = ch.bead_mean;
    r.chains = ch.count();
    r.triangles = static_cast<int>(tris.size());
    r.wedges = static_cast<int>(ws.size());
    r.buckled = buckled_measures(snap, nb, ch, tris, p_.cell.sandpaper_thickness);
    rows_.push_back(r);
  }
  if (ap.g_rho) {
    PairCorrelationOptions opt;
    opt.bin_width = ap.g_rho_bin;
    opt.rho_max = ap.g_rho_max;
    g_.push_back(pair_correlation(snap, opt));
    if (ap.structure) rows_.back().peaks = g_peaks(g_.back(), rows_.back().d.pairs > 0 ? rows_.back().d.drho : kNaN);
    const std::vector<int> tops = triangle_top_beads(snap, ch);
    if (tops.size() >= 2) g_top_.push_back(pair_correlation(snap, opt, tops));
  }
  if (ap.theta)
    for (const Wedge& wd : ws) wedges_.push_back(WedgeRow{snap.time, wd.theta_deg, wd.opening_deg, wd.domain});
}

// ---------------------------------------------------------------------------------------
// Checkpoint state

namespace {
// Counts the values fields() visits (a vector counts once): the shape of a record, stored
// with the samples so that a checkpoint written by a build whose records have other fields is
// refused instead of misread.
struct FieldCounter {
  std::uint32_t n = 0;
  template <class T>
  void operator()(const T&) {
    ++n;
  }
};
template <class R>
std::uint32_t field_count(R r) {
  FieldCounter c;
  if constexpr (requires { r.fields(c); })
    r.fields(c);
  else
    visit_fields(r, c);
  return c.n;
}

constexpr char kStateTag[8] = {'a', 'n', 'a', 'l', 'y', 's', 'i', 's'};
}  // namespace

template <class F>
void RunAnalysis::state_fields(F&& f) {
  f(vx_), f(vy_), f(rows_), f(wedges_), f(g_), f(g_top_);
}

std::string RunAnalysis::save_state() const {
  ByteWriter w;
  w.out.append(kStateTag, sizeof kStateTag);
  // The shape of every record, then the samples.
  w(field_count(VelocityHistogram(1.0, 1.0))), w(field_count(StructureRow{})), w(field_count(WedgeRow{})),
      w(field_count(PairCorrelation{}));
  const_cast<RunAnalysis*>(this)->state_fields(w);  // the writer only reads
  return w.out;
}

void RunAnalysis::load_state(const std::string& bytes, const std::string& name) {
  if (bytes.size() < sizeof kStateTag || std::memcmp(bytes.data(), kStateTag, sizeof kStateTag) != 0)
    throw CheckpointError(
        name +
        ": the checkpoint holds no analysis samples (written by a run without analysis, or by an older magbeads)");
  ByteReader r{bytes, name, sizeof kStateTag};
  std::uint32_t nh = 0, ns = 0, nw = 0, ng = 0;
  r(nh), r(ns), r(nw), r(ng);
  if (nh != field_count(VelocityHistogram(1.0, 1.0)) || ns != field_count(StructureRow{}) ||
      nw != field_count(WedgeRow{}) || ng != field_count(PairCorrelation{}))
    throw CheckpointError(name +
                          ": the checkpoint's analysis samples have other fields than this magbeads writes; rerun");
  RunAnalysis t = *this;
  t.state_fields(r);
  if (r.pos != bytes.size()) throw CheckpointError(name + ": trailing bytes in the checkpoint's analysis samples");
  if (t.vx_.counts.size() != vx_.counts.size() || t.vy_.counts.size() != vy_.counts.size() || t.vx_.bin != vx_.bin ||
      t.vx_.max != vx_.max)
    throw CheckpointError(name + ": the checkpoint's velocity histograms have other bins than the scene's analysis");
  *this = std::move(t);
}

std::vector<std::string> RunAnalysis::files() const {
  std::vector<std::string> f;
  if (vel_) f.push_back("velocity_pdf.csv");
  if (p_.analysis.structure) f.push_back("structure.csv");
  if (p_.analysis.g_rho) f.push_back("g_rho.csv");
  if (p_.analysis.theta) f.insert(f.end(), {"theta.csv", "wedges.csv"});
  return f;
}

std::string RunAnalysis::structure_csv_header() {
  std::ostringstream o;
  o << "t_s,B_T,dz_m,dz_std_m,drho_m,drho_std_m,dz_over_a,drho_over_a,pairs,N_c,N_c_std,N_c_bead,chains,"
       "triangles,wedges,lid_beads,lid_fraction,stars,star_beads,star_bead_fraction,upright_fraction";
  for (int k = 1; k < chain_size_bins; ++k) o << ",chain_size_" << k;
  o << ",chain_size_" << chain_size_bins
    << "_or_more,long_chain_beads,g_peak1_over_a,g_peak1_height,"
       "g_peak2_over_a,g_peak2_height,g_peak2_over_drho,g_peak_ratio";
  return o.str();
}

std::string RunAnalysis::structure_csv_row(const StructureRow& r, double a) {
  std::ostringstream o;
  o << csv(r.t) << "," << csv(r.b) << "," << csv(r.d.dz) << "," << csv(r.d.dz_std) << "," << csv(r.d.drho) << ","
    << csv(r.d.drho_std) << "," << csv(r.d.dz / a) << "," << csv(r.d.drho / a) << "," << r.d.pairs << "," << csv(r.nc)
    << "," << csv(r.nc_std) << "," << csv(r.nc_bead) << "," << r.chains << "," << r.triangles << "," << r.wedges;
  const BuckledMeasures& m = r.buckled;
  o << "," << m.lid_beads << "," << csv(m.lid_fraction) << "," << m.stars << "," << m.star_beads << ","
    << csv(m.star_bead_fraction) << "," << csv(m.upright_fraction);
  for (const int c : m.chain_sizes) o << "," << c;
  const GPeaks& g = r.peaks;
  o << "," << m.long_chain_beads << "," << csv(g.rho1 / a) << "," << csv(g.g1) << "," << csv(g.rho2 / a) << ","
    << csv(g.g2) << "," << csv(g.rho2_over_drho()) << "," << csv(g.ratio());
  return o.str();
}

void RunAnalysis::write(const std::string& outdir) const {
  const std::string dir = outdir + "/";
  const double a = p_.bead.diameter;
  if (vel_) {
    const GaussianFit fx = fit_gaussian(vx_), fy = fit_gaussian(vy_);
    auto gauss = [](const GaussianFit& f, double v) {
      if (!f.ok) return kNaN;
      const double u = (v - f.mean) / f.sigma;
      return std::exp(-0.5 * u * u) / (std::sqrt(2.0 * kPi) * f.sigma);
    };
    std::ostringstream o;
    o << "v_m_per_s,pdf_vx_s_per_m,pdf_vy_s_per_m,gauss_vx_s_per_m,gauss_vy_s_per_m,count_vx,count_vy\n";
    for (std::size_t k = 0; k < vx_.counts.size(); ++k) {
      const double v = vx_.centre(k);
      o << csv(v) << "," << csv(vx_.pdf(k)) << "," << csv(vy_.pdf(k)) << "," << csv(gauss(fx, v)) << ","
        << csv(gauss(fy, v)) << "," << vx_.counts[k] << "," << vy_.counts[k] << "\n";
    }
    write_file_atomic(dir + "velocity_pdf.csv", o.str());
  }
  if (p_.analysis.structure) {
    std::ostringstream o;
    o << structure_csv_header() << "\n";
    for (const auto& r : rows_) o << structure_csv_row(r, a) << "\n";
    write_file_atomic(dir + "structure.csv", o.str());
  }
  if (p_.analysis.g_rho) {
    const PairCorrelation g = g_rho(), gt = g_top();
    std::ostringstream o;
    o << "rho_m,rho_over_a,g,g_std,g_top,g_top_std\n";
    for (std::size_t k = 0; k < g.rho.size(); ++k) {
      const bool top = k < gt.g.size();
      o << csv(g.rho[k]) << "," << csv(g.rho[k] / a) << "," << csv(g.g[k]) << "," << csv(g.g_std[k]) << ","
        << csv(top ? gt.g[k] : kNaN) << "," << csv(top ? gt.g_std[k] : kNaN) << "\n";
    }
    write_file_atomic(dir + "g_rho.csv", o.str());
  }
  if (p_.analysis.theta) {
    // Histograms of theta on [0, 360) and of the opening angle on [0, 180], one row per bin.
    const double w = p_.analysis.theta_bin * 180.0 / kPi;
    const std::size_t nt = static_cast<std::size_t>(std::ceil(360.0 / w - 1e-9));
    std::vector<double> th(nt, 0.0), op(nt, 0.0);
    std::vector<std::array<double, 3>> th_dom(nt, {0, 0, 0});
    for (const auto& r : wedges_) {
      const std::size_t k = std::min(nt - 1, static_cast<std::size_t>(r.theta_deg / w));
      th[k] += 1;
      if (r.domain >= 0 && r.domain < 3) th_dom[k][static_cast<std::size_t>(r.domain)] += 1;
      op[std::min(nt - 1, static_cast<std::size_t>(r.opening_deg / w))] += 1;
    }
    const double n = static_cast<double>(wedges_.size());
    std::ostringstream o;
    o << "angle_lo_deg,angle_hi_deg,theta_count,theta_pdf_per_deg,theta_domain0,theta_domain1,theta_domain2,"
         "opening_count,opening_pdf_per_deg\n";
    for (std::size_t k = 0; k < nt; ++k)
      o << csv(k * w) << "," << csv(std::min(360.0, (k + 1) * w)) << "," << th[k] << ","
        << csv(n > 0 ? th[k] / (n * w) : 0.0) << "," << th_dom[k][0] << "," << th_dom[k][1] << "," << th_dom[k][2]
        << "," << op[k] << "," << csv(n > 0 ? op[k] / (n * w) : 0.0) << "\n";
    write_file_atomic(dir + "theta.csv", o.str());
    std::ostringstream ow;
    ow << "t_s,theta_deg,opening_deg,domain\n";
    for (const auto& r : wedges_)
      ow << csv(r.t) << "," << csv(r.theta_deg) << "," << csv(r.opening_deg) << "," << r.domain << "\n";
    write_file_atomic(dir + "wedges.csv", ow.str());
  }
}

namespace {
using StructureRow = RunAnalysis::StructureRow;
using WedgeRow = RunAnalysis::WedgeRow;

// The Gaussian fit and moments of one velocity component.
nlohmann::json velocity_component_json(const VelocityHistogram& h) {
  const GaussianFit f = fit_gaussian(h);
  auto if_ok = [&](double v) { return f.ok ? number(v) : nlohmann::json(); };
  return nlohmann::json{{"fit_sigma_m_per_s", if_ok(f.sigma)},
                        {"fit_mean_m_per_s", if_ok(f.mean)},
                        {"fit_sigma_err_m_per_s", if_ok(f.sigma_err)},
                        {"fit_mean_err_m_per_s", if_ok(f.mean_err)},
                        {"fit_status", f.ok ? std::string("ok") : "failed: " + f.problem},
                        {"std_m_per_s", number(f.moment_std)},
                        {"mean_m_per_s", number(f.moment_mean)},
                        {"std_err_m_per_s", number(f.moment_std_err)},
                        {"mean_err_m_per_s", number(f.moment_mean_err)},
                        {"kurtosis", number(f.kurtosis)},
                        {"fit_bins", f.bins_used},
                        {"outside_range", h.outside}};
}

nlohmann::json velocity_json(const AnalysisParams& ap, const VelocityHistogram& vx, const VelocityHistogram& vy) {
  return {{"file", "velocity_pdf.csv"},         {"region", ap.velocity_central ? "central" : "all"},
          {"interval_s", ap.velocity_interval}, {"samples", vx.samples},
          {"vx", velocity_component_json(vx)},  {"vy", velocity_component_json(vy)}};
}

// Neighbour distances (over the samples with pairs), N_c and triangles: means, mean spreads
// and standard deviations over the samples.
nlohmann::json distances_json(const std::vector<StructureRow>& rows, double a) {
  std::vector<double> dz, drho, dzs, drhos, nc, ncs, tri;
  for (const auto& r : rows) {
    if (r.d.pairs > 0) {
      dz.push_back(r.d.dz / a), drho.push_back(r.d.drho / a);
      dzs.push_back(r.d.dz_std / a), drhos.push_back(r.d.drho_std / a);
    }
    nc.push_back(r.nc), ncs.push_back(r.nc_std), tri.push_back(r.triangles);
  }
  const auto [dzm, dzsd] = mean_std(dz);
  const auto [drm, drsd] = mean_std(drho);
  const auto [ncm, ncsd] = mean_std(nc);
  const auto [trm, trsd] = mean_std(tri);
  return {{"dz_over_a", number(dzm)},
          {"dz_spread_over_a", number(mean_std(dzs).first)},
          {"dz_sample_std_over_a", number(dzsd)},
          {"drho_over_a", number(drm)},
          {"drho_spread_over_a", number(mean_std(drhos).first)},
          {"drho_sample_std_over_a", number(drsd)},
          {"N_c", number(ncm)},
          {"N_c_spread", number(mean_std(ncs).first)},
          {"N_c_sample_std", number(ncsd)},
          {"triangles", number(trm)}};
}

// Stars, lid fraction, upright fraction, chain sizes (Sec. III): means and standard
// deviations over the samples.
nlohmann::json buckled_json(const std::vector<StructureRow>& rows) {
  std::vector<double> lid, stars, star_beads, upright;
  std::array<std::vector<double>, chain_size_bins> sizes;
  for (const auto& r : rows) {
    lid.push_back(r.buckled.lid_fraction), stars.push_back(r.buckled.stars);
    star_beads.push_back(r.buckled.star_bead_fraction), upright.push_back(r.buckled.upright_fraction);
    for (int k = 0; k < chain_size_bins; ++k) sizes[k].push_back(r.buckled.chain_sizes[k]);
  }
  nlohmann::json size_mean = nlohmann::json::array(), size_std = nlohmann::json::array();
  for (const auto& v : sizes) {
    const auto [m, sd] = mean_std(v);
    size_mean.push_back(number(m)), size_std.push_back(number(sd));
  }
  const auto [lidm, lidsd] = mean_std(lid);
  const auto [stm, stsd] = mean_std(stars);
  const auto [sbm, sbsd] = mean_std(star_beads);
  const auto [upm, upsd] = mean_std(upright);
  return {{"lid_fraction", number(lidm)},
          {"lid_fraction_sample_std", number(lidsd)},
          {"stars", number(stm)},
          {"stars_sample_std", number(stsd)},
          {"star_bead_fraction", number(sbm)},
          {"star_bead_fraction_sample_std", number(sbsd)},
          {"upright_fraction", number(upm)},
          {"upright_fraction_sample_std", number(upsd)},
          {"chain_size_counts", size_mean},
          {"chain_size_counts_sample_std", size_std}};
}

// The structure block: the samples' measures beside the model's (Eq. 9, the lid threshold).
nlohmann::json structure_json(const Params& p, const std::vector<StructureRow>& rows) {
  const double a = p.bead.diameter;
  nlohmann::json j = {{"file", "structure.csv"},
                      {"samples", rows.size()},
                      {"contact_tol", p.analysis.contact_tol},
                      {"h_over_a", p.cell.h / a},
                      {"eq9_dz_over_a", number(eq9_dz_over_a(p.cell.h / a, p.cell.sandpaper_thickness / a))},
                      {"eq9_drho_over_a", number(eq9_drho_over_a(p.cell.h / a, p.cell.sandpaper_thickness / a))},
                      {"lid_threshold_over_a", lid_threshold(p.cell.h, p.cell.sandpaper_thickness) / a}};
  j.update(distances_json(rows, a));
  j.update(buckled_json(rows));
  return j;
}

nlohmann::json g_rho_json(const Params& p, const std::vector<StructureRow>& rows, const PairCorrelation& g,
                          const PairCorrelation& gt) {
  const double a = p.bead.diameter;
  const double phi = static_cast<double>(p.init.n) * kPi * a * a / (4.0 * p.cell.lx * p.cell.ly);
  // The first two peaks of the window-averaged g, d_rho the mean over the same samples
  // (structure rows; without analysis.structure none, and the first peak's fallback range).
  std::vector<double> drho;
  for (const auto& r : rows)
    if (r.d.pairs > 0) drho.push_back(r.d.drho);
  const GPeaks pk = g_peaks(g, drho.empty() ? kNaN : mean_std(drho).first);
  return {{"file", "g_rho.csv"},
          {"samples", g.samples},
          {"top_samples", gt.samples},
          {"first_peak_over_a", number(g.samples ? peak_position(g, 0.5 * a, 1.6 * a) / a : kNaN)},
          {"top_first_peak_over_a", number(gt.samples ? peak_position(gt, 1.5 * a, 3.2 * a) / a : kNaN)},
          {"eq10_mesh_over_a", number(eq10_mesh_over_a(phi))},
          {"g_peak_drho_over_a", number(pk.drho / a)},
          {"g_peak1_over_a", number(pk.rho1 / a)},
          {"g_peak1_height", number(pk.g1)},
          {"g_peak2_over_a", number(pk.rho2 / a)},
          {"g_peak2_height", number(pk.g2)},
          {"g_peak2_over_drho", number(pk.rho2_over_drho())},
          {"g_peak_ratio", number(pk.ratio())}};
}

nlohmann::json theta_json(const std::vector<WedgeRow>& wedges) {
  // Six sectors centred on multiples of 60 deg: count and circular mean of each.
  std::array<double, 6> cnt{}, sx{}, sy{};
  std::array<double, 3> dom{};
  std::vector<double> open;
  for (const auto& r : wedges) {
    const int k = static_cast<int>(std::floor(std::fmod(r.theta_deg + 30.0, 360.0) / 60.0)) % 6;
    cnt[k] += 1;
    sx[k] += std::cos(r.theta_deg * kPi / 180.0), sy[k] += std::sin(r.theta_deg * kPi / 180.0);
    if (r.domain >= 0 && r.domain < 3) dom[r.domain] += 1;
    open.push_back(r.opening_deg);
  }
  nlohmann::json peaks = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) {
    double m = cnt[k] > 0 ? std::atan2(sy[k], sx[k]) * 180.0 / kPi : kNaN;
    if (m < 0) m += 360.0;
    peaks.push_back({{"centre_deg", 60 * k}, {"count", cnt[k]}, {"mean_deg", number(m)}});
  }
  const auto [om, osd] = mean_std(open);
  return {{"file", "theta.csv"}, {"wedges_file", "wedges.csv"},    {"wedges", wedges.size()},
          {"sectors", peaks},    {"opening_mean_deg", number(om)}, {"opening_std_deg", number(osd)},
          {"domain_counts", dom}};
}
}  // namespace

std::string RunAnalysis::summary_json() const {
  const AnalysisParams& ap = p_.analysis;
  nlohmann::json j;
  j["window_s"] = ap.window;
  j["from_t_s"] = static_cast<double>(first_step_) * p_.run.dt;
  if (vel_) j["velocity_pdf"] = velocity_json(ap, vx_, vy_);
  if (ap.structure) j["structure"] = structure_json(p_, rows_);
  if (ap.g_rho) j["g_rho"] = g_rho_json(p_, rows_, g_rho(), g_top());
  if (ap.theta) j["theta"] = theta_json(wedges_);
  return j.dump();
}

}  // namespace magbeads::sim
