// Accurate-particle-method options of fix mps (SCHEMES.md sections 2-5): the
// scheme string in the dissertation's naming and the pieces each option adds
// to the standard MPS step.  No host header.
#pragma once

#include <string>

#include "mps/kernel.h"
#include "mps/neighbours.h"

namespace mps {

// Which options are on.  Every option is off by default ("MPS").
struct Scheme {
  bool cmps = false;   // CMPS gradient (SCHEMES.md 2.1)
  bool hs = false;     // higher-order source (2.2)
  bool hl = false;     // higher-order Laplacian (2.3)
  bool ecs = false;    // error-compensating source (2.4)
  bool gc = false;     // gradient correction (2.6)
  bool ds = false;     // dynamic stabilization (3)
  bool spp = false;    // space potential particles (4)

  // e.g. "MPS-HS-HL-ECS-GC-DS": the base gradient, then the options in the
  // dissertation's order
  std::string name() const;
  // the pressure gradient without P_hat: Taylor-consistent (P_j - P_i); GC
  // and DS need it (DS replaces the P_hat stabiliser, SCHEMES.md 3.1)
  bool taylor_gradient() const { return !cmps && (gc || ds); }
};

// Parses "MPS" or "CMPS" followed by any of -HS -HL -ECS -GC -DS -SPP (each
// at most once, any order).  On failure returns false and says why in error.
bool parse_scheme(const std::string &text, Scheme &scheme, std::string &error);

// Lattice normalisations of the HS source and the HL Laplacian (SCHEMES.md 0):
// calibrated so that, on the reference lattice, HS gives the exact divergence
// of a linear field and HL the exact Laplacian of |r|^2; literature = 1.
struct SchemeConstants {
  double hs_scale = 1.0;   // 1 / kappa when calibrated
  double hl_scale = 1.0;   // 2 d n0 / sum_j h(r_j) r_j^2 when calibrated
  double hl_sum = 0.0;     // sum_j h(r_j) over the lattice: HL's analogue of n0
};
SchemeConstants calibrate_schemes(int dimension, double l0, const Kernel &kernel, bool calibrated);

// Coefficient h(r) of the HL Laplacian <lap phi>_i = (hl_scale/n0) sum_j h(r_ij) phi_ij
// (SCHEMES.md 2.3 and 5): traditional kernel 3 re/r^3 (2D), 2 re/r^3 (3D);
// Wendland w'' - w'/r = 60 q (1-q)^2 / re^2 (2D) and, in 3D, the Brookshaw
// form -2 w'/r = 40 (1-q)^3 / re^2, because w'' is negative for q < 1/4
// (doc/theory.md, "HL").
double hl_coefficient(const Kernel &kernel, int dimension, double r);

// Dn_i/Dt = sum_j w'(r_ij) (r_ij . u_ij) / r_ij (SCHEMES.md 2.2) over all
// neighbours in the list; u_ij = v[j] - v[i].
double pnd_rate(const NeighbourList &list, const Kernel &kernel, double **v, int i, int dimension);

// Corrective matrix C_i = M_i^{-1}, M_i = (1/n0) sum_j w_ij r_ij r_ij^T / r_ij^2
// (SCHEMES.md 2.6), over the neighbours with has_pressure(kind) plus, when
// extra_w > 0, one more point at extra_dx with weight extra_w (an SPP).
// Returns false, leaving C untouched, when M_i is ill-conditioned:
// det(M_i) below gc_min_det times the full-lattice value (1/d)^d; the caller
// then falls back to C = d I (the standard gradient).
constexpr double gc_min_det = 0.1;
bool gc_matrix(const NeighbourList &list, const int *kind, int i, double n0, int dimension,
               const double *extra_dx, double extra_w, double C[9]);

// Dynamic Stabilization of one pair (SCHEMES.md 3.2): given the current
// vector r_ij (line of centres e = r_ij/|r_ij|) and the predicted r*_ij,
// the separation delta >= 0 to add along e so that the pair ends at the
// target distance; 0 when the pair stays farther than the target.
double ds_separation(const double *r_now, double r_now_len, const double *r_pred, double target,
                     int dimension);

// Space potential particle of particle i (SCHEMES.md 4.1): weight n0 - n_i,
// distance w^{-1}(weight) (no closer than min_dist), direction opposite to
// the weighted centroid of the neighbours, sum_j r_ij w_ij.
struct SpacePotential {
  bool present = false;
  double weight = 0.0;
  double dist = 0.0;
  double dx[3] = {0.0, 0.0, 0.0};   // r_spp - r_i
};
SpacePotential place_spp(const NeighbourList &list, const Kernel &kernel, int i, double n_i,
                         double n0, double min_dist, int dimension);

// <grad P>_i of the scheme (SCHEMES.md 1.3, 2.1, 2.6, 3.1, 4.1): over the
// neighbours with has_pressure(kind), plus the SPP sp (P = 0) if present.
//   standard:  (d/n0) sum (P_j - P_hat_i) r_ij w / r^2,  P_hat_i = min(P_i, P_j, P_spp)
//   CMPS:      (d/n0) sum ((P_i + P_j) - (P_hat_i + P_hat_j)) r_ij w / r^2  (p_min = P_hat)
//   Taylor:    (d/n0) sum (P_j - P_i) r_ij w / r^2  (GC or DS without CMPS)
// With GC, d r_ij is replaced by C_i r_ij; when C_i is ill-conditioned the
// factor d is kept and *fallback is set.
struct GradientInput {
  const NeighbourList *list;
  const double *pressure;   // per local+ghost
  const double *p_min;      // CMPS only: P_hat per local+ghost
  const int *kind;
  double n0;
  int dimension;
};
void scheme_gradient(const GradientInput &in, const Scheme &scheme, int i, const SpacePotential &sp,
                     double out[3], bool *fallback);

// P_hat_i = min(P_i, P_j over has_pressure neighbours, 0 if i has an SPP)
double pressure_minimum(const GradientInput &in, int i, bool has_spp);

// Dynamic Stabilization displacements of the local fluid and solid particles
// (SCHEMES.md 3.2): shift holds the predicted (pressure) displacement of
// every local+ghost particle, 3 per particle; out gets, per local particle,
// the displacement that brings each close pair to the target distance,
// shared by density (rho nullptr: one density) so that sum rho_i out_i = 0
// over a closed set of fluid and solid particles; solid-solid pairs are left
// to the DEM; returns the pairs seen from i.
long ds_displacements(const NeighbourList &list, const int *kind, const double *rho, int nlocal,
                      const double *shift, double target, int dimension, double *out);

// ECS term of SCHEMES.md 2.4 in 1/s^2: |alpha| rate / dt + |dt rate| alpha / dt^2,
// alpha = PND error (n^k - n0)/n0, rate = (1/n0) (Dn/Dt)^k in 1/s (both
// calibrated the same way as the source)
inline double ecs_term(double alpha, double rate, double dt)
{
  return (alpha < 0 ? -alpha : alpha) * rate / dt + (dt * rate < 0 ? -dt * rate : dt * rate) * alpha / (dt * dt);
}

// r in (0, re) with w(r) = weight, or min_dist if that is farther (the
// traditional kernel: re / (weight + 1)).
double inverse_weight(const Kernel &kernel, double weight, double min_dist);

}  // namespace mps
