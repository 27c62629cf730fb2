// Measures that tell the buckled phase's zigzag chains from four-bead stars (Sec. III,
// Fig. 1b, Fig. 5; Sec. IV, Fig. 8), on configurations with known answers: ideal zigzag chains
// touching floor and lid in turn at h/a = 1.8 (lid fraction 1/2, no star, second g peak at
// 2 d_rho), ideal stars (one lid bead on three floor beads: lid fraction 1/4, N/4 stars, second
// peak at sqrt(3) d_rho), the idealized upright triangles of Sec. V (upright fraction 1), chains
// of known sizes, and synthetic g(rho) curves with noise, spikes and no second peak.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "sim/analysis/analysis.hpp"
#include "sim/init/init.hpp"
#include "sim/model/state.hpp"

namespace magbeads::sim {
namespace {

constexpr double a = 1.0e-3;
constexpr double xi = 85e-6;
const double pi = std::acos(-1.0);
const double sqrt3 = std::sqrt(3.0);

// Floor and lid centre heights above z_cell, and Eq. 9's d_rho, at h.
struct Gap {
  double h, zlo, zhi, drho;
};
Gap gap(double h) { return {h, xi + a / 2, h - a / 2, eq9_drho_over_a(h / a, xi / a) * a}; }

Snapshot cell(double lx, double ly, double h, bool periodic) {
  Snapshot s;
  s.lx = lx, s.ly = ly, s.h = h, s.diameter = a, s.periodic = periodic;
  return s;
}

// `rows` infinite zigzag chains along x in a periodic cell, `n` (even) beads per period,
// 3 a apart in y (no bead of another chain within 2.5 a), beads on floor and lid in turn.
Snapshot zigzag_chains(const Gap& g, int n, int rows) {
  Snapshot s = cell(n * g.drho, rows * 3.0 * a, g.h, true);
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < n; ++k) s.pos.push_back({k * g.drho, (r + 0.5) * 3.0 * a, k % 2 ? g.zhi : g.zlo});
  return s;
}

// An m x m grid of stars 4.5 a apart in a periodic cell: a lid bead above three floor beads at
// d_rho, 120 deg apart, each star turned by its own angle (stars >= 3.1 a apart).
Snapshot stars_grid(const Gap& g, int m) {
  const double d = 4.5 * a;
  Snapshot s = cell(m * d, m * d, g.h, true);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double x = (i + 0.5) * d, y = (j + 0.5) * d, turn = 0.37 * (i * m + j);
      s.pos.push_back({x, y, g.zhi});
      for (int k = 0; k < 3; ++k) {
        const double t = turn + 2.0 * pi * k / 3.0;
        s.pos.push_back({x + g.drho * std::cos(t), y + g.drho * std::sin(t), g.zlo});
      }
    }
  return s;
}

BuckledMeasures measures_of(const Snapshot& s, double sandpaper = xi) {
  const Neighbours nb = first_neighbours(s);
  const Chains c = chains(s, nb);
  return buckled_measures(s, nb, c, upright_triangles(s, nb, c), sandpaper);
}

GPeaks peaks_of(const Snapshot& s) {
  const Neighbours nb = first_neighbours(s);
  const NeighbourDistances d = neighbour_distances(s, nb);
  return g_peaks(pair_correlation(s), d.drho);
}

// Beads counted by the chain-size histogram: sum (k + 1) n_k over the bins below the last,
// plus the beads of the last bin's chains.
int histogram_beads(const BuckledMeasures& m) {
  int n = m.long_chain_beads;
  for (int k = 0; k + 1 < chain_size_bins; ++k) n += (k + 1) * m.chain_sizes[k];
  return n;
}

