#include "mps/bodies.h"

#include <algorithm>
#include <cmath>

namespace mps {

void BodyIndex::build(const std::vector<long> &local_keys, MPI_Comm world)
{
  std::vector<long> mine(local_keys);
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  int nprocs = 1;
  MPI_Comm_size(world, &nprocs);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int r = 1; r < nprocs; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<long> all(offsets[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), count, MPI_LONG, all.data(), counts.data(), offsets.data(), MPI_LONG,
                 world);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  keys_.swap(all);
}

int BodyIndex::row(long key) const
{
  auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
  return it != keys_.end() && *it == key ? static_cast<int>(it - keys_.begin()) : -1;
}

namespace {
// sums per body, about the origin, then moved to the centre of mass
enum Sum {
  S_MASS = 0, S_MX = 1, S_MV = 4, S_F = 7, S_XF = 10, S_L = 13, S_I = 16,   // I: xx yy zz xy xz yz
  S_FTOT = 22, S_ATOMS = 25, S_SPIN = 26, S_COUNT = 29, SUMS = 30
};

void cross(const double *a, const double *b, double *out)
{
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

// x = A^-1 b for a symmetric 3x3 A (xx yy zz xy xz yz); false if singular
bool solve_symmetric(const double *I, const double *b, double *x)
{
  const double a[3][3] = {{I[0], I[3], I[4]}, {I[3], I[1], I[5]}, {I[4], I[5], I[2]}};
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  const double scale = std::max({std::fabs(I[0]), std::fabs(I[1]), std::fabs(I[2])});
  if (scale <= 0.0 || std::fabs(det) <= 1e-12 * scale * scale * scale) return false;
  const double inv[3][3] = {
      {a[1][1] * a[2][2] - a[1][2] * a[2][1], a[0][2] * a[2][1] - a[0][1] * a[2][2],
       a[0][1] * a[1][2] - a[0][2] * a[1][1]},
      {a[1][2] * a[2][0] - a[1][0] * a[2][2], a[0][0] * a[2][2] - a[0][2] * a[2][0],
       a[0][2] * a[1][0] - a[0][0] * a[1][2]},
      {a[1][0] * a[2][1] - a[1][1] * a[2][0], a[0][1] * a[2][0] - a[0][0] * a[2][1],
       a[0][0] * a[1][1] - a[0][1] * a[1][0]}};
  for (int r = 0; r < 3; ++r) x[r] = (inv[r][0] * b[0] + inv[r][1] * b[1] + inv[r][2] * b[2]) / det;
  return true;
}
}  // namespace

void body_table(const BodyAtoms &atoms, int nbody, const double gravity[3], int dimension,
                MPI_Comm world, std::vector<double> &table)
{
  std::vector<double> local(static_cast<size_t>(nbody) * SUMS, 0.0), sums(local.size(), 0.0);
  for (int i = 0; i < atoms.n; ++i) {
    const int b = atoms.row[i];
    if (b < 0) continue;
    double *s = &local[static_cast<size_t>(b) * SUMS];
    const double m = atoms.mass[i];
    const double *x = &atoms.x[3 * i], *v = &atoms.v[3 * i], *f = &atoms.f_hydro[3 * i];
    double xf[3], xv[3];
    cross(x, f, xf);
    cross(x, v, xv);
    s[S_MASS] += m;
    for (int c = 0; c < 3; ++c) {
      s[S_MX + c] += m * x[c];
      s[S_MV + c] += m * v[c];
      s[S_F + c] += f[c];
      s[S_XF + c] += xf[c] + (atoms.t_hydro ? atoms.t_hydro[3 * i + c] : 0.0);
      s[S_L + c] += m * xv[c];
      if (atoms.f_total) s[S_FTOT + c] += atoms.f_total[3 * i + c];
      if (atoms.omega) s[S_SPIN + c] += atoms.omega[3 * i + c];
    }
    const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    s[S_I + 0] += m * (r2 - x[0] * x[0]);
    s[S_I + 1] += m * (r2 - x[1] * x[1]);
    s[S_I + 2] += m * (r2 - x[2] * x[2]);
    s[S_I + 3] -= m * x[0] * x[1];
    s[S_I + 4] -= m * x[0] * x[2];
    s[S_I + 5] -= m * x[1] * x[2];
    s[S_ATOMS] += atoms.mps ? atoms.mps[i] : 1;
    s[S_COUNT] += 1.0;
  }
  MPI_Allreduce(local.data(), sums.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM, world);
  table.assign(static_cast<size_t>(nbody) * BODY_COLUMNS, 0.0);
  for (int b = 0; b < nbody; ++b) {
    const double *s = &sums[static_cast<size_t>(b) * SUMS];
    double *t = &table[static_cast<size_t>(b) * BODY_COLUMNS];
    const double M = s[S_MASS];
    t[BODY_MASS] = M;
    t[BODY_ATOMS] = s[S_ATOMS];
    if (M <= 0.0) continue;
    double xc[3], vc[3];
    for (int c = 0; c < 3; ++c) {
      xc[c] = s[S_MX + c] / M;
      vc[c] = s[S_MV + c] / M;
      t[BODY_XCM + c] = xc[c];
      t[BODY_VCM + c] = vc[c];
      t[BODY_FHYDRO + c] = s[S_F + c];
      t[BODY_FCONTACT + c] = s[S_FTOT + c] - s[S_F + c] - M * gravity[c];
    }
    // torque and angular momentum about the centre of mass
    double xcf[3], xcv[3], T[3], L[3];
    cross(xc, &s[S_F], xcf);
    cross(xc, vc, xcv);
    for (int c = 0; c < 3; ++c) {
      T[c] = s[S_XF + c] - xcf[c];
      L[c] = s[S_L + c] - M * xcv[c];
      t[BODY_THYDRO + c] = T[c];
    }
    const double r2 = xc[0] * xc[0] + xc[1] * xc[1] + xc[2] * xc[2];
    const double I[6] = {s[S_I + 0] - M * (r2 - xc[0] * xc[0]), s[S_I + 1] - M * (r2 - xc[1] * xc[1]),
                         s[S_I + 2] - M * (r2 - xc[2] * xc[2]), s[S_I + 3] + M * xc[0] * xc[1],
                         s[S_I + 4] + M * xc[0] * xc[2], s[S_I + 5] + M * xc[1] * xc[2]};
    double w[3] = {0.0, 0.0, 0.0};
    // a body of one atom (or one too small to resolve) spins as its atom
    const double extent = I[0] + I[1] + I[2];
    const bool resolved = s[S_COUNT] > 1.0 && extent > 0.0;
    if (resolved && dimension == 2) {
      w[2] = I[2] > 0.0 ? L[2] / I[2] : 0.0;
    } else if (!resolved || !solve_symmetric(I, L, w)) {
      for (int c = 0; c < 3; ++c) w[c] = s[S_COUNT] > 0.0 ? s[S_SPIN + c] / s[S_COUNT] : 0.0;
    }
    for (int c = 0; c < 3; ++c) t[BODY_OMEGA + c] = w[c];
  }
}

double hertz_contact_time(double m_eff, double r_eff, double e_eff, double speed)
{
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * speed), 0.2);
}

}  // namespace mps
