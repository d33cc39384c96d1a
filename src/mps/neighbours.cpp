#include "mps/neighbours.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mps/error.h"

namespace mps {

void build_neighbours(double **x, int nlocal, int nall, int dimension,
                      const Kernel &kernel, const int *include, NeighbourList &list)
{
  const double re = kernel.re();
  double lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<double>::max();
    hi[d] = -std::numeric_limits<double>::max();
  }
  for (int i = 0; i < nall; ++i) {
    if (!include[i]) continue;
    for (int d = 0; d < dimension; ++d) {
      const double xi = x[i][d];
      if (!std::isfinite(xi)) {
        char msg[256];
        std::snprintf(msg, sizeof msg,
                      "non-finite position of particle %d (%s) in the neighbour search: "
                      "the flow has diverged; reduce the timestep or check the setup",
                      i, i < nlocal ? "local" : "ghost");
        throw Error(msg);
      }
      lo[d] = std::min(lo[d], xi);
      hi[d] = std::max(hi[d], xi);
    }
  }
  int ncell[3] = {1, 1, 1};
  for (int d = 0; d < dimension; ++d) {
    if (hi[d] < lo[d]) { lo[d] = hi[d] = 0.0; }
    ncell[d] = std::max(1, static_cast<int>((hi[d] - lo[d]) / re) + 1);
  }
  const long total_cells = long(ncell[0]) * ncell[1] * ncell[2];
  if (total_cells > 64L * (nall + 1))
    throw Error("particles are spread over a region far larger than the fluid "
                "(cell list would need too many cells): check for particles that "
                "left the domain");

  auto cell_of = [&](int i, int c[3]) {
    for (int d = 0; d < 3; ++d) {
      c[d] = d < dimension ? static_cast<int>((x[i][d] - lo[d]) / re) : 0;
      c[d] = std::min(std::max(c[d], 0), ncell[d] - 1);
    }
  };

  // counting sort of particles by cell
  std::vector<int> cell_start(total_cells + 1, 0), order;
  std::vector<int> cell_id(nall, -1);
  for (int i = 0; i < nall; ++i) {
    if (!include[i]) continue;
    int c[3];
    cell_of(i, c);
    cell_id[i] = (c[2] * ncell[1] + c[1]) * ncell[0] + c[0];
    ++cell_start[cell_id[i] + 1];
  }
  for (long c = 0; c < total_cells; ++c) cell_start[c + 1] += cell_start[c];
  order.resize(cell_start[total_cells]);
  {
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (int i = 0; i < nall; ++i)
      if (cell_id[i] >= 0) order[fill[cell_id[i]]++] = i;
  }

  list.start.assign(nlocal + 1, 0);
  list.index.clear();
  list.dist.clear();
  list.weight.clear();
  list.dx.clear();
  const double re2 = re * re;
  const int zreach = dimension == 3 ? 1 : 0;
  for (int i = 0; i < nlocal; ++i) {
    list.start[i] = static_cast<int>(list.index.size());
    if (!include[i]) continue;
    int c[3];
    cell_of(i, c);
    for (int cz = c[2] - zreach; cz <= c[2] + zreach; ++cz) {
      if (cz < 0 || cz >= ncell[2]) continue;
      for (int cy = c[1] - 1; cy <= c[1] + 1; ++cy) {
        if (cy < 0 || cy >= ncell[1]) continue;
        for (int cx = c[0] - 1; cx <= c[0] + 1; ++cx) {
          if (cx < 0 || cx >= ncell[0]) continue;
          const long cell = (long(cz) * ncell[1] + cy) * ncell[0] + cx;
          for (int k = cell_start[cell]; k < cell_start[cell + 1]; ++k) {
            const int j = order[k];
            if (j == i) continue;
            const double dx = x[j][0] - x[i][0];
            const double dy = x[j][1] - x[i][1];
            const double dz = dimension == 3 ? x[j][2] - x[i][2] : 0.0;
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= re2) continue;
            const double r = std::sqrt(r2);
            if (r <= 0.0) {
              char msg[256];
              std::snprintf(msg, sizeof msg,
                            "two particles (%d and %d) sit at the same position: "
                            "check the initial configuration for duplicates", i, j);
              throw Error(msg);
            }
            list.index.push_back(j);
            list.dist.push_back(r);
            list.weight.push_back(kernel.w(r));
            list.dx.push_back(dx);
            list.dx.push_back(dy);
            list.dx.push_back(dz);
          }
        }
      }
    }
  }
  list.start[nlocal] = static_cast<int>(list.index.size());
}

}  // namespace mps
