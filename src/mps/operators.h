// Standard MPS operators (SCHEMES.md section 1) on a neighbour list.
#pragma once

#include "mps/lattice.h"
#include "mps/neighbours.h"

namespace mps {

// What a particle is to the fluid solver.
enum Kind : int {
  KIND_NONE = -1,   // not part of the MPS fluid (e.g. a DEM grain)
  KIND_FLUID = 0,   // moved by the MPS step
  KIND_WALL = 1,    // wall row: pressure solved, moved by the host (fix move) or fixed
  KIND_DUMMY = 2,   // behind the wall: fills the number density only
  // atom of a solid body (DEM-MPS Models 1 and 4, SCHEMES.md 6.3): a PPE row
  // like fluid of its own density, moved by the host's rigid-body integrator
  KIND_SOLID = 3
};

// Whether particle j takes part in the pressure Laplacian and gradient:
// fluid, wall and solid particles do, dummies do not (SCHEMES.md 1.8).
inline bool has_pressure(int kind)
{
  return kind == KIND_FLUID || kind == KIND_WALL || kind == KIND_SOLID;
}

// Whether particle i obeys continuity in the PPE (gets a source): fluid and,
// in the two-fluid PPE of SCHEMES.md 6.3 (eq. 3.2.13), solid particles.
inline bool obeys_continuity(int kind) { return kind == KIND_FLUID || kind == KIND_SOLID; }
inline bool wall_or_dummy(int kind) { return kind == KIND_WALL || kind == KIND_DUMMY; }

class Operators {
 public:
  explicit Operators(const LatticeConstants &lattice) : lat_(lattice) {}
  const LatticeConstants &lattice() const { return lat_; }

  // eq. 1.2: n_i = sum_j w_ij
  double number_density(const NeighbourList &list, int i) const;

  // eq. 1.3 for a scalar field over neighbours with has_pressure(kind);
  // with use_minimum the reference value is P_hat_i = min(P_i, P_j).
  void gradient(const NeighbourList &list, const double *phi, const int *kind, int i,
                bool use_minimum, double out[3]) const;

  // eq. 1.4 for a scalar field, over all neighbours.
  double laplacian(const NeighbourList &list, const double *phi, int i) const;

  // eq. 1.4 for a vector field v[j][0..2], over all neighbours.
  void laplacian(const NeighbourList &list, double **v, int i, double out[3]) const;

  // eq. 1.6 (n_i < beta n0) and, with aux_threshold > 0, the auxiliary test of
  // 1.7: confirmed only if some component of sum_j r_ij exceeds
  // aux_threshold * l0.  A particle with no neighbour at all is always surface.
  bool is_free_surface(const NeighbourList &list, double n_i, int i, double beta,
                       double aux_threshold) const;

  // 2d / (lambda n0): the factor of the standard Laplacian (eq. 1.4).
  double laplacian_factor() const { return 2.0 * lat_.dimension / (lat_.lambda * lat_.n0); }

 private:
  LatticeConstants lat_;
};

}  // namespace mps
