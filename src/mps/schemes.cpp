#include "mps/schemes.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "mps/lattice.h"
#include "mps/operators.h"

namespace mps {

std::string Scheme::name() const
{
  std::string s = cmps ? "CMPS" : "MPS";
  if (hs) s += "-HS";
  if (hl) s += "-HL";
  if (ecs) s += "-ECS";
  if (gc) s += "-GC";
  if (ds) s += "-DS";
  if (spp) s += "-SPP";
  return s;
}

bool parse_scheme(const std::string &text, Scheme &scheme, std::string &error)
{
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, '-');) parts.push_back(part);
  Scheme s;
  if (!text.empty() && text.back() == '-') {
    error = "the scheme string ends with '-'";
    return false;
  }
  if (parts.empty() || (parts[0] != "MPS" && parts[0] != "CMPS")) {
    error = "a scheme string starts with MPS or CMPS";
    return false;
  }
  s.cmps = parts[0] == "CMPS";
  struct Option { const char *name; bool Scheme::*flag; };
  const Option options[] = {{"HS", &Scheme::hs},   {"HL", &Scheme::hl}, {"ECS", &Scheme::ecs},
                            {"GC", &Scheme::gc},   {"DS", &Scheme::ds}, {"SPP", &Scheme::spp}};
  for (size_t k = 1; k < parts.size(); ++k) {
    bool known = false;
    for (const Option &o : options)
      if (parts[k] == o.name) {
        if (s.*o.flag) {
          error = "option -" + parts[k] + " appears twice";
          return false;
        }
        s.*o.flag = true;
        known = true;
      }
    if (!known) {
      error = "unknown option '" + parts[k] + "'; the options are -HS -HL -ECS -GC -DS -SPP";
      return false;
    }
  }
  scheme = s;
  return true;
}

double hl_coefficient(const Kernel &kernel, int dimension, double r)
{
  const double re = kernel.re();
  if (r >= re) return 0.0;
  if (kernel.type() == KernelType::Traditional)
    return (dimension == 2 ? 3.0 : 2.0) * re / (r * r * r);   // SCHEMES.md 2.3
  const double q = r / re, a = 1.0 - q;
  if (dimension == 2) return 60.0 * q * a * a / (re * re);     // SCHEMES.md 5, 2D
  return 40.0 * a * a * a / (re * re);                         // SCHEMES.md 5, Brookshaw
}

SchemeConstants calibrate_schemes(int dimension, double l0, const Kernel &kernel, bool calibrated)
{
  SchemeConstants c;
  double n0 = 0.0, sum_dwr = 0.0, sum_hr2 = 0.0;
  for_each_lattice_neighbour(dimension, l0, kernel.re(), [&](double r) {
    const double h = hl_coefficient(kernel, dimension, r);
    n0 += kernel.w(r);
    sum_dwr += kernel.dw(r) * r;
    sum_hr2 += h * r * r;
    c.hl_sum += h;
  });
  if (!calibrated) return c;
  // HS divergence of u = -eps r on the lattice is kappa times the exact -d eps
  const double kappa = -sum_dwr / (dimension * n0);
  c.hs_scale = 1.0 / kappa;
  // (hl_scale / n0) sum_j h r_j^2 = 2 d, the Laplacian of |r|^2
  c.hl_scale = 2.0 * dimension * n0 / sum_hr2;
  return c;
}

double pnd_rate(const NeighbourList &list, const Kernel &kernel, double **v, int i, int dimension)
{
  double rate = 0.0;
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    const int j = list.index[k];
    const double r = list.dist[k];
    const double *d = &list.dx[3 * k];
    double ru = 0.0;
    for (int c = 0; c < dimension; ++c) ru += d[c] * (v[j][c] - v[i][c]);
    rate += kernel.dw(r) * ru / r;
  }
  return rate;
}

namespace {
double determinant(const double m[9], int dimension)
{
  if (dimension == 2) return m[0] * m[4] - m[1] * m[3];
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
         m[2] * (m[3] * m[7] - m[4] * m[6]);
}
}  // namespace

