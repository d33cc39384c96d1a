#include "mps/variable_density.h"

#include "mps/operators.h"

namespace mps {

DensityRow density_row(DensityForm form, const NeighbourList &list, const int *kind,
                       const double *rho, int i, double rho_ref, int dimension, double n0)
{
  DensityRow row;
  row.form = form;
  row.rho_ref = rho_ref;
  row.rho_i = rho[i];
  row.gradient_scale = dimension / n0;
  if (form != DensityForm::GRADIENT) return row;
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    const int j = list.index[k];
    if (!has_pressure(kind[j])) continue;
    const double f = (rho[j] - rho[i]) * list.weight[k] / (list.dist[k] * list.dist[k]);
    for (int c = 0; c < dimension; ++c) row.grad_rho[c] += f * list.dx[3 * k + c];
  }
  for (int c = 0; c < dimension; ++c) row.grad_rho[c] *= row.gradient_scale;   // eq. 1.3
  return row;
}

double density_weight(const DensityRow &row, const NeighbourList &list, int k, double a,
                      double rho_j, int dimension)
{
  if (row.form == DensityForm::MEAN) return a * 2.0 * row.rho_ref / (row.rho_i + rho_j);
  double c = a * row.rho_ref / row.rho_i;
  if (row.form == DensityForm::GRADIENT) {
    // (rho_ref / rho_i^2) <grad rho>_i . (d/n0) (P_j - P_i) r_ij w_ij / r_ij^2
    double along = 0.0;
    for (int d = 0; d < dimension; ++d) along += row.grad_rho[d] * list.dx[3 * k + d];
    const double r = list.dist[k];
    c -= row.rho_ref / (row.rho_i * row.rho_i) * row.gradient_scale * along * list.weight[k] / (r * r);
  }
  return c;
}

}  // namespace mps