TEST(Buckled, LidThresholdIsHalfwayBetweenFloorAndLidCentres) {
  EXPECT_DOUBLE_EQ(lid_threshold(1.8e-3, xi), 0.5 * (xi + 1.8e-3));
  // Halfway between the centre of a bead on the floor contact plane and one under the lid.
  const Gap g = gap(1.8e-3);
  EXPECT_NEAR(lid_threshold(g.h, xi), 0.5 * (g.zlo + g.zhi), 1e-18);
  // Relative to z_cell (the vibrating cell bottom), and with the given xi.
  Snapshot s = cell(10e-3, 10e-3, g.h, false);
  s.z_cell = 4e-6;
  const double cut = lid_threshold(g.h, xi);
  s.pos = {{2e-3, 2e-3, s.z_cell + cut + 1e-9}, {5e-3, 5e-3, s.z_cell + cut - 1e-9}, {8e-3, 8e-3, cut + 1e-9}};
  const auto lid = lid_beads(s, xi);
  EXPECT_EQ(lid, (std::vector<char>{1, 0, 0}));
  // A thicker sandpaper raises the threshold by half the difference.
  EXPECT_EQ(lid_beads(s, xi + 4e-9), (std::vector<char>{0, 0, 0}));
}

TEST(Buckled, ZigzagChainsHaveHalfTheirBeadsAtTheLidAndNoStar) {
  const Gap g = gap(1.8e-3);
  EXPECT_NEAR(g.drho, 0.699e-3, 0.001e-3);  // Eq. 9b at h/a = 1.8
  const Snapshot s = zigzag_chains(g, 20, 6);
  const BuckledMeasures m = measures_of(s);
  EXPECT_EQ(m.beads, 120);
  EXPECT_EQ(m.lid_beads, 60);
  EXPECT_DOUBLE_EQ(m.lid_fraction, 0.5);
  EXPECT_EQ(m.stars, 0);
  EXPECT_EQ(m.star_beads, 0);
  EXPECT_DOUBLE_EQ(m.star_bead_fraction, 0.0);
  EXPECT_EQ(m.upright_triangles, 0);
  EXPECT_DOUBLE_EQ(m.upright_fraction, 0.0);
  // Six chains of 20 beads: all in the last bin.
  EXPECT_EQ(m.chain_sizes[chain_size_bins - 1], 6);
  EXPECT_EQ(m.long_chain_beads, 120);
  EXPECT_EQ(histogram_beads(m), 120);

  // g: neighbours of one chain d_rho apart; the second peak at 2 d_rho, not sqrt(3) d_rho.
  const GPeaks p = peaks_of(s);
  const double w = PairCorrelationOptions{}.bin_width;
  EXPECT_NEAR(p.drho, g.drho, 1e-12);
  EXPECT_NEAR(p.rho1, g.drho, w);
  EXPECT_NEAR(p.rho2, 2.0 * g.drho, w);
  EXPECT_NEAR(p.rho2_over_drho(), 2.0, 2.0 * w / g.drho);
  // Two beads at d_rho and two at 2 d_rho around each bead: g falls as 1 / rho, ratio 2.
  EXPECT_NEAR(p.ratio(), 2.0, 0.1);
}

TEST(Buckled, IdealStarsAreAQuarterAtTheLidAndAllStarBeads) {
  const Gap g = gap(1.8e-3);
  const Snapshot s = stars_grid(g, 4);
  const BuckledMeasures m = measures_of(s);
  EXPECT_EQ(m.beads, 64);
  EXPECT_DOUBLE_EQ(m.lid_fraction, 0.25);
  EXPECT_EQ(m.stars, 16);  // N / 4
  EXPECT_EQ(m.star_beads, 64);
  EXPECT_DOUBLE_EQ(m.star_bead_fraction, 1.0);
  EXPECT_EQ(m.upright_triangles, 0);  // four-bead chains, and the floor beads do not touch
  EXPECT_EQ(m.chain_sizes[3], 16);
  EXPECT_EQ(histogram_beads(m), 64);

  // The second peak: two floor beads of one star, sqrt(3) d_rho = 1.21 a apart.
  const GPeaks p = peaks_of(s);
  const double w = PairCorrelationOptions{}.bin_width;
  EXPECT_NEAR(p.rho1, g.drho, w);
  EXPECT_NEAR(p.rho2, sqrt3 * g.drho, w);
  EXPECT_NEAR(p.rho2_over_drho(), sqrt3, 2.0 * w / g.drho);
  // Six pair ends at d_rho and six at sqrt(3) d_rho per star: ratio sqrt(3).
  EXPECT_NEAR(p.ratio(), sqrt3, 0.1);
}

