// src/mps/open_boundary: faces, the ramp, the inflow lattice's layer
// bookkeeping and eq. 5.3.2's outlet shift, each with a case that must fail.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mps/open_boundary.h"

namespace {

TEST(OpenBoundary, FacesAndDepths)
{
  mps::OpenFace f;
  ASSERT_TRUE(mps::parse_face("yhi", f));
  EXPECT_EQ(f.dim, 1);
  EXPECT_EQ(f.side, 1);
  EXPECT_STREQ(mps::face_name(f), "yhi");
  EXPECT_FALSE(mps::parse_face("ymid", f));
  const double lo[3] = {0, -1, 0}, hi[3] = {2, 3, 1};
  const double x[3] = {0.5, 2.5, 0.2};
  EXPECT_DOUBLE_EQ(f.depth(x, lo, hi), 0.5);   // 3 - 2.5
  EXPECT_DOUBLE_EQ(f.coordinate(0.5, lo, hi), 2.5);
  EXPECT_DOUBLE_EQ(f.inward(), -1.0);
  mps::OpenFace g;
  ASSERT_TRUE(mps::parse_face("xlo", g));
  EXPECT_DOUBLE_EQ(g.depth(x, lo, hi), 0.5);
  EXPECT_FALSE(f == g);
}

TEST(OpenBoundary, RampRisesLinearlyThenHolds)
{
  EXPECT_DOUBLE_EQ(mps::ramped_speed(0.04, 0.5, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(mps::ramped_speed(0.04, 0.5, 0.25), 0.02);
  EXPECT_DOUBLE_EQ(mps::ramped_speed(0.04, 0.5, 0.7), 0.04);
  EXPECT_DOUBLE_EQ(mps::ramped_speed(0.04, 0.0, 0.0), 0.04);   // no ramp
}

TEST(OpenBoundary, LayersDueAfterOneSpacing)
{
  mps::InflowLattice lat;
  lat.l0 = 0.003;
  lat.s_create = 0.0015;
  lat.layers = 4;
  EXPECT_EQ(lat.layers_due(0.0015 + 0.0029), 0);
  // rounding of x += u dt may leave the layer a hair short
  EXPECT_EQ(lat.layers_due(0.0015 + 0.003 * (1.0 - 1e-9)), 1);
  EXPECT_EQ(lat.layers_due(0.0015 + 0.0061), 2);
  EXPECT_DOUBLE_EQ(lat.new_layer_depth(0.0046, 1), 0.0016);
  // the fourth layer from the new upstream one is the last kept
  EXPECT_NEAR(lat.release_depth(0.0015), 0.0015 + 3.5 * 0.003, 1e-15);
  EXPECT_DOUBLE_EQ(lat.length(), 0.012);
}

TEST(OpenBoundary, CountLayersOnTheLatticeOnly)
{
  const std::vector<double> on = {0.0015, 0.0045, 0.0075, 0.0045, 0.0015};
  EXPECT_EQ(mps::count_layers(on.data(), 5, 0.0015, 0.003, 0.01, nullptr), 3);
  const std::vector<double> off = {0.0015, 0.0045, 0.0060};
  double bad = 0.0;
  EXPECT_EQ(mps::count_layers(off.data(), 3, 0.0015, 0.003, 0.01, &bad), -1);
  EXPECT_DOUBLE_EQ(bad, 0.0060);
}

TEST(OpenBoundary, OutletShiftMeetsEq532)
{
  // inflow 60 particles at 0.05 over 3 layers, outflow zone of the same length
  const double sum_in = 60 * 0.05, len = 0.015;
  std::vector<double> u = {0.03, 0.05, 0.06, 0.07, 0.02};
  double sum_out = 0.0;
  for (double v : u) sum_out += v;
  const double c = mps::outlet_shift(sum_in, len, sum_out, static_cast<long>(u.size()), len);
  double after = 0.0;
  for (double v : u) after += v + c;
  EXPECT_NEAR(after, sum_in, 1e-12);   // sum_I u = sum_J u
  // a longer zone carries proportionally more
  const double c2 = mps::outlet_shift(sum_in, len, sum_out, static_cast<long>(u.size()), 2 * len);
  EXPECT_NEAR(sum_out + 5 * c2, 2 * sum_in, 1e-12);
  // contrast: the unshifted velocities do not meet it
  EXPECT_GT(std::fabs(sum_out - sum_in), 1.0);
  EXPECT_EQ(mps::outlet_shift(sum_in, len, 0.0, 0, len), 0.0);   // empty zone
}

}  // namespace
