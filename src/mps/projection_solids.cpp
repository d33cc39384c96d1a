// Projection's solid particles (DEM-MPS Models 1 and 4, doc/coupling.md):
// placed where the two-fluid step predicts them for the PPE, given back to
// the host afterwards, and their viscous force.  The conductor is in
// projection.cpp.
#include "mps/projection.h"

#include <mpi.h>

namespace mps {

// Solid particles enter the PPE where the two-fluid step predicts them
// (doc/coupling.md): the host's shift and velocity for each local one, the
// same for the ghosts by forward communication.  Returns whether any local
// particle is solid.  Their host positions and velocities are kept for
// restore_solids().
bool Projection::place_solids(ParticleView &p, Exchange &exchange)
{
  const int nall = p.nall, nlocal = p.nlocal;
  bool any = false;
  for (int i = 0; i < nall && !any; ++i) any = p.kind[i] == KIND_SOLID;
  solid_.pressure.assign(3 * nlocal, 0.0);
  solid_.viscous.assign(3 * nlocal, 0.0);
  solid_.stabiliser.assign(3 * nlocal, 0.0);
  int mine = any, everywhere = 0;
  MPI_Allreduce(&mine, &everywhere, 1, MPI_INT, MPI_MAX, world_);
  if (!everywhere) return false;   // every rank skips the exchanges below alike
  solid_x_.assign(3 * nall, 0.0);
  solid_v_.assign(3 * nall, 0.0);
  solid_shift_.assign(3 * nall, 0.0);
  solid_shift_rows_.resize(nall);
  for (int i = 0; i < nall; ++i) {
    solid_shift_rows_[i] = &solid_shift_[3 * i];
    if (p.kind[i] != KIND_SOLID) continue;
    for (int c = 0; c < 3; ++c) {
      solid_x_[3 * i + c] = p.x[i][c];
      solid_v_[3 * i + c] = p.v[i][c];
    }
  }
  for (int i = 0; i < nlocal; ++i) {
    if (p.kind[i] != KIND_SOLID) continue;
    for (int c = 0; c < cfg_.dimension; ++c) {
      if (p.solid_shift) solid_shift_[3 * i + c] = p.solid_shift[3 * i + c];
      if (p.solid_velocity) p.v[i][c] = p.solid_velocity[3 * i + c];
    }
  }
  exchange.forward({}, {solid_shift_rows_.data(), p.v});
  for (int i = 0; i < nall; ++i)
    if (p.kind[i] == KIND_SOLID)
      for (int c = 0; c < cfg_.dimension; ++c) p.x[i][c] += solid_shift_[3 * i + c];
  return true;
}

void Projection::restore_solids(ParticleView &p)
{
  if (solid_x_.size() != 3 * static_cast<size_t>(p.nall)) return;   // none placed
  for (int i = 0; i < p.nall; ++i)
    if (p.kind[i] == KIND_SOLID)
      for (int c = 0; c < 3; ++c) {
        p.x[i][c] = solid_x_[3 * i + c];
        p.v[i][c] = solid_v_[3 * i + c];
      }
  solid_x_.clear();
}

// Viscous force on solid particles from their neighbours' velocities at the
// PPE (eq. 1.4 on u), with the fluid's dynamic viscosity rho nu, so that a
// fluid-solid pair exchanges equal and opposite viscous forces
void Projection::solid_viscosity(ParticleView &p, Exchange &exchange)
{
  if (cfg_.nu <= 0.0) return;
  exchange.forward({}, {p.v});
  const double mu = cfg_.rho * cfg_.nu;
  for (int i = 0; i < p.nlocal; ++i) {
    if (p.kind[i] != KIND_SOLID) continue;
    double lap[3];
    ops_.laplacian(list_, p.v, i, lap);
    for (int c = 0; c < cfg_.dimension; ++c) solid_.viscous[3 * i + c] = mu / rho_of(p, i) * lap[c];
  }
}

}  // namespace mps
