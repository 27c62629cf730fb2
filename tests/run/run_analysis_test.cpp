// Observables during a run (scene section analysis:): the velocity PDF and its Gaussian fit
// on samples with a known answer, the cadence and window of the samples, the files a run
// writes (only those asked for), the analysis keys of the scene loader and the idealized
// initial state of Sec. V (N = 672, the cell from the lattice, periodic, 224 triangles).
#include "sim/run/run_analysis.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/init/init.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/scene.hpp"
#include "sim/model/columns.hpp"
#include "sim/run/run.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

namespace fs = std::filesystem;

std::string all(const std::vector<Diagnostic>& d) {
  std::string s;
  for (const auto& x : d) s += x.str() + "\n";
  return s;
}

std::vector<Diagnostic> errors_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_text(text, "scene.yaml", overrides);
  } catch (const SceneError& e) {
    return e.diagnostics;
  }
  return {};
}

bool has(const std::vector<Diagnostic>& d, const std::string& key, const std::string& part) {
  for (const auto& x : d)
    if (x.key == key && x.message.find(part) != std::string::npos) return true;
  return false;
}

// ---------------------------------------------------------------------------------------
// Velocity PDF (Fig. 3)

TEST(VelocityPdf, GaussianSampleGivesItsSigma) {
  const double sigma = 0.04, mu = 0.003;  // [m/s]
  VelocityHistogram h(0.002, 0.3);
  Rng rng(7);
  for (int i = 0; i < 200000; ++i) h.add(mu + sigma * rng.normal());
  const GaussianFit f = fit_gaussian(h);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.sigma, sigma, 0.01 * sigma);
  EXPECT_NEAR(f.mean, mu, 0.01 * sigma);
  EXPECT_NEAR(f.moment_std, sigma, 0.01 * sigma);
  EXPECT_NEAR(f.kurtosis, 3.0, 0.05);
  // The PDF is normalised: it integrates to the fraction of samples inside the range.
  double integral = 0.0;
  for (std::size_t k = 0; k < h.counts.size(); ++k) integral += h.pdf(k) * h.bin;
  EXPECT_NEAR(integral, 1.0 - static_cast<double>(h.outside) / h.samples, 1e-12);
  EXPECT_EQ(h.samples, 200000);
}

TEST(VelocityPdf, FatTailsShowInTheKurtosis) {
  // Laplace samples (kurtosis 6): the fit still returns a width, the kurtosis flags the tails.
  VelocityHistogram h(0.002, 0.5);
  Rng rng(3);
  for (int i = 0; i < 200000; ++i) {
    const double u = rng.uniform() - 0.5;
    h.add(-0.02 * std::copysign(1.0, u) * std::log(1.0 - 2.0 * std::fabs(u)));
  }
  const GaussianFit f = fit_gaussian(h);
  EXPECT_TRUE(f.ok);
  EXPECT_NEAR(f.kurtosis, 6.0, 0.3);
  EXPECT_NEAR(f.moment_std, 0.02 * std::sqrt(2.0), 0.001);
}

TEST(VelocityPdf, OutOfRangeSamplesAreCountedNotBinned) {
  VelocityHistogram h(0.01, 0.1);
  EXPECT_EQ(h.counts.size(), 20u);
  h.add(0.5);
  h.add(-0.1000001);
  h.add(0.0);
  EXPECT_EQ(h.samples, 3);
  EXPECT_EQ(h.outside, 2);
  EXPECT_EQ(h.counts[10], 1.0);
  EXPECT_FALSE(fit_gaussian(h).ok);  // one bin: nothing to fit
  EXPECT_THROW(VelocityHistogram(0.0, 1.0), std::invalid_argument);
}

TEST(VelocityPdf, SparseHistogramsGiveTheTrueWidth) {
  // 300 samples of a Gaussian five bins wide (a handful of counts per bin): a least-squares
  // parabola through ln(counts) weighted by the counts gave a sigma 12% too wide on average
  // (the bins that fluctuate up weigh more); the Poisson likelihood over every bin does not.
  const double sigma = 0.01, mu = 0.001;  // [m/s]
  double sum = 0.0;
  int ok = 0;
  const int histograms = 200;
  Rng rng(11);
  for (int r = 0; r < histograms; ++r) {
    VelocityHistogram h(0.002, 0.3);
    for (int i = 0; i < 300; ++i) h.add(mu + sigma * rng.normal());
    const GaussianFit f = fit_gaussian(h);
    ASSERT_TRUE(f.fitted);
    sum += f.sigma;
    ok += f.ok;
  }
  EXPECT_NEAR(sum / histograms, sigma, 0.02 * sigma);
  EXPECT_GE(ok, 0.97 * histograms);  // the check rarely fails a fit of Gaussian samples
}

