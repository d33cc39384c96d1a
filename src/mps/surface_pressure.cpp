#include "mps/surface_pressure.h"

#include <algorithm>
#include <cmath>

namespace mps {

double extrapolated_surface_pressure(const NeighbourList &list, int i, const double *pressure,
                                     const double *column, double delta)
{
  double wsum = 0.0, psum = 0.0, centroid[3] = {0.0, 0.0, 0.0};
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    const int j = list.index[k];
    if (column[j] < 0.0) continue;   // another surface particle, a void, a P = 0 wall
    const double w = list.weight[k];
    wsum += w;
    psum += w * pressure[j];
    for (int c = 0; c < 3; ++c) centroid[c] += w * list.dx[3 * k + c];
  }
  if (wsum <= 0.0) return 0.0;
  const double d_bar = std::sqrt(centroid[0] * centroid[0] + centroid[1] * centroid[1] +
                                 centroid[2] * centroid[2]) / wsum;
  return std::max(0.0, delta / (delta + d_bar) * psum / wsum);   // eq. S.1
}

}  // namespace mps
