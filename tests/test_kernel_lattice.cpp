#include <gtest/gtest.h>
#include "mps/lattice.h"
TEST(Lattice, Placeholder2D) {
  mps::Kernel k(mps::KernelType::Traditional, 2.1);
  auto c = mps::calibrate_lattice(2, 1.0, k);
  EXPECT_EQ(c.neighbours, 12);
}
