#include "mps/lattice.h"

#include <cmath>

namespace mps {

LatticeConstants calibrate_lattice(int dimension, double l0, const Kernel &kernel)
{
  LatticeConstants c;
  c.dimension = dimension;
  c.l0 = l0;
  const int reach = static_cast<int>(std::ceil(kernel.re() / l0)) + 1;
  const int kmax = dimension == 3 ? reach : 0;
  double sum_w = 0.0, sum_r2w = 0.0, sum_dwr = 0.0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -kmax; k <= kmax; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;
        const double r2 = l0 * l0 * double(i * i + j * j + k * k);
        const double r = std::sqrt(r2);
        if (r >= kernel.re()) continue;
        const double w = kernel.w(r);
        ++c.neighbours;
        sum_w += w;
        sum_r2w += r2 * w;
        sum_dwr += kernel.dw(r) * r;
      }
  c.n0 = sum_w;
  c.lambda = sum_w > 0.0 ? sum_r2w / sum_w : 0.0;
  c.kappa = sum_w > 0.0 ? -sum_dwr / (dimension * sum_w) : 1.0;
  return c;
}

}  // namespace mps
