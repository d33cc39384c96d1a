// Large spheres overlapping the water (DEM-MPS Models 2 and 3, SCHEMES.md
// 6.2-6.3, doc/theory.md): the occupation rate and the momentum exchange.
// Each property is paired with a contrast case that fails.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mps/occupation.h"
#include "mps/sphere_exchange.h"

using namespace mps;

namespace {

// midpoint sampling of the cell on n^d points: the slow, obviously right answer
double sampled_rate(const double q[3], double r, double l0, int dim, int n)
{
  long inside = 0, total = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < (dim == 3 ? n : 1); ++c) {
        const double x = q[0] + l0 * ((a + 0.5) / n - 0.5);
        const double y = q[1] + l0 * ((b + 0.5) / n - 0.5);
        const double z = dim == 3 ? q[2] + l0 * ((c + 0.5) / n - 0.5) : 0.0;
        inside += x * x + y * y + z * z < r * r;
        ++total;
      }
  return double(inside) / total;
}

// sum of eps l0^d over the lattice of spacing l0 for a sphere centred at c;
// centre_only: count whole cells whose centre is inside (no occupation rate)
double lattice_volume(const double c[3], double r, double l0, int dim, bool centre_only)
{
  const int n = static_cast<int>(std::ceil(r / l0)) + 2;
  double sum = 0.0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = (dim == 3 ? -n : 0); k <= (dim == 3 ? n : 0); ++k) {
        const double q[3] = {i * l0 - c[0], j * l0 - c[1], dim == 3 ? k * l0 - c[2] : 0.0};
        const double eps = centre_only ? (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] < r * r)
                                       : occupation_rate(q, r, l0, dim);
        sum += eps * std::pow(l0, dim);
      }
  return sum;
}

}  // namespace

TEST(Occupation, DiscRectangleClosedCases)
{
  const double r = 1.3;
  EXPECT_NEAR(disc_rectangle_area(r, -5, 5, -5, 5), M_PI * r * r, 1e-13);
  EXPECT_NEAR(disc_rectangle_area(r, 0, 5, 0, 5), 0.25 * M_PI * r * r, 1e-13);
  EXPECT_NEAR(disc_rectangle_area(r, -5, 5, 0.0, 5), 0.5 * M_PI * r * r, 1e-13);
  // the segment above y = r/2: r^2 (theta - sin theta) / 2 with theta = 2 pi / 3
  const double theta = 2.0 * M_PI / 3.0;
  EXPECT_NEAR(disc_rectangle_area(r, -5, 5, 0.5 * r, 5), 0.5 * r * r * (theta - std::sin(theta)),
              1e-13);
  EXPECT_EQ(disc_rectangle_area(r, 2, 3, -1, 1), 0.0);
}

TEST(Occupation, BallBoxClosedCases)
{
  const double r = 0.7, v = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(ball_box_volume(r, -1, 1, -1, 1, -1, 1), v, 1e-12 * v);
  EXPECT_NEAR(ball_box_volume(r, 0, 1, 0, 1, 0, 1), v / 8.0, 1e-12 * v);
  // the cap above z = r/2: pi h^2 (3 r - h) / 3 with h = r/2
  const double h = 0.5 * r;
  EXPECT_NEAR(ball_box_volume(r, -1, 1, -1, 1, 0.5 * r, 1), M_PI * h * h * (3 * r - h) / 3.0,
              1e-12 * v);
}

// each cell against 400^2 (2D) and 160^3 (3D) samples, at cells the surface cuts
TEST(Occupation, CellsAgreeWithSampling)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double l0 = 1.0, r = 2.6;
  for (int dim : {2, 3}) {
    int cut = 0;
    for (int trial = 0; trial < 40; ++trial) {
      double q[3] = {u(rng), u(rng), dim == 3 ? u(rng) : 0.0};
      const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      const double at = r + 0.5 * u(rng);   // centre within l0/2 of the surface
      for (double &c : q) c *= at / n;
      const double eps = occupation_rate(q, r, l0, dim);
      const double sampled = sampled_rate(q, r, l0, dim, dim == 2 ? 400 : 160);
      EXPECT_NEAR(eps, sampled, dim == 2 ? 3e-3 : 1e-2) << "dim " << dim << " trial " << trial;
      cut += eps > 0.0 && eps < 1.0;
    }
    EXPECT_GT(cut, 30);   // the trials did test partial cells
  }
}

// The volume test: sum eps_i l0^d over the lattice equals the
// sphere's volume within 1 %, for positions off the lattice.  The cells tile
// space, so with exact cell overlaps the sum is exact; counting the cells
// whose centre is inside (the contrast) misses by more than 1 %.
TEST(Occupation, LatticeSumIsTheVolume)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double l0 = 1.0;
  for (int dim : {2, 3})
    for (double d_over_l0 : {5.0, 10.0, 20.0}) {
      if (dim == 3 && d_over_l0 > 10.0) continue;   // 3D at 20 l0: slow, nothing new
      const double r = 0.5 * d_over_l0 * l0, v = sphere_volume(r, dim);
      double worst_centre = 0.0;
      for (int trial = 0; trial < 4; ++trial) {
        const double c[3] = {u(rng) * l0, u(rng) * l0, dim == 3 ? u(rng) * l0 : 0.0};
        const double sum = lattice_volume(c, r, l0, dim, false);
        EXPECT_NEAR(sum / v, 1.0, 1e-9) << "dim " << dim << " d/l0 " << d_over_l0;
        worst_centre =
            std::max(worst_centre, std::fabs(lattice_volume(c, r, l0, dim, true) / v - 1.0));
      }
      if (d_over_l0 == 5.0) EXPECT_GT(worst_centre, 0.01) << "dim " << dim;
    }
}