TEST(VelocityPdf, LumpyHistogramOfOneBeadAgreesWithItsMoments) {
  // v_x of the reduced Fig. 3 run (scenes/ci/fig3.yaml: one bead, 10 s, 4 mm/s bins): a bead
  // that few collisions change gives plateaus, not a Gaussian.  The old weighted parabola put
  // its centre at 7.3 cm/s and its width at 8.1 cm/s for samples with mean 0.36 and standard
  // deviation 2.2 cm/s; the fit now agrees with the moments (the samples sit at their bin
  // centres here) and the kurtosis tells that the PDF is flatter than a Gaussian.
  const double counts[] = {11,  240, 307, 518, 602, 309, 405, 542,  269, 488, 447,
                           342, 743, 715, 892, 261, 371, 536, 1296, 604, 103};
  VelocityHistogram h(0.004, 0.3);
  for (std::size_t i = 0; i < std::size(counts); ++i) {
    const double v = h.centre(64 + i);  // -4.2 cm/s ... 3.8 cm/s
    for (int c = 0; c < counts[i]; ++c) h.add(v);
  }
  ASSERT_EQ(h.samples, 10001);
  const GaussianFit f = fit_gaussian(h);
  ASSERT_TRUE(f.ok) << f.problem;
  EXPECT_NEAR(f.moment_mean, 0.0036, 0.0002);
  EXPECT_NEAR(f.moment_std, 0.0218, 0.0002);
  EXPECT_NEAR(f.mean, f.moment_mean, 0.0005);
  EXPECT_NEAR(f.sigma, f.moment_std, 0.0005);
  EXPECT_LT(f.kurtosis, 2.0);
}

TEST(VelocityPdf, FitThatDisagreesWithTheMomentsIsFailed) {
  // A Gaussian cut at +-1.5 sigma by the histogram's range: the likelihood of the bins there
  // still finds its width, which the moments of all the samples agree with.
  {
    VelocityHistogram h(0.002, 0.06);
    Rng rng(5);
    for (int i = 0; i < 100000; ++i) h.add(0.04 * rng.normal());
    const GaussianFit f = fit_gaussian(h);
    EXPECT_GT(h.outside, 10000);
    EXPECT_TRUE(f.ok) << f.problem;
    EXPECT_NEAR(f.sigma, 0.04, 0.001);
  }
  // A core of width 2 cm/s with 5% of fast samples (20 cm/s wide), most beyond the range of
  // +-10 cm/s: they widen the samples' standard deviation to 4.9 cm/s, while the bins see the
  // core.  The fit disagrees with the moments, so it is failed, saying why.
  VelocityHistogram h(0.002, 0.1);
  Rng rng(5);
  for (int i = 0; i < 100000; ++i) h.add((i % 20 == 0 ? 0.2 : 0.02) * rng.normal());
  const GaussianFit f = fit_gaussian(h);
  EXPECT_TRUE(f.fitted);
  EXPECT_FALSE(f.ok);
  EXPECT_NEAR(f.moment_std, 0.049, 0.002);
  EXPECT_LT(f.sigma, 0.03);
  EXPECT_NE(f.problem.find("the fitted sigma"), std::string::npos) << f.problem;
  EXPECT_NE(f.problem.find("outside the histogram's range"), std::string::npos) << f.problem;
}

// ---------------------------------------------------------------------------------------
// Cadence and window

// Three beads of a triangle resting on the floor of a quiet cell, 50 ms at dt = 1e-5 s.
Params quiet_params() {
  Params p = test::isolated_params();
  p.cell.h = 2.0e-3;
  p.run.duration = 0.05;
  p.analysis.window = 0.02;
  p.analysis.interval = 0.005;
  p.analysis.velocity_interval = 0.001;
  return p;
}