bool gc_matrix(const NeighbourList &list, const int *kind, int i, double n0, int dimension,
               const double *extra_dx, double extra_w, double C[9])
{
  double m[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  auto add = [&](const double *d, double r, double w) {
    const double f = w / (r * r * n0);
    for (int a = 0; a < dimension; ++a)
      for (int b = 0; b < dimension; ++b) m[3 * a + b] += f * d[a] * d[b];
  };
  for (int k = list.start[i]; k < list.start[i + 1]; ++k)
    if (has_pressure(kind[list.index[k]])) add(&list.dx[3 * k], list.dist[k], list.weight[k]);
  if (extra_w > 0.0) {
    double r2 = 0.0;
    for (int a = 0; a < dimension; ++a) r2 += extra_dx[a] * extra_dx[a];
    add(extra_dx, std::sqrt(r2), extra_w);
  }
  const double det = determinant(m, dimension);
  const double full = std::pow(1.0 / dimension, dimension);
  if (!(det > gc_min_det * full)) return false;
  for (int a = 0; a < 9; ++a) C[a] = 0.0;
  if (dimension == 2) {
    C[0] = m[4] / det;
    C[1] = -m[1] / det;
    C[3] = -m[3] / det;
    C[4] = m[0] / det;
    return true;
  }
  C[0] = (m[4] * m[8] - m[5] * m[7]) / det;
  C[1] = (m[2] * m[7] - m[1] * m[8]) / det;
  C[2] = (m[1] * m[5] - m[2] * m[4]) / det;
  C[3] = (m[5] * m[6] - m[3] * m[8]) / det;
  C[4] = (m[0] * m[8] - m[2] * m[6]) / det;
  C[5] = (m[2] * m[3] - m[0] * m[5]) / det;
  C[6] = (m[3] * m[7] - m[4] * m[6]) / det;
  C[7] = (m[1] * m[6] - m[0] * m[7]) / det;
  C[8] = (m[0] * m[4] - m[1] * m[3]) / det;
  return true;
}

double ds_separation(const double *r_now, double r_now_len, const double *r_pred, double target,
                     int dimension)
{
  double pred2 = 0.0, par = 0.0;
  for (int c = 0; c < dimension; ++c) {
    pred2 += r_pred[c] * r_pred[c];
    par += r_pred[c] * r_now[c] / r_now_len;
  }
  if (pred2 >= target * target) return 0.0;
  const double perp2 = std::max(0.0, pred2 - par * par);
  if (perp2 >= target * target) return 0.0;
  // SCHEMES.md 3.2: delta = sqrt(target^2 - s_perp^2) - s_par
  return std::max(0.0, std::sqrt(target * target - perp2) - par);
}

double inverse_weight(const Kernel &kernel, double weight, double min_dist)
{
  const double re = kernel.re();
  double r;
  if (kernel.type() == KernelType::Traditional) {
    r = re / (weight + 1.0);   // SCHEMES.md 4.1, eq. 5.2.3
  } else if (weight >= 1.0) {
    r = 0.0;                   // w(0) = 1: no distance carries this weight
  } else {
    double lo = 0.0, hi = re;   // w decreases monotonically on (0, re)
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (kernel.w(mid) > weight ? lo : hi) = mid;
    }
    r = 0.5 * (lo + hi);
  }
  return std::max(r, min_dist);
}

double pressure_minimum(const GradientInput &in, int i, bool has_spp)
{
  const NeighbourList &list = *in.list;
  double m = in.pressure[i];
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    const int j = list.index[k];
    if (has_pressure(in.kind[j])) m = std::min(m, in.pressure[j]);
  }
  return has_spp ? std::min(m, 0.0) : m;
}