TEST(Buckled, AStarNeedsThreeFloorNeighboursAndNoLidNeighbour) {
  const Gap g = gap(1.8e-3);
  Snapshot one = cell(20e-3, 20e-3, g.h, false);
  const double x = 10e-3, y = 10e-3;
  one.pos.push_back({x, y, g.zhi});
  for (int k = 0; k < 3; ++k)
    one.pos.push_back({x + g.drho * std::cos(2 * pi * k / 3), y + g.drho * std::sin(2 * pi * k / 3), g.zlo});
  EXPECT_EQ(measures_of(one).stars, 1);
  EXPECT_EQ(measures_of(one).star_beads, 4);
  // Two floor neighbours only (a zigzag piece): no star.
  Snapshot two = one;
  two.pos.pop_back();
  EXPECT_EQ(measures_of(two).stars, 0);
  // A fourth floor neighbour still makes a star, of five beads.
  Snapshot four = one;
  four.pos.push_back({x + g.drho * std::cos(pi / 3), y + g.drho * std::sin(pi / 3), g.zlo});
  ASSERT_EQ(first_neighbours(four).adjacency[0].size(), 4u);
  EXPECT_EQ(measures_of(four).stars, 1);
  EXPECT_EQ(measures_of(four).star_beads, 5);
  // A lid bead touching the centre (between two legs, a away): not a star any more.
  Snapshot lid = one;
  lid.pos.push_back({x + a * std::cos(pi / 3), y + a * std::sin(pi / 3), g.zhi});
  ASSERT_EQ(first_neighbours(lid).adjacency[0].size(), 4u);
  EXPECT_EQ(measures_of(lid).stars, 0);
  EXPECT_EQ(measures_of(lid).star_beads, 0);
  // The same star seen with a sandpaper so thick that its centre is below the threshold: none.
  EXPECT_EQ(measures_of(one, 2.0 * g.zhi - g.h).stars, 0);
}

TEST(Buckled, IdealizedTrianglesAreAllUpright) {
  const Snapshot s = idealized_triangles(14, 8, 0.5, 2.0e-3, 5);
  const BuckledMeasures m = measures_of(s);
  EXPECT_EQ(m.beads, 672);
  EXPECT_EQ(m.upright_triangles, 224);
  EXPECT_DOUBLE_EQ(m.upright_fraction, 1.0);
  EXPECT_NEAR(m.lid_fraction, 1.0 / 3.0, 1e-15);  // the top beads, 0.41 a above the threshold
  EXPECT_EQ(m.stars, 0);                          // a top bead has two neighbours
  for (int k = 0; k < chain_size_bins; ++k) EXPECT_EQ(m.chain_sizes[k], k == 2 ? 224 : 0) << k;
  EXPECT_EQ(histogram_beads(m), 672);
}

