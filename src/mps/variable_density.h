// The variable-density Laplacian of the multi-fluid and two-fluid PPE
// (SCHEMES.md 6.2; the dissertation's eq. 3.2.64 for Model 4):
//   rho_ref div(grad P / rho)_i  ~  sum_j c_ij (P_j - P_i)
// with c_ij the Laplacian's pair coefficient a_ij (eq. 1.4 or HL) weighted
// by the density form.  No host header.
#pragma once

#include "mps/neighbours.h"

namespace mps {

// MEAN weights each pair by 2 rho_ref / (rho_i + rho_j), which keeps the
// matrix symmetric; ROW by rho_ref / rho_i (nonsymmetric, and without the
// density-gradient term); GRADIENT is ROW minus the density-gradient term
// (rho_ref / rho_i^2) <grad rho>_i . <grad P>_i of eq. 3.2.64, both
// gradients in the Taylor form (phi_j - phi_i) of eq. 1.3 (nonsymmetric).
enum class DensityForm { MEAN, ROW, GRADIENT };

struct DensityRow {
  DensityForm form = DensityForm::MEAN;
  double rho_ref = 1.0, rho_i = 1.0;
  double grad_rho[3] = {0.0, 0.0, 0.0};   // GRADIENT only
  double gradient_scale = 0.0;            // d / n0 of eq. 1.3
};

// The row of particle i; its density gradient over the neighbours with
// has_pressure(kind) (the points of the pressure gradient).
DensityRow density_row(DensityForm form, const NeighbourList &list, const int *kind,
                       const double *rho, int i, double rho_ref, int dimension, double n0);

// c_ij of pair k of row i, given its Laplacian coefficient a_ij and the
// neighbour's density.
double density_weight(const DensityRow &row, const NeighbourList &list, int k, double a,
                      double rho_j, int dimension);

}  // namespace mps