namespace {

struct Water {
  std::vector<double> m, eps, q, u;   // q and u: 3 per particle
};

Water random_water(int n, double radius, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> pos(-radius, radius), vel(-1.0, 1.0), rate(0.0, 1.0);
  Water w;
  for (int j = 0; j < n; ++j) {
    w.m.push_back(0.5 + rate(rng));
    w.eps.push_back(rate(rng));
    for (int c = 0; c < 3; ++c) {
      w.q.push_back(pos(rng));
      w.u.push_back(vel(rng));
    }
  }
  return w;
}

SphereExchange sums_of(const Water &w)
{
  SphereExchange ex;
  for (size_t j = 0; j < w.m.size(); ++j) ex.add(w.m[j], w.eps[j], &w.q[3 * j], &w.u[3 * j]);
  return ex;
}

}  // namespace

// momentum and angular momentum (about the centre) given to the water equal
// those the sphere loses, to round-off
TEST(SphereExchange, ConservesMomentumAndAngularMomentum)
{
  std::mt19937 rng(3);
  const double radius = 0.3, mass = 2.0, inertia = sphere_inertia(mass, radius, 3);
  const Water w = random_water(200, radius, rng);
  const SphereExchange ex = sums_of(w);
  const double v[3] = {0.2, -0.4, 0.1}, omega[3] = {1.0, -2.0, 3.0};
  double v2[3], w2[3];
  ASSERT_TRUE(ex.solve(mass, inertia, v, omega, v2, w2));
  double p_water[3] = {0, 0, 0}, l_water[3] = {0, 0, 0};
  for (size_t j = 0; j < w.m.size(); ++j) {
    double target[3], du[3];
    rigid_velocity(v2, w2, &w.q[3 * j], target);
    for (int c = 0; c < 3; ++c) du[c] = w.m[j] * w.eps[j] * (target[c] - w.u[3 * j + c]);
    const double *q = &w.q[3 * j];
    for (int c = 0; c < 3; ++c) p_water[c] += du[c];
    l_water[0] += q[1] * du[2] - q[2] * du[1];
    l_water[1] += q[2] * du[0] - q[0] * du[2];
    l_water[2] += q[0] * du[1] - q[1] * du[0];
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(p_water[c] + mass * (v2[c] - v[c]), 0.0, 1e-12);
    EXPECT_NEAR(l_water[c] + inertia * (w2[c] - omega[c]), 0.0, 1e-12);
  }
  // the exchange did something: the contrast of "nothing happened" fails
  EXPECT_GT(std::fabs(v2[0] - v[0]) + std::fabs(w2[2] - omega[2]), 1e-3);
}

// water moving rigidly with the sphere exchanges nothing
TEST(SphereExchange, CoMovingWaterExchangesNothing)
{
  std::mt19937 rng(5);
  Water w = random_water(100, 0.2, rng);
  const double v[3] = {0.3, 0.1, -0.2}, omega[3] = {0.5, 0.0, -1.5};
  for (size_t j = 0; j < w.m.size(); ++j) rigid_velocity(v, omega, &w.q[3 * j], &w.u[3 * j]);
  double v2[3], w2[3];
  ASSERT_TRUE(sums_of(w).solve(1.0, 0.01, v, omega, v2, w2));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(v2[c], v[c], 1e-12);
    EXPECT_NEAR(w2[c], omega[c], 1e-12);
  }
}

// A sphere lighter than the water it overlaps: the implicit exchange damps
// the slip velocity every step; the explicit one of eq. 3.2.36 (the sphere
// takes the impulse computed with its old velocity) makes it grow.
TEST(SphereExchange, ImplicitIsStableForLightSpheres)
{
  const double water_mass = 1.0, sphere_mass = 0.5;   // density ratio 0.5
  const double q[3] = {0, 0, 0}, zero[3] = {0, 0, 0};
  double u_imp = 1.0, v_imp = 0.0, u_exp = 1.0, v_exp = 0.0;
  for (int step = 0; step < 20; ++step) {
    SphereExchange ex;
    const double u[3] = {u_imp, 0, 0};
    ex.add(water_mass, 1.0, q, u);
    const double v[3] = {v_imp, 0, 0};
    double v2[3], w2[3];
    ASSERT_TRUE(ex.solve(sphere_mass, 1.0, v, zero, v2, w2));
    u_imp = v2[0];   // eps = 1: the water takes the sphere's velocity
    v_imp = v2[0];
    // explicit: the water relaxes to the old sphere velocity, the sphere takes -impulse
    const double impulse = water_mass * (v_exp - u_exp);
    u_exp = v_exp;
    v_exp -= impulse / sphere_mass;
  }
  EXPECT_NEAR(u_imp - v_imp, 0.0, 1e-14);
  EXPECT_NEAR(v_imp, water_mass / (water_mass + sphere_mass), 1e-12);   // momentum shared
  EXPECT_GT(std::fabs(u_exp - v_exp), 1e3);
}