TEST(Buckled, ChainSizeHistogramCountsEveryBeadOnce) {
  // Straight zigzag chains of 1, 2, 5, 11, 12 and 15 beads in a closed cell.
  const Gap g = gap(1.6e-3);
  Snapshot s = cell(40e-3, 40e-3, g.h, false);
  int row = 0;
  for (const int len : {1, 2, 5, 11, 12, 15}) {
    for (int k = 0; k < len; ++k) s.pos.push_back({2e-3 + k * g.drho, 2e-3 + 3e-3 * row, k % 2 ? g.zhi : g.zlo});
    ++row;
  }
  const BuckledMeasures m = measures_of(s);
  std::array<int, chain_size_bins> want{};
  want[0] = want[1] = want[4] = want[10] = 1;
  want[chain_size_bins - 1] = 2;
  EXPECT_EQ(m.chain_sizes, want);
  EXPECT_EQ(m.long_chain_beads, 27);
  EXPECT_EQ(histogram_beads(m), 46);
  // Random beads: whatever the chains, the histogram holds every bead and every chain.
  Snapshot r = cell(12e-3, 12e-3, 1.6e-3, false);
  Rng rng(11);
  for (int i = 0; i < 150; ++i)
    r.pos.push_back(
        {0.5e-3 + 11e-3 * rng.uniform(), 0.5e-3 + 11e-3 * rng.uniform(), g.zlo + (g.zhi - g.zlo) * rng.uniform()});
  const Neighbours nb = first_neighbours(r);
  const Chains c = chains(r, nb);
  const BuckledMeasures mr = buckled_measures(r, nb, c, upright_triangles(r, nb, c));
  EXPECT_EQ(histogram_beads(mr), 150);
  EXPECT_EQ(std::accumulate(mr.chain_sizes.begin(), mr.chain_sizes.end(), 0), c.count());
  EXPECT_LT(c.count(), 150) << "the test wants some chains longer than one";
}

// ---------------------------------------------------------------------------------------
// The peak finder on synthetic g(rho)

// g on the bins of `analyze` (0.02 mm to 6 mm): 1 - exp(-(rho/0.6a)^8) (an excluded core)
// plus Gaussian peaks (position, height, width) and uniform noise of amplitude `noise`.
PairCorrelation synthetic(const std::vector<std::array<double, 3>>& peaks, double noise, std::uint64_t seed) {
  PairCorrelation g;
  g.bin_width = 0.02e-3;
  g.samples = 1;
  Rng rng(seed);
  for (int k = 0; k < 300; ++k) {
    const double r = (k + 0.5) * g.bin_width;
    double v = 1.0 - std::exp(-std::pow(r / (0.6 * a), 8));
    for (const auto& [at, height, width] : peaks) v += height * std::exp(-0.5 * std::pow((r - at) / width, 2));
    v += noise * (2.0 * rng.uniform() - 1.0);
    g.rho.push_back(r);
    g.g.push_back(v);
    g.g_std.push_back(0.0);
  }
  return g;
}

TEST(GPeaks, FindsBothPeaksThroughNoiseAndASpike) {
  const double drho = 0.70 * a;
  const std::vector<std::array<double, 3>> two = {{0.70 * a, 6.0, 0.03 * a}, {1.40 * a, 1.5, 0.04 * a}};
  // Without noise: the heights of the smoothed peaks, (1 + 6 s_1) / (1 + 1.5 s_2) = 2.4, the
  // smoothing s taking more off the narrower first peak.
  const GPeaks clean = g_peaks(synthetic(two, 0.0, 1), drho);
  EXPECT_NEAR(clean.ratio(), 2.4, 0.1);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    PairCorrelation g = synthetic(two, 0.3, seed);
    // One noise spike at 1.9 a, higher than the raw second peak: the raw maximum picks it.
    const std::size_t spike = static_cast<std::size_t>(1.9 * a / g.bin_width);
    g.g[spike] = 3.2;
    ASSERT_NEAR(peak_position(g, 0.95 * a, 2.5 * a), g.rho[spike], 1e-12);
    const GPeaks p = g_peaks(g, drho);
    EXPECT_NEAR(p.rho1, 0.70 * a, 0.03 * a) << seed;
    EXPECT_NEAR(p.rho2, 1.40 * a, 0.05 * a) << seed;
    EXPECT_NEAR(p.rho2_over_drho(), 2.0, 0.08) << seed;
    EXPECT_NEAR(p.ratio(), clean.ratio(), 0.25) << seed;
  }
}