TEST(RunAnalysis, FailedFitIsReportedWithoutItsNumbers) {
  // No samples yet: summary.json says why there is no fit and gives no fitted numbers.
  Params p = quiet_params();
  p.analysis.velocity_pdf = true;
  const RunAnalysis ra(p);
  const auto j = nlohmann::json::parse(ra.summary_json());
  EXPECT_EQ(j["velocity_pdf"]["vx"]["fit_status"], "failed: fewer than 3 non-empty bins");
  EXPECT_TRUE(j["velocity_pdf"]["vx"]["fit_sigma_m_per_s"].is_null());
  EXPECT_TRUE(j["velocity_pdf"]["vx"]["fit_mean_m_per_s"].is_null());
}

TEST(RunAnalysis, SamplesOnlyWhatIsAskedInsideTheWindow) {
  Params p = quiet_params();
  p.analysis.structure = true;
  p.analysis.velocity_pdf = true;
  const Snapshot tri = idealized_triangles(1, 1, 0.5, p.cell.h, 1);
  std::vector<test::Bead> beads;
  for (int i = 0; i < 3; ++i) beads.push_back({10e-3 + tri.pos[i][0], 10e-3 + tri.pos[i][1], tri.pos[i][2]});
  World w(p, test::make_state(p, beads));
  RunAnalysis ra(p);
  ASSERT_TRUE(ra.enabled());
  const std::int64_t steps = std::llround(p.run.duration / p.run.dt);
  ra.sample(w, 0);
  for (std::int64_t k = 1; k <= steps; ++k) {
    ASSERT_TRUE(w.step().ok());
    ra.sample(w, k);
  }
  // Window [0.03, 0.05] s: structure at 0.030, 0.035, ..., 0.050; velocities every 1 ms.
  ASSERT_EQ(ra.structure().size(), 5u);
  EXPECT_NEAR(ra.structure().front().t, 0.03, 1e-9);
  EXPECT_NEAR(ra.structure().back().t, 0.05, 1e-9);
  EXPECT_EQ(ra.vx().samples, 21 * 3);
  for (const auto& r : ra.structure()) {
    EXPECT_EQ(r.chains, 1);
    EXPECT_DOUBLE_EQ(r.nc, 3.0);
    EXPECT_EQ(r.d.pairs, 3u);
  }
  // Not asked for: no g(rho), no wedges.
  EXPECT_EQ(ra.g_rho().samples, 0);
  EXPECT_TRUE(ra.wedge_rows().empty());
  const auto j = nlohmann::json::parse(ra.summary_json());
  EXPECT_TRUE(j.contains("structure"));
  EXPECT_TRUE(j.contains("velocity_pdf"));
  EXPECT_FALSE(j.contains("g_rho"));
  EXPECT_FALSE(j.contains("theta"));
  EXPECT_EQ(j["structure"]["samples"], 5);
  EXPECT_DOUBLE_EQ(j["structure"]["N_c"].get<double>(), 3.0);
}