void scheme_gradient(const GradientInput &in, const Scheme &scheme, int i, const SpacePotential &sp,
                     double out[3], bool *fallback)
{
  const NeighbourList &list = *in.list;
  const int dim = in.dimension;
  const double p_i = in.pressure[i];
  const double ref = scheme.taylor_gradient() ? p_i : pressure_minimum(in, i, sp.present);
  double sum[3] = {0.0, 0.0, 0.0};
  auto add = [&](const double *d, double r, double w, double diff) {
    const double f = diff * w / (r * r);
    for (int c = 0; c < dim; ++c) sum[c] += f * d[c];
  };
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    const int j = list.index[k];
    if (!has_pressure(in.kind[j])) continue;
    const double diff = scheme.cmps ? (p_i + in.pressure[j]) - (ref + in.p_min[j])
                                    : in.pressure[j] - ref;
    add(&list.dx[3 * k], list.dist[k], list.weight[k], diff);
  }
  if (sp.present) {
    // P_spp = 0; its own P_hat is min(0, P_i) since it sees only its parent
    const double diff = scheme.cmps ? p_i - (ref + std::min(0.0, p_i)) : -ref;
    add(sp.dx, sp.dist, sp.weight, diff);
  }
  out[0] = out[1] = out[2] = 0.0;
  double C[9];
  *fallback = false;
  if (scheme.gc && gc_matrix(list, in.kind, i, in.n0, dim, sp.dx, sp.present ? sp.weight : 0.0, C)) {
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b) out[a] += C[3 * a + b] * sum[b] / in.n0;
    return;
  }
  *fallback = scheme.gc;
  for (int a = 0; a < dim; ++a) out[a] = dim * sum[a] / in.n0;
}

long ds_displacements(const NeighbourList &list, const int *kind, const double *rho, int nlocal,
                      const double *shift, double target, int dimension, double *out)
{
  long pairs = 0;
  for (int i = 0; i < nlocal; ++i) {
    for (int c = 0; c < 3; ++c) out[3 * i + c] = 0.0;
    if (!obeys_continuity(kind[i])) continue;
    const bool i_solid = kind[i] == KIND_SOLID;
    const double rho_i = rho ? rho[i] : 1.0;
    for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
      const int j = list.index[k];
      if (kind[j] == KIND_NONE) continue;
      // solid-solid pairs are the DEM's (the granular pair), not DS's
      if (i_solid && kind[j] != KIND_FLUID) continue;
      const double *now = &list.dx[3 * k];
      const bool j_moves = obeys_continuity(kind[j]);
      double pred[3] = {0.0, 0.0, 0.0};
      for (int c = 0; c < dimension; ++c)
        pred[c] = now[c] + (j_moves ? shift[3 * j + c] : 0.0) - shift[3 * i + c];
      const double delta = ds_separation(now, list.dist[k], pred, target, dimension);
      if (delta <= 0.0) continue;
      ++pairs;
      // i moves by -rho_j/(rho_i + rho_j) delta e; a wall does not move
      const double rho_j = rho ? rho[j] : 1.0;
      const double share = j_moves ? rho_j / (rho_i + rho_j) : 1.0;
      for (int c = 0; c < dimension; ++c) out[3 * i + c] -= share * delta * now[c] / list.dist[k];
    }
  }
  return pairs;
}

SpacePotential place_spp(const NeighbourList &list, const Kernel &kernel, int i, double n_i,
                         double n0, double min_dist, int dimension)
{
  SpacePotential s;
  if (n_i >= n0) return s;   // eq. 5.2.1: no SPP for a full support
  double g[3] = {0.0, 0.0, 0.0}, g2 = 0.0, wsum = 0.0;
  for (int k = list.start[i]; k < list.start[i + 1]; ++k) {
    for (int c = 0; c < dimension; ++c) g[c] += list.dx[3 * k + c] * list.weight[k];
    wsum += list.weight[k];
  }
  for (int c = 0; c < dimension; ++c) g2 += g[c] * g[c];
  // an isolated particle, or neighbours in perfect balance: no direction
  if (wsum <= 0.0 || std::sqrt(g2) <= 1e-9 * kernel.re() * wsum) return s;
  s.present = true;
  s.weight = n0 - n_i;
  s.dist = inverse_weight(kernel, s.weight, min_dist);
  const double gl = std::sqrt(g2);
  for (int c = 0; c < dimension; ++c) s.dx[c] = -s.dist * g[c] / gl;   // eqs. 5.2.4-5.2.6
  return s;
}

}  // namespace mps
