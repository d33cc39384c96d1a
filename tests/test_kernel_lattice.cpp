// Kernels and reference-lattice constants against SCHEMES.md 1.2 and 5.
#include <gtest/gtest.h>

#include <cmath>

#include "mps/kernel.h"
#include "mps/lattice.h"

using mps::Kernel;
using mps::KernelType;

struct TableRow { int dim; double re; int neighbours; double n0; double lambda; };

// SCHEMES.md 1.2 (traditional kernel; lambda in l0^2)
TEST(Lattice, TraditionalTable)
{
  const TableRow rows[] = {{2, 2.1, 12, 6.5397, 1.3884}, {2, 3.1, 28, 18.976, 2.4485},
                           {2, 4.0, 44, 35.609, 3.7071}, {3, 2.1, 32, 14.419, 1.7017},
                           {3, 3.1, 122, 54.321, 3.2434}, {3, 4.0, 250, 123.99, 5.2120}};
  for (const TableRow &r : rows) {
    const double l0 = 0.004;   // any spacing: n0 is scale-free, lambda scales as l0^2
    auto c = mps::calibrate_lattice(r.dim, l0, Kernel(KernelType::Traditional, r.re * l0));
    EXPECT_EQ(c.neighbours, r.neighbours) << r.dim << "D re=" << r.re;
    EXPECT_NEAR(c.n0, r.n0, 5e-4 * r.n0) << r.dim << "D re=" << r.re;
    EXPECT_NEAR(c.lambda / (l0 * l0), r.lambda, 5e-4 * r.lambda) << r.dim << "D re=" << r.re;
  }
}

// SCHEMES.md 5 (Wendland C2)
TEST(Lattice, WendlandTable)
{
  const TableRow rows[] = {{2, 2.1, 12, 1.04285, 1.1614}, {2, 3.1, 28, 3.33303, 1.7282},
                           {3, 2.1, 32, 1.84874, 1.3080}, {3, 3.1, 122, 7.93961, 2.1576}};
  for (const TableRow &r : rows) {
    auto c = mps::calibrate_lattice(r.dim, 1.0, Kernel(KernelType::Wendland, r.re));
    EXPECT_EQ(c.neighbours, r.neighbours);
    EXPECT_NEAR(c.n0, r.n0, 5e-4 * r.n0) << r.dim << "D re=" << r.re;
    EXPECT_NEAR(c.lambda, r.lambda, 5e-4 * r.lambda) << r.dim << "D re=" << r.re;
  }
  EXPECT_NEAR(mps::calibrate_lattice(2, 1.0, Kernel(KernelType::Wendland, 2.4)).n0, 1.63149, 1e-4);
  EXPECT_NEAR(mps::calibrate_lattice(3, 1.0, Kernel(KernelType::Wendland, 2.4)).n0, 3.20834, 1e-4);
}

// kappa equals the "HS div of u = -eps r" ratio of SCHEMES.md 0 (same lattice sum)
TEST(Lattice, CompressionResponse)
{
  EXPECT_NEAR(mps::calibrate_lattice(2, 1.0, Kernel(KernelType::Traditional, 2.1)).kappa, 1.42, 0.005);
  EXPECT_NEAR(mps::calibrate_lattice(2, 1.0, Kernel(KernelType::Traditional, 3.1)).kappa, 1.24, 0.005);
  EXPECT_NEAR(mps::calibrate_lattice(2, 1.0, Kernel(KernelType::Wendland, 2.4)).kappa, 1.53, 0.005);
  EXPECT_NEAR(mps::calibrate_lattice(2, 1.0, Kernel(KernelType::Wendland, 3.1)).kappa, 1.29, 0.005);
  EXPECT_NEAR(mps::calibrate_lattice(3, 1.0, Kernel(KernelType::Traditional, 2.1)).kappa, 1.07, 0.01);
}

TEST(Kernel, ValuesAndSupport)
{
  Kernel t(KernelType::Traditional, 2.0);
  EXPECT_DOUBLE_EQ(t.w(1.0), 1.0);
  EXPECT_DOUBLE_EQ(t.w(2.0), 0.0);
  EXPECT_DOUBLE_EQ(t.w(3.0), 0.0);
  Kernel w(KernelType::Wendland, 2.0);
  EXPECT_DOUBLE_EQ(w.w(0.0), 1.0);
  EXPECT_NEAR(w.w(1.0), std::pow(0.5, 4) * 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(w.w(2.0), 0.0);
}

// analytic derivatives against central finite differences
TEST(Kernel, DerivativesMatchFiniteDifferences)
{
  for (KernelType type : {KernelType::Traditional, KernelType::Wendland}) {
    Kernel k(type, 3.1);
    for (double r = 0.3; r < 3.0; r += 0.17) {
      const double h = 1e-5;
      const double fd1 = (k.w(r + h) - k.w(r - h)) / (2 * h);
      const double fd2 = (k.w(r + h) - 2 * k.w(r) + k.w(r - h)) / (h * h);
      EXPECT_NEAR(k.dw(r), fd1, 1e-6 * (1 + std::fabs(fd1))) << mps::kernel_name(type) << " r=" << r;
      EXPECT_NEAR(k.d2w(r), fd2, 1e-3 * (1 + std::fabs(fd2))) << mps::kernel_name(type) << " r=" << r;
    }
  }
}

TEST(Kernel, ParseNames)
{
  KernelType t;
  EXPECT_TRUE(mps::parse_kernel("wendland", t));
  EXPECT_EQ(t, KernelType::Wendland);
  EXPECT_TRUE(mps::parse_kernel("traditional", t));
  EXPECT_EQ(t, KernelType::Traditional);
  EXPECT_FALSE(mps::parse_kernel("cubic", t));
}
