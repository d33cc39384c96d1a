// Cuts of equal weight for fix mps/balance (src/mps/balance_cuts.h).  Each
// property is paired with a contrast case that fails.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mps/balance_cuts.h"

using namespace mps;

namespace {

// weight of each slab between the cuts, counting a bin's weight as spread
// evenly over it (what the cuts assume)
std::vector<double> slab_weights(const std::vector<double> &hist, const std::vector<double> &cuts)
{
  const int bins = static_cast<int>(hist.size());
  std::vector<double> w(cuts.size() - 1, 0.0);
  for (int b = 0; b < bins; ++b)
    for (size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double lo = std::max(cuts[k], double(b) / bins);
      const double hi = std::min(cuts[k + 1], double(b + 1) / bins);
      if (hi > lo) w[k] += hist[b] * (hi - lo) * bins;
    }
  return w;
}

}  // namespace

TEST(Balance, EvenWeightGivesEvenSlabs)
{
  const std::vector<double> hist(400, 2.5);
  const auto cuts = equal_weight_cuts(hist, 4, 0.0);
  ASSERT_EQ(cuts.size(), 5u);
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(cuts[k], 0.25 * k, 1e-12);
}

TEST(Balance, WaterInTheLeftQuarterIsSplitThere)
{
  // a dam-break column: all weight in the first quarter of the box
  std::vector<double> hist(1000, 0.0);
  for (int b = 0; b < 250; ++b) hist[b] = 1.0;
  const auto cuts = equal_weight_cuts(hist, 2, 0.0);
  EXPECT_NEAR(cuts[1], 0.125, 1e-12);
  // contrast: the even split the host starts from leaves one part empty
  const auto even = slab_weights(hist, {0.0, 0.5, 1.0});
  EXPECT_DOUBLE_EQ(imbalance_factor(std::max(even[0], even[1]), even[0] + even[1], 2), 2.0);
  const auto moved = slab_weights(hist, cuts);
  EXPECT_NEAR(imbalance_factor(std::max(moved[0], moved[1]), moved[0] + moved[1], 2), 1.0, 1e-9);
}

TEST(Balance, RandomWeightsGiveEqualSlabs)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> hist(512);
  for (double &h : hist) h = u(rng) < 0.3 ? 0.0 : u(rng);   // empty bins too
  for (int parts : {2, 3, 5, 8}) {
    const auto cuts = equal_weight_cuts(hist, parts, 0.0);
    const auto w = slab_weights(hist, cuts);
    double total = 0.0;
    for (double x : w) total += x;
    for (double x : w) EXPECT_NEAR(x, total / parts, 1e-9 * total) << parts << " parts";
    for (int k = 0; k < parts; ++k) EXPECT_LT(cuts[k], cuts[k + 1]);
  }
}

TEST(Balance, SlabsKeepTheMinimumWidth)
{
  // everything in the first bin: the cuts would pile up at the left end
  std::vector<double> hist(1000, 0.0);
  hist[0] = 1.0;
  const auto free = equal_weight_cuts(hist, 4, 0.0);
  EXPECT_LT(free[3] - free[1], 1e-3);   // contrast: slabs thinner than any ghost reach
  const auto held = equal_weight_cuts(hist, 4, 0.1);
  for (int k = 0; k < 4; ++k) EXPECT_GE(held[k + 1] - held[k], 0.1 - 1e-12) << k;
  EXPECT_NEAR(held[3], 0.3, 1e-12);
  // weight at the right end: the backward pass holds the width there
  std::vector<double> right(1000, 0.0);
  right[999] = 1.0;
  const auto end = equal_weight_cuts(right, 4, 0.1);
  for (int k = 0; k < 4; ++k) EXPECT_GE(end[k + 1] - end[k], 0.1 - 1e-12) << k;
  // a width the length cannot hold four times gives even slabs
  const auto wide = equal_weight_cuts(hist, 4, 0.3);
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(wide[k], 0.25 * k, 1e-12);
}

TEST(Balance, NoWeightGivesEvenSlabs)
{
  const auto cuts = equal_weight_cuts(std::vector<double>(64, 0.0), 3, 0.0);
  for (int k = 0; k <= 3; ++k) EXPECT_NEAR(cuts[k], k / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(imbalance_factor(0.0, 0.0, 3), 1.0);
}

TEST(Balance, BinsClampToTheBox)
{
  EXPECT_EQ(histogram_bin(-0.2, 10), 0);
  EXPECT_EQ(histogram_bin(0.55, 10), 5);
  EXPECT_EQ(histogram_bin(1.0, 10), 9);   // an atom on the upper face
  EXPECT_EQ(histogram_bin(3.0, 10), 9);
}

TEST(Balance, CutsMoveAtMostOneNeighbour)
{
  // four even slabs; the water wants all cuts near the left end
  const std::vector<double> old_cuts = {0.0, 0.25, 0.5, 0.75, 1.0};
  std::vector<double> hist(1000, 0.0);
  for (int b = 0; b < 100; ++b) hist[b] = 1.0;
  auto cuts = equal_weight_cuts(hist, 4, 0.01);
  EXPECT_LT(cuts[3], 0.25);   // contrast: unlimited, cut 3 passes two slabs
  limit_to_neighbours(cuts, old_cuts);
  for (int k = 1; k < 4; ++k) {
    EXPECT_GE(cuts[k], old_cuts[k - 1]) << k;
    EXPECT_LE(cuts[k], old_cuts[k + 1]) << k;
    EXPECT_GT(cuts[k], cuts[k - 1]) << k;
  }
  // so every position's new slab is its old one or a neighbour
  for (int i = 0; i < 1000; ++i) {
    const double f = (i + 0.5) / 1000;
    EXPECT_LE(std::abs(slab_of(cuts, f) - slab_of(old_cuts, f)), 1) << f;
  }
  // repeated, the cuts reach the balanced ones
  const auto balanced = equal_weight_cuts(hist, 4, 0.01);
  for (int round = 0; round < 3; ++round) {
    const auto before = cuts;
    cuts = equal_weight_cuts(hist, 4, 0.01);
    limit_to_neighbours(cuts, before);
  }
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(cuts[k], balanced[k], 1e-12) << k;
}

TEST(Balance, SlabOfAPosition)
{
  const std::vector<double> cuts = {0.0, 0.2, 0.7, 1.0};
  EXPECT_EQ(slab_of(cuts, 0.0), 0);
  EXPECT_EQ(slab_of(cuts, 0.19), 0);
  EXPECT_EQ(slab_of(cuts, 0.2), 1);   // a cut belongs to the slab above it
  EXPECT_EQ(slab_of(cuts, 0.99), 2);
  EXPECT_EQ(slab_of(cuts, 1.0), 2);   // the upper face: the last slab
  EXPECT_EQ(slab_of(cuts, -0.1), 0);
  EXPECT_EQ(slab_of(cuts, 1.3), 2);
}
