#include "mps/operators.h"

#include <algorithm>
#include <cmath>

namespace mps {

double Operators::number_density(const NeighbourList &list, int i) const
{
  double n = 0.0;
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) n += list.weight[k];
  return n;
}

void Operators::gradient(const NeighbourList &list, const double *phi, const int *kind, int i,
                         bool use_minimum, double out[3]) const
{
  double ref = phi[i];
  if (use_minimum)
    for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
      const int j = list.index[k];
      if (has_pressure(kind[j])) ref = std::min(ref, phi[j]);
    }
  out[0] = out[1] = out[2] = 0.0;
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    const int j = list.index[k];
    if (!has_pressure(kind[j])) continue;
    const double r = list.dist[k];
    const double f = (phi[j] - ref) * list.weight[k] / (r * r);
    const double *d = &list.dx[3 * k];
    out[0] += f * d[0];
    out[1] += f * d[1];
    out[2] += f * d[2];
  }
  const double scale = lat_.dimension / lat_.n0;
  out[0] *= scale;
  out[1] *= scale;
  out[2] *= scale;
}

double Operators::laplacian(const NeighbourList &list, const double *phi, int i) const
{
  double sum = 0.0;
  for (int k = list.start[i]; k < list.start[i + 1]; ++k)
    sum += (phi[list.index[k]] - phi[i]) * list.weight[k];
  return laplacian_factor() * sum;
}

void Operators::laplacian(const NeighbourList &list, double **v, int i, double out[3]) const
{
  double s[3] = {0.0, 0.0, 0.0};
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    const int j = list.index[k];
    const double w = list.weight[k];
    for (int d = 0; d < 3; ++d) s[d] += (v[j][d] - v[i][d]) * w;
  }
  const double f = laplacian_factor();
  for (int d = 0; d < 3; ++d) out[d] = f * s[d];
}

bool Operators::is_free_surface(const NeighbourList &list, double n_i, int i, double beta,
                                double aux_threshold) const
{
  if (list.count(i) == 0) return true;
  if (n_i >= beta * lat_.n0) return false;
  if (aux_threshold <= 0.0) return true;
  double s[3] = {0.0, 0.0, 0.0};
  for (int k = list.start[i]; k < list.start[i + 1]; ++k)
    for (int d = 0; d < 3; ++d) s[d] += list.dx[3 * k + d];
  const double limit = aux_threshold * lat_.l0;
  return std::fabs(s[0]) > limit || std::fabs(s[1]) > limit || std::fabs(s[2]) > limit;
}

}  // namespace mps