// The stars-and-chains measures of each sample (Sec. III-IV) on the resting triangle: its top
// bead at the lid side of the gap (1/3 of the beads), all three in an upright triangle, no
// star; structure.csv appends their columns after the old ones, summary.json their means.
TEST(RunAnalysis, SamplesRecordLidFractionStarsChainSizesAndPeaks) {
  Params p = quiet_params();
  p.analysis.structure = true;
  p.analysis.g_rho = true;
  const Snapshot tri = idealized_triangles(1, 1, 0.5, p.cell.h, 1);
  std::vector<test::Bead> beads;
  for (int i = 0; i < 3; ++i) beads.push_back({10e-3 + tri.pos[i][0], 10e-3 + tri.pos[i][1], tri.pos[i][2]});
  World w(p, test::make_state(p, beads));
  RunAnalysis ra(p);
  const std::int64_t steps = std::llround(p.run.duration / p.run.dt);
  ra.sample(w, 0);
  for (std::int64_t k = 1; k <= steps; ++k) {
    ASSERT_TRUE(w.step().ok());
    ra.sample(w, k);
  }
  ASSERT_EQ(ra.structure().size(), 5u);
  for (const auto& r : ra.structure()) {
    EXPECT_EQ(r.buckled.beads, 3);
    EXPECT_EQ(r.buckled.lid_beads, 1);
    EXPECT_DOUBLE_EQ(r.buckled.lid_fraction, 1.0 / 3.0);
    EXPECT_EQ(r.buckled.stars, 0);
    EXPECT_DOUBLE_EQ(r.buckled.upright_fraction, 1.0);
    EXPECT_EQ(r.buckled.chain_sizes[2], 1);
    // g of one triangle: pairs at a/2 (top-bottom) and a (bottom-bottom); d_rho = 2/3 a.
    EXPECT_NEAR(r.peaks.drho, r.d.drho, 0.0);
    EXPECT_NEAR(r.peaks.rho1, 0.5e-3, 0.03e-3);
  }
  const auto j = nlohmann::json::parse(ra.summary_json());
  const auto& st = j["structure"];
  EXPECT_NEAR(st["lid_fraction"].get<double>(), 1.0 / 3.0, 1e-15);
  // Every sample is the same triangle: no spread beyond rounding.
  EXPECT_NEAR(st["lid_fraction_sample_std"].get<double>(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(st["stars"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(st["star_bead_fraction"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(st["upright_fraction"].get<double>(), 1.0);
  EXPECT_NEAR(st["lid_threshold_over_a"].get<double>(), (85e-6 + p.cell.h) / 2e-3, 1e-12);
  ASSERT_EQ(st["chain_size_counts"].size(), static_cast<std::size_t>(chain_size_bins));
  EXPECT_DOUBLE_EQ(st["chain_size_counts"][2].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(st["chain_size_counts"][0].get<double>(), 0.0);
  const auto& g = j["g_rho"];
  for (const char* key : {"g_peak_drho_over_a", "g_peak1_over_a", "g_peak1_height", "g_peak2_over_a", "g_peak2_height",
                          "g_peak2_over_drho", "g_peak_ratio"})
    EXPECT_TRUE(g.contains(key)) << key;
  EXPECT_NEAR(g["g_peak_drho_over_a"].get<double>(), 2.0 / 3.0, 0.02);
  EXPECT_NEAR(g["g_peak1_over_a"].get<double>(), 0.5, 0.03);
  // structure.csv: the old header first, then the new columns.
  const fs::path dir = fs::temp_directory_path() / ("magbeads_run_analysis_buckled_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ra.write(dir.string());
  std::ifstream f(dir / "structure.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(f, header));
  ASSERT_TRUE(std::getline(f, row));
  const std::string old =
      "t_s,B_T,dz_m,dz_std_m,drho_m,drho_std_m,dz_over_a,drho_over_a,pairs,N_c,N_c_std,N_c_bead,chains,"
      "triangles,wedges,";
  EXPECT_EQ(header.rfind(old, 0), 0u) << header;
  EXPECT_NE(header.find(",lid_fraction,stars,star_beads,star_bead_fraction,upright_fraction,chain_size_1,"),
            std::string::npos)
      << header;
  EXPECT_NE(header.find(",chain_size_12_or_more,long_chain_beads,g_peak1_over_a,"), std::string::npos) << header;
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ',')) << row;
  fs::remove_all(dir);
}

// A checkpoint carries the samples: save_state() halfway, load_state() into a fresh analysis
// of the same scene, and both halves sampled on give the same summary and files as one
// analysis that ran through; damaged or foreign bytes are refused.
TEST(RunAnalysis, SavedStateContinuesBitForBit) {
  Params p = quiet_params();
  p.analysis.structure = p.analysis.velocity_pdf = p.analysis.g_rho = p.analysis.theta = true;
  p.analysis.window = 0.0;
  const Snapshot tri = idealized_triangles(1, 1, 0.5, p.cell.h, 1);
  std::vector<test::Bead> beads;
  for (int i = 0; i < 3; ++i) beads.push_back({10e-3 + tri.pos[i][0], 10e-3 + tri.pos[i][1], tri.pos[i][2]});
  World w(p, test::make_state(p, beads));
  RunAnalysis through(p), first(p);
  const std::int64_t steps = std::llround(p.run.duration / p.run.dt);
  std::string saved;
  std::unique_ptr<RunAnalysis> second;
  for (std::int64_t k = 0; k <= steps; ++k) {
    if (k > 0) {
      ASSERT_TRUE(w.step().ok());
    }
    through.sample(w, k);
    if (!second)
      first.sample(w, k);
    else
      second->sample(w, k);
    if (k == steps / 2) {
      saved = first.save_state();
      second = std::make_unique<RunAnalysis>(p);
      second->load_state(saved, "ck");
    }
  }
  ASSERT_FALSE(through.structure().empty());
  EXPECT_GT(through.structure().size(), first.structure().size()) << "the halves split the samples";
  EXPECT_EQ(second->summary_json(), through.summary_json());
  EXPECT_EQ(second->save_state(), through.save_state());
  EXPECT_EQ(second->vx().counts, through.vx().counts);
  EXPECT_EQ(second->g_rho().g, through.g_rho().g);
  // Damage: a cut, a foreign blob, bytes from a scene with other histogram bins.
  RunAnalysis fresh(p);
  EXPECT_THROW(fresh.load_state(saved.substr(0, saved.size() / 2), "ck"), CheckpointError);
  EXPECT_THROW(fresh.load_state("", "ck"), CheckpointError);
  EXPECT_THROW(fresh.load_state(saved + "x", "ck"), CheckpointError);
  Params q = p;
  q.analysis.velocity_bin *= 2;
  RunAnalysis other(q);
  EXPECT_THROW(other.load_state(saved, "ck"), CheckpointError);
  // ... and the checkpoint file carries the bytes.
  RunCursor c;
  c.analysis = saved;
  State s2;
  RunCursor c2;
  decode_checkpoint(encode_checkpoint(w.state(), c), "ck", s2, c2);
  EXPECT_EQ(c2.analysis, saved);
}

// The run advances in stretches up to the next step an output is due (sim/run/run.cpp): next_due
// is the first step after k where sample() acts, inside the window, for both cadences.
TEST(RunAnalysis, NextDueIsTheNextSampledStep) {
  Params p;
  p.run.dt = 1e-5;
  p.run.duration = 0.01;  // 1000 steps
  p.analysis.velocity_pdf = true;
  p.analysis.velocity_interval = 7e-5;  // every 7 steps
  p.analysis.structure = true;
  p.analysis.interval = 2e-4;  // every 20 steps
  p.analysis.window = 5e-3;    // from step 500
  const RunAnalysis ra(p);
  EXPECT_EQ(ra.next_due(0), 500);    // the window's first step, a structure step (20 * 25)
  EXPECT_EQ(ra.next_due(500), 504);  // velocity, 7 * 72
  EXPECT_EQ(ra.next_due(504), 511);
  EXPECT_EQ(ra.next_due(518), 520);  // structure 20 * 26 before velocity 7 * 75
  p.analysis.structure = false;
  EXPECT_EQ(RunAnalysis(p).next_due(518), 525);
  p.analysis.structure = true;
  p.analysis.velocity_pdf = false;
  EXPECT_EQ(RunAnalysis(p).next_due(518), 520);
  p.analysis.structure = false;
  EXPECT_EQ(RunAnalysis(p).next_due(518), INT64_MAX);
}

TEST(RunAnalysis, NothingAskedNothingComputed) {
  const Params p = quiet_params();
  EXPECT_FALSE(RunAnalysis(p).enabled());
}

TEST(RunAnalysis, RunWritesTheFilesAskedForAndSummarises) {
  Params p = quiet_params();
  p.init.kind = InitParams::Kind::random;
  p.init.n = 20;
  p.cell.lx = p.cell.ly = 20e-3;
  p.cell.periodic = false;
  p.output.snapshot_interval = 0.0;
  p.output.checkpoint_interval = 0.0;
  p.analysis.g_rho = true;
  p.analysis.theta = true;
  const fs::path dir = fs::temp_directory_path() / ("magbeads_run_analysis_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions opt;
  opt.outdir = dir.string();
  std::ostringstream log;
  ASSERT_EQ(run_scene(p, opt, log), RunOutcome::ok) << log.str();
  EXPECT_TRUE(fs::exists(dir / "g_rho.csv"));
  EXPECT_TRUE(fs::exists(dir / "theta.csv"));
  EXPECT_TRUE(fs::exists(dir / "wedges.csv"));
  EXPECT_FALSE(fs::exists(dir / "structure.csv"));
  EXPECT_FALSE(fs::exists(dir / "velocity_pdf.csv"));
  // The closing line names every file of the folder but the folder's lock, which is no output.
  const std::string done = log.str().substr(log.str().find("magbeads: done"));
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().lexically_relative(dir).string();
    if (name.find('/') == std::string::npos && name != ".magbeads.lock") {
      EXPECT_NE(done.find(name), std::string::npos) << name << " in " << done;
    }
  }
  EXPECT_EQ(done.find("structure.csv"), std::string::npos) << done;
  std::ifstream f(dir / "summary.json");
  const auto j = nlohmann::json::parse(f);
  ASSERT_TRUE(j.contains("analysis"));
  EXPECT_EQ(j["analysis"]["g_rho"]["samples"], 5);
  EXPECT_TRUE(j["analysis"]["theta"].contains("sectors"));
  // g_rho.csv: header and one row per bin of 0.04 mm up to 8 mm.
  std::ifstream g(dir / "g_rho.csv");
  std::string line;
  int rows = -1;
  while (std::getline(g, line)) ++rows;
  EXPECT_EQ(rows, 200);
  fs::remove_all(dir);
}

// Films plot the rows of observables.csv and structure.csv as the run takes them (RunHooks::row):
// the hook sees every line of both files, with their headers, and the headers hold exactly the
// columns a chart may name (sim/model/columns.hpp).
TEST(RunAnalysis, RowHookGetsEveryLineOfBothFilesAndTheirColumnsAreTheChartColumns) {
  Params p = quiet_params();
  p.init.kind = InitParams::Kind::random;
  p.init.n = 20;
  p.cell.lx = p.cell.ly = 20e-3;
  p.cell.periodic = false;
  p.output.snapshot_interval = 0.0;
  p.output.checkpoint_interval = 0.0;
  p.analysis.structure = true;
  p.analysis.window = 0.0;
  const fs::path dir = fs::temp_directory_path() / ("magbeads_run_rows_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::map<std::string, std::vector<std::string>> got;  // header -> rows
  RunOptions opt;
  opt.outdir = dir.string();
  opt.hooks.row = [&](const std::string& header, const std::string& row) { got[header].push_back(row); };
  std::ostringstream log;
  ASSERT_EQ(run_scene(p, opt, log), RunOutcome::ok) << log.str();
  std::vector<std::string> names;
  for (const char* file : {"observables.csv", "structure.csv"}) {
    std::ifstream f(dir / file);
    std::string header, line;
    ASSERT_TRUE(std::getline(f, header)) << file;
    std::vector<std::string> rows;
    while (std::getline(f, line)) rows.push_back(line);
    EXPECT_GT(rows.size(), 1u) << file;
    EXPECT_EQ(got[header], rows) << file;
    std::stringstream hs(header);
    for (std::string name; std::getline(hs, name, ',');)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  std::vector<std::string> columns;
  for (const Column& c : chart_columns()) columns.push_back(c.name);
  EXPECT_EQ(names, columns);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------
// Scene keys

TEST(AnalysisKeys, ParseWithUnitsAndDefaultOff) {
  const Params d = load_scene_text("", "s.yaml");
  EXPECT_FALSE(d.analysis.velocity_pdf || d.analysis.structure || d.analysis.g_rho || d.analysis.theta);
  const Params p = load_scene_text(
      "analysis:\n  window: 1 s\n  interval: 50 ms\n  velocity_pdf: true\n  velocity_interval: 2 ms\n"
      "  velocity_central: true\n  velocity_bin: 0.5 mm/s\n  velocity_max: 0.2\n  structure: true\n"
      "  g_rho: true\n  g_rho_max: 6 mm\n  g_rho_bin: 20 um\n  theta: true\n  theta_bin: 10 deg\n"
      "  contact_tol: 0.03\n",
      "s.yaml");
  EXPECT_DOUBLE_EQ(p.analysis.window, 1.0);
  EXPECT_DOUBLE_EQ(p.analysis.interval, 0.05);
  EXPECT_DOUBLE_EQ(p.analysis.velocity_interval, 0.002);
  EXPECT_TRUE(p.analysis.velocity_central);
  EXPECT_DOUBLE_EQ(p.analysis.velocity_bin, 0.5e-3);
  EXPECT_DOUBLE_EQ(p.analysis.g_rho_max, 6e-3);
  EXPECT_DOUBLE_EQ(p.analysis.g_rho_bin, 20e-6);
  EXPECT_NEAR(p.analysis.theta_bin, 10.0 * constants::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.analysis.contact_tol, 0.03);
  EXPECT_TRUE(p.analysis.structure && p.analysis.g_rho && p.analysis.theta && p.analysis.velocity_pdf);
  // The resolved scene carries them and reads back exactly.
  EXPECT_TRUE(same_params(load_scene_text(resolved_yaml(p), "r.yaml"), p));
  EXPECT_NE(resolved_yaml(p).find("analysis:\n  window: 1\n"), std::string::npos);
}

TEST(AnalysisKeys, BadValuesAreReportedWithTheirKey) {
  const auto d = errors_of(
      "analysis:\n  interval: -1 s\n  velocity_pdf: maybe\n  g_rho_bin: 2 G\n  theta_bin: 0 deg\n  structur: true\n"
      "  contact_tol: 0.9\n");
  EXPECT_TRUE(has(d, "analysis.interval", "must be > 0")) << all(d);
  EXPECT_TRUE(has(d, "analysis.velocity_pdf", "true or false")) << all(d);
  EXPECT_TRUE(has(d, "analysis.g_rho_bin", "")) << all(d);
  EXPECT_TRUE(has(d, "analysis.theta_bin", "must be in")) << all(d);
  EXPECT_TRUE(has(d, "analysis.structur", "did you mean `analysis.structure`")) << all(d);
  EXPECT_TRUE(has(d, "analysis.contact_tol", "must be in")) << all(d);
  const auto e = errors_of("analysis: {g_rho: true, g_rho_max: 1 mm, g_rho_bin: 2 mm}\n");
  EXPECT_TRUE(has(e, "analysis.g_rho_bin", "smaller than analysis.g_rho_max")) << all(e);
  const auto f = errors_of("analysis: {structure: true, interval: 1 us}\n");
  EXPECT_TRUE(has(f, "analysis.interval", "shorter than run.dt")) << all(f);
  for (const auto& x : d) EXPECT_GT(x.line, 0) << x.str();
}

// ---------------------------------------------------------------------------------------
// The idealized system (Sec. V)

TEST(Idealized, SceneDerivesTheCellFromTheLattice) {
  const Params p = load_scene_text("init: {kind: idealized}\ncell: {h: 2 mm}\nfield: {b: 300 G}\n", "s.yaml");
  EXPECT_EQ(p.init.n, 672);  // Eq. 11, n_x = 14, n_y = 8, phi = 0.5
  const double s = std::sqrt(std::sqrt(3.0) * constants::pi / (2.0 * 0.5)) * 1e-3;  // Eq. 10
  EXPECT_NEAR(p.cell.lx, 14 * s, 1e-15);
  EXPECT_NEAR(p.cell.ly, 8 * std::sqrt(3.0) * s, 1e-15);
  EXPECT_NEAR(p.cell.lx, 32.6e-3, 0.1e-3);  // Sec. V: 32.6 mm x 32.3 mm (ours 32.66 x 32.33)
  EXPECT_NEAR(p.cell.ly, 32.3e-3, 0.1e-3);
  EXPECT_TRUE(p.cell.periodic);
  EXPECT_TRUE(same_params(load_scene_text(resolved_yaml(p), "r.yaml"), p));
  // Another lattice: n_x = 6, n_y = 4 gives 3 * 2 * 6 * 4 beads.
  const Params q =
      load_scene_text("init: {kind: idealized, n_x: 6, n_y: 4}\ncell: {h: 2 mm}\nmagnetic: {cutoff: 5 mm}\n", "s.yaml");
  EXPECT_EQ(q.init.n, 144);
  EXPECT_NEAR(q.cell.lx, 6 * s, 1e-15);
}

TEST(Idealized, ACellThatIsNotTheLatticeIsAnError) {
  const auto d = errors_of("init: {kind: idealized, n: 600}\ncell: {h: 2 mm, lx: 30 mm, periodic: false}\n");
  EXPECT_TRUE(has(d, "cell.lx", "L_x = n_x s")) << all(d);
  EXPECT_TRUE(has(d, "init.n", "N = 672")) << all(d);
  EXPECT_TRUE(has(d, "cell.periodic", "periodic")) << all(d);
  const auto e = errors_of("init: {kind: idealized}\ncell: {h: 1.8 mm}\n");
  EXPECT_TRUE(has(e, "cell.h", "upright triangles")) << all(e);
}

TEST(Idealized, InitialStateIsTrianglesOnTheLattice) {
  const Params p = load_scene_text("init: {kind: idealized}\ncell: {h: 2 mm}\nfield: {b: 300 G}\n", "s.yaml");
  const State s = make_initial_state(p);
  ASSERT_EQ(s.size(), 672u);
  Snapshot snap;
  snap.lx = p.cell.lx, snap.ly = p.cell.ly, snap.h = p.cell.h, snap.diameter = p.bead.diameter;
  snap.periodic = true;
  for (std::size_t i = 0; i < s.size(); ++i) {
    snap.pos.push_back({s.x[i], s.y[i], s.z[i]});
    EXPECT_TRUE(s.x[i] >= 0 && s.x[i] < p.cell.lx && s.y[i] >= 0 && s.y[i] < p.cell.ly) << i;
  }
  const Structure st = annotate(snap);
  EXPECT_EQ(st.triangles.size(), 224u);
  EXPECT_DOUBLE_EQ(st.chain.mean, 3.0);
  // No overlaps (minimum image), beads within the gap.
  const auto& nb = st.neighbours;
  for (const auto& [i, j] : nb.pairs) {
    double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
    dx -= p.cell.lx * std::round(dx / p.cell.lx);
    dy -= p.cell.ly * std::round(dy / p.cell.ly);
    const double dz = s.z[j] - s.z[i];
    EXPECT_GE(std::sqrt(dx * dx + dy * dy + dz * dz), p.bead.diameter * (1 - 1e-9));
  }
  // It runs: 2 ms at 300 G without a numerical failure, triangles still there.
  World w(p, make_initial_state(p));
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(w.step().ok());
  Snapshot after = take_snapshot(w, false);
  EXPECT_GE(annotate(after).triangles.size(), 200u);
}

// ---------------------------------------------------------------------------------------
// --resume's comparison of scenes

TEST(ResumeDifferences, NamesEachViewKeyWithItsTwoValues) {
  const std::string scene =
      "output:\n  views:\n    - {name: top, view: top, width: 720, height: 720}\n"
      "    - {name: side, view: side, width: 960, height: 160, slab: [14 mm, 16 mm]}\n";
  const std::string run = resolved_yaml(load_scene_text(scene, "scene.yaml"));
  EXPECT_TRUE(resume_differences(run, run).empty());
  EXPECT_TRUE(resume_differences(run, resolved_yaml(load_scene_text(scene, "scene.yaml", {"run.threads=2"}))).empty());
  const auto d = resume_differences(
      run,
      resolved_yaml(load_scene_text(
          scene, "scene.yaml", {"output.views[0].width=800", "output.views[1].slab=[10 mm, 12 mm]", "run.seed=9"})));
  ASSERT_EQ(d.size(), 3u) << ::testing::PrintToString(d);
  EXPECT_EQ(d[0], "run.seed is 9 here, 1 in the run");
  EXPECT_EQ(d[1], "output.views[0].width is 800 here, 720 in the run");
  EXPECT_EQ(d[2], "output.views[1].slab is [0.01, 0.012] here, [0.014, 0.016] in the run");
  // A view more or fewer: named by its first key.
  const auto one = resolved_yaml(load_scene_text("output:\n  views:\n    - {name: top, view: top}\n", "s.yaml"));
  const auto e = resume_differences(run, one);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e.back(), "output.views[1] is absent here, a view (name: \"side\") in the run")
      << ::testing::PrintToString(e);
  for (const std::string& line : e) EXPECT_EQ(line.find('\n'), std::string::npos) << line;
}

// A run made before output.vtk and output.films existed has neither line in its resolved scene;
// it wrote no VTK series and no film, which is what their defaults mean, so it is the same run.
// Any other value here is still a difference, and so is any other key the run lacks.
TEST(ResumeDifferences, AnOutputKeyAddedSinceTheRunIsItsDefaultThere) {
  const std::string here = resolved_yaml(load_scene_text("", "scene.yaml"));
  auto without = [](std::string text, const std::string& line) {
    const std::size_t at = text.find(line);
    EXPECT_NE(at, std::string::npos) << line;
    return text.erase(at, line.size());
  };
  const std::string old_run = without(without(here, "  vtk: false\n"), "  films: []\n");
  ASSERT_NE(old_run, here);
  EXPECT_TRUE(resume_differences(old_run, here).empty()) << ::testing::PrintToString(resume_differences(old_run, here));
  const auto d = resume_differences(old_run, resolved_yaml(load_scene_text("", "scene.yaml", {"output.vtk=true"})));
  ASSERT_EQ(d.size(), 1u) << ::testing::PrintToString(d);
  EXPECT_EQ(d[0], "output.vtk is true here, absent in the run");
  const std::string no_seed = without(here, "  seed: 1\n");
  const auto e = resume_differences(no_seed, here);
  ASSERT_EQ(e.size(), 1u) << ::testing::PrintToString(e);
  EXPECT_EQ(e[0], "run.seed is 1 here, absent in the run");
}

}  // namespace
}  // namespace magbeads::sim
