#include "mps/sphere_exchange.h"

#include <cmath>
#include <utility>

namespace mps {

namespace {

// B = [I | -[q]x], the 3 x 6 map from (U, Omega) to U + Omega x q
void rigid_map(const double q[3], double B[3][6])
{
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 6; ++c) B[r][c] = (r == c) ? 1.0 : 0.0;
  // Omega x q = (wy qz - wz qy, wz qx - wx qz, wx qy - wy qx)
  B[0][4] = q[2];
  B[0][5] = -q[1];
  B[1][3] = -q[2];
  B[1][5] = q[0];
  B[2][3] = q[1];
  B[2][4] = -q[0];
}

}  // namespace

void SphereExchange::clear()
{
  for (double &s : sums_) s = 0.0;
}

void SphereExchange::add(double m, double eps, const double q[3], const double u[3])
{
  const double w = m * eps;
  if (w == 0.0) return;
  double B[3][6];
  rigid_map(q, B);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      double bb = 0.0;
      for (int k = 0; k < 3; ++k) bb += B[k][r] * B[k][c];
      sums_[6 * r + c] += w * bb;
    }
    double bu = 0.0;
    for (int k = 0; k < 3; ++k) bu += B[k][r] * u[k];
    sums_[36 + r] += w * bu;
  }
}

bool SphereExchange::solve(double mass, double inertia, const double v[3], const double omega[3],
                           double v_new[3], double omega_new[3]) const
{
  // (M_s + A) x' = M_s x + b by Gaussian elimination with partial pivoting
  double a[6][7];
  const double diag[6] = {mass, mass, mass, inertia, inertia, inertia};
  const double x[6] = {v[0], v[1], v[2], omega[0], omega[1], omega[2]};
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) a[r][c] = sums_[6 * r + c] + (r == c ? diag[r] : 0.0);
    a[r][6] = diag[r] * x[r] + sums_[36 + r];
  }
  for (int col = 0; col < 6; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 6; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
    if (!(std::fabs(a[pivot][col]) > 0.0)) return false;
    if (pivot != col)
      for (int c = 0; c < 7; ++c) std::swap(a[col][c], a[pivot][c]);
    for (int r = col + 1; r < 6; ++r) {
      const double f = a[r][col] / a[col][col];
      for (int c = col; c < 7; ++c) a[r][c] -= f * a[col][c];
    }
  }
  double out[6];
  for (int r = 5; r >= 0; --r) {
    double s = a[r][6];
    for (int c = r + 1; c < 6; ++c) s -= a[r][c] * out[c];
    out[r] = s / a[r][r];
  }
  for (int d = 0; d < 3; ++d) {
    v_new[d] = out[d];
    omega_new[d] = out[3 + d];
  }
  return true;
}

void rigid_velocity(const double v[3], const double omega[3], const double q[3], double out[3])
{
  out[0] = v[0] + omega[1] * q[2] - omega[2] * q[1];
  out[1] = v[1] + omega[2] * q[0] - omega[0] * q[2];
  out[2] = v[2] + omega[0] * q[1] - omega[1] * q[0];
}

double sphere_volume(double radius, int dimension)
{
  return dimension == 2 ? M_PI * radius * radius : 4.0 / 3.0 * M_PI * radius * radius * radius;
}

}  // namespace mps