TEST(GPeaks, TheSecondPeakIsTheHighestBeyondTheGap) {
  // A bump inside the gap (0.85 a < rho_1 + 0.25 a) and a lower one at 1.1 a are passed over.
  const PairCorrelation g = synthetic(
      {{0.70 * a, 6.0, 0.03 * a}, {0.85 * a, 3.0, 0.02 * a}, {1.1 * a, 0.8, 0.04 * a}, {1.60 * a, 1.5, 0.05 * a}}, 0.0,
      1);
  const GPeaks p = g_peaks(g, 0.7 * a);
  EXPECT_NEAR(p.rho1, 0.70 * a, 0.011 * a);
  EXPECT_NEAR(p.rho2, 1.60 * a, 0.011 * a);
  // The first peak is looked for around d_rho: with d_rho = a, the 0.85 a bump.
  EXPECT_NEAR(g_peaks(g, 1.0 * a).rho1, 0.85 * a, 0.011 * a);
}

TEST(GPeaks, NoSecondPeakInAFlatNoisyTail) {
  // A first peak, then g = 1 with small noise: no ripple has the prominence of a peak.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const GPeaks p = g_peaks(synthetic({{0.70 * a, 6.0, 0.03 * a}}, 0.05, seed), 0.7 * a);
    EXPECT_NEAR(p.rho1, 0.70 * a, 0.03 * a) << seed;
    EXPECT_TRUE(std::isnan(p.rho2)) << seed << ": " << p.rho2 / a;
    EXPECT_TRUE(std::isnan(p.g2));
    EXPECT_TRUE(std::isnan(p.rho2_over_drho()));
    EXPECT_TRUE(std::isnan(p.ratio()));
  }
  // Without a second peak but with a real one, the same g does report it.
  EXPECT_NEAR(g_peaks(synthetic({{0.70 * a, 6.0, 0.03 * a}, {1.4 * a, 0.5, 0.05 * a}}, 0.05, 3), 0.7 * a).rho2, 1.4 * a,
              0.05 * a);
}

TEST(GPeaks, NothingFoundIsNaN) {
  // An empty g (no samples) and a g without structure: every field NaN but the given d_rho.
  PairCorrelation empty;
  GPeaks p = g_peaks(empty, 0.7 * a);
  EXPECT_TRUE(std::isnan(p.rho1) && std::isnan(p.g1) && std::isnan(p.rho2) && std::isnan(p.g2));
  EXPECT_DOUBLE_EQ(p.drho, 0.7 * a);
  p = g_peaks(synthetic({}, 0.0, 1), 0.7 * a);  // monotonic: no local maximum at all
  EXPECT_TRUE(std::isnan(p.rho1) && std::isnan(p.rho2));
  // Without d_rho the first peak is searched in [0.5 a, 1.6 a]; rho_2 / d_rho is NaN.
  p = g_peaks(synthetic({{1.35 * a, 4.0, 0.03 * a}, {2.34 * a, 2.0, 0.04 * a}}, 0.0, 1), 0.0);
  EXPECT_NEAR(p.rho1, 1.35 * a, 0.011 * a);
  EXPECT_NEAR(p.rho2, 2.34 * a, 0.011 * a);
  EXPECT_TRUE(std::isnan(p.drho));
  EXPECT_TRUE(std::isnan(p.rho2_over_drho()));
}

TEST(GPeaks, SmoothingKeepsASpikeInPlaceAndTheIntegral) {
  PairCorrelation g = synthetic({}, 0.0, 1);
  std::fill(g.g.begin(), g.g.end(), 0.0);
  g.g[100] = 9.0;
  const auto sg = smooth_g(g, 0.04e-3);  // two bins each side: weights 1 2 3 2 1 / 9
  EXPECT_DOUBLE_EQ(sg[100], 3.0);
  EXPECT_DOUBLE_EQ(sg[99], 2.0);
  EXPECT_DOUBLE_EQ(sg[98], 1.0);
  EXPECT_DOUBLE_EQ(sg[97], 0.0);
  EXPECT_DOUBLE_EQ(sg[102], 1.0);
  EXPECT_DOUBLE_EQ(std::accumulate(sg.begin(), sg.end(), 0.0), 9.0);
  // A constant stays constant, ends included.
  std::fill(g.g.begin(), g.g.end(), 1.5);
  for (const double v : smooth_g(g, 0.04e-3)) EXPECT_DOUBLE_EQ(v, 1.5);
}

}  // namespace
}  // namespace magbeads::sim
