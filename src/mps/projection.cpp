#include "mps/projection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mps/error.h"

namespace mps {

const char *PhaseTimes::name(int phase)
{
  static const char *names[COUNT] = {"explicit", "neighbours", "density", "assembly", "solve",
                                     "correction"};
  return names[phase];
}

namespace {
// adds the time since the last call to one phase
class PhaseClock {
 public:
  explicit PhaseClock(PhaseTimes &t) : t_(t), last_(MPI_Wtime()) {}
  void lap(int phase)
  {
    const double now = MPI_Wtime();
    t_.seconds[phase] += now - last_;
    last_ = now;
  }
  void skip() { last_ = MPI_Wtime(); }

 private:
  PhaseTimes &t_;
  double last_;
};
}  // namespace

Projection::Projection(const FluidConfig &config, MPI_Comm world)
    : cfg_(config), world_(world), kernel_(config.kernel, config.re),
      ops_(calibrate_lattice(config.dimension, config.l0, kernel_)),
      solver_(new PressureSolver(world, config.rtol, config.max_iterations, config.pc_reuse))
{
}

// The two position updates of a step (collision, pressure correction) move
// local fluid particles by shift_buf_; ghosts get the same shift and the new
// velocity, so that their positions stay consistent until the host's next
// forward communication.
void Projection::clear_shift(int nall)
{
  shift_buf_.assign(3 * nall, 0.0);
  shift_rows_.resize(nall);
  for (int i = 0; i < nall; ++i) shift_rows_[i] = &shift_buf_[3 * i];
}

void Projection::forward_shift(ParticleView &p, Exchange &exchange)
{
  exchange.forward({}, {shift_rows_.data(), p.v});
  for (int i = p.nlocal; i < p.nall; ++i)
    if (p.kind[i] == KIND_FLUID)
      for (int d = 0; d < cfg_.dimension; ++d) p.x[i][d] += shift_buf_[3 * i + d];
}

void Projection::mark_included(const ParticleView &p)
{
  include_.resize(p.nall);
  for (int i = 0; i < p.nall; ++i) include_[i] = p.kind[i] != KIND_NONE;
}

void Projection::explicit_stage(ParticleView &p, Exchange &exchange, double dt, bool same_atoms)
{
  PhaseClock clock(times_);
  const double *g = cfg_.gravity;
  std::vector<double> &accel = accel_;
  accel.assign(3 * p.nlocal, 0.0);
  if (cfg_.nu > 0.0) {
    // only the viscous term needs neighbours: an inviscid run skips the search
    exchange.forward({}, {p.v});
    // the projection's pairs are still the right ones when no atom changed
    // index; the positions moved only by the correction (w vanishes at re,
    // so a pair crossing the support edge in between costs nothing)
    if (same_atoms && list_valid_ && static_cast<int>(list_.start.size()) == p.nlocal + 1) {
      refresh_neighbours(p.x, p.nlocal, cfg_.dimension, kernel_, list_);
    } else {
      mark_included(p);
      build_neighbours(p.x, p.nlocal, p.nall, cfg_.dimension, kernel_, include_.data(), list_);
    }
    clock.lap(PhaseTimes::NEIGHBOURS);
    for (int i = 0; i < p.nlocal; ++i) {
      if (p.kind[i] != KIND_FLUID) continue;
      double lap[3];
      ops_.laplacian(list_, p.v, i, lap);   // eq. 1.4 on u
      for (int d = 0; d < 3; ++d) accel[3 * i + d] = cfg_.nu * lap[d];
    }
  }
  const int dim = cfg_.dimension;
  for (int i = 0; i < p.nlocal; ++i) {
    if (p.kind[i] != KIND_FLUID) continue;
    for (int d = 0; d < dim; ++d) {            // eq. 1.5, prediction
      p.v[i][d] += dt * (g[d] + accel[3 * i + d]);
      p.x[i][d] += dt * p.v[i][d];
    }
  }
  clock.lap(PhaseTimes::EXPLICIT);
}

// Collision model of practical MPS codes (Koshizuka's MPS; Lee et al. 2011,
// CMAME 200:1113, "collision"): a fluid particle closer than
// collision_distance * l0 to a neighbour it approaches loses the approaching
// normal velocity up to the restitution e.  Fluid pairs share the impulse
// equally (momentum conserved); walls and dummies do not move:
//   du_i = (1 + e) m_j/(m_i + m_j) (u_ij . e_ij) e_ij,  u_ij . e_ij < 0
// Applied to u* and x* before the number density (doc/theory.md).
void Projection::collide(ParticleView &p, Exchange &exchange, double dt)
{
  exchange.forward({}, {p.v});   // ghosts need u*, not u^k
  const double limit = cfg_.collision_distance * cfg_.l0;
  const double e = cfg_.restitution;
  const int dim = cfg_.dimension;
  clear_shift(p.nall);
  std::vector<double> dv(3 * p.nlocal, 0.0);
  for (int i = 0; i < p.nlocal; ++i) {
    if (p.kind[i] != KIND_FLUID) continue;
    for (int k = list_.start[i]; k < list_.start[i + 1]; ++k) {
      if (list_.dist[k] >= limit) continue;
      const int j = list_.index[k];
      const double *d = &list_.dx[3 * k];
      const double r = list_.dist[k];
      double approach = 0.0;   // (u_j - u_i) . e_ij
      for (int c = 0; c < dim; ++c) approach += (p.v[j][c] - p.v[i][c]) * d[c] / r;
      if (approach >= 0.0) continue;
      const double share = p.kind[j] == KIND_FLUID ? 0.5 : 1.0;
      for (int c = 0; c < dim; ++c) dv[3 * i + c] += (1.0 + e) * share * approach * d[c] / r;
    }
  }
  for (int i = 0; i < p.nlocal; ++i)
    for (int c = 0; c < dim; ++c) {
      p.v[i][c] += dv[3 * i + c];
      shift_buf_[3 * i + c] = dt * dv[3 * i + c];
      p.x[i][c] += dt * dv[3 * i + c];
    }
  forward_shift(p, exchange);
}

// doc/theory.md, "negative pressures": column_ is -1 for free-surface
// particles (and for dummies, which is why kind is checked)
bool Projection::clip_negative(const ParticleView &p, int i) const
{
  switch (cfg_.negative) {
    case NegativePressure::ALL: return true;
    case NegativePressure::NONE: return false;
    case NegativePressure::NEAR_SURFACE: break;
  }
  for (int k = list_.start[i]; k < list_.start[i + 1]; ++k) {
    const int j = list_.index[k];
    if (has_pressure(p.kind[j]) && column_[j] < 0.0) return true;
  }
  return false;
}

StepReport Projection::projection_stage(ParticleView &p, Exchange &exchange, double dt)
{
  const int nlocal = p.nlocal, nall = p.nall, dim = cfg_.dimension;
  const double n0 = lattice().n0;
  PhaseClock clock(times_);
  mark_included(p);
  build_neighbours(p.x, nlocal, nall, dim, kernel_, include_.data(), list_);
  clock.lap(PhaseTimes::NEIGHBOURS);
  if (cfg_.collision_distance > 0.0) {
    collide(p, exchange, dt);
    clock.lap(PhaseTimes::CORRECTION);
    refresh_neighbours(p.x, nlocal, dim, kernel_, list_);
    clock.lap(PhaseTimes::NEIGHBOURS);
  }

  // number density at x* and free-surface flags (eqs. 1.2, 1.6, 1.7)
  long local_rows = 0, local_surface = 0, local_fluid = 0;
  row_of_.assign(nlocal, -1);
  for (int i = 0; i < nlocal; ++i) {
    if (p.kind[i] == KIND_NONE) continue;
    p.density[i] = ops_.number_density(list_, i);
    p.surface[i] = 0.0;
    if (!has_pressure(p.kind[i])) continue;
    if (p.kind[i] == KIND_FLUID) ++local_fluid;
    row_of_[i] = static_cast<int>(local_rows++);
    if (ops_.is_free_surface(list_, p.density[i], i, cfg_.beta, cfg_.aux_threshold)) {
      p.surface[i] = 1.0;
      ++local_surface;
    }
  }

  clock.lap(PhaseTimes::DENSITY);

  // global row ids; ghosts learn theirs by forward communication
  long first = 0;
  MPI_Exscan(&local_rows, &first, 1, MPI_LONG, MPI_SUM, world_);
  int rank;
  MPI_Comm_rank(world_, &rank);
  if (rank == 0) first = 0;
  column_.assign(nall, -1.0);
  for (int i = 0; i < nlocal; ++i)
    if (row_of_[i] >= 0 && p.surface[i] == 0.0) column_[i] = double(first + row_of_[i]);
  exchange.forward({column_.data()}, {});

  // PPE rows (eq. 1.5 with the Laplacian of eq. 1.4), written as A P = b with
  // A = -lap so that A is symmetric positive definite.  Free-surface rows are
  // Dirichlet P = 0; their columns drop out of the other rows.
  const double c = ops_.laplacian_factor();
  const double source = cfg_.rho / (dt * dt);
  // calibrated source: (n* - n0)/(kappa n0) is the lattice-exact compression,
  // so one projection removes the PND error instead of over-shooting by kappa
  const double source_scale = (cfg_.calibrated ? lattice().kappa : 1.0) / cfg_.source_relax;
  rows_.clear();
  rows_.first_row = first;
  solution_.assign(local_rows, 0.0);
  for (int i = 0; i < nlocal; ++i) {
    const int row = row_of_[i];
    if (row < 0) continue;
    const long self = first + row;
    if (p.surface[i] != 0.0) {
      rows_.add(self, c * n0);
      rows_.end_row(0.0);
      continue;
    }
    double diag = 0.0;
    for (int k = list_.start[i]; k < list_.start[i + 1]; ++k) {
      const int j = list_.index[k];
      if (!has_pressure(p.kind[j])) continue;
      const double a = c * list_.weight[k];
      diag += a;
      if (column_[j] >= 0.0) rows_.add(static_cast<long>(column_[j]), -a);
    }
    if (diag <= 0.0) {
      // no fluid or wall neighbour (e.g. only dummies around): nothing to
      // couple to, so the row would be empty; treat it as free surface
      rows_.add(self, c * n0);
      rows_.end_row(0.0);
      p.surface[i] = 1.0;
      ++local_surface;
      continue;
    }
    rows_.add(self, diag);
    rows_.end_row(source * (p.density[i] - n0) / (source_scale * n0));
    solution_[row] = p.pressure[i];
  }

  clock.lap(PhaseTimes::ASSEMBLY);
  StepReport report;
  report.solve = solver_->solve(rows_, solution_);
  clock.skip();   // the solver timed its own two parts
  times_.seconds[PhaseTimes::ASSEMBLY] += report.solve.assembly_seconds;
  times_.seconds[PhaseTimes::SOLVE] += report.solve.solve_seconds;
  ++times_.steps;
  times_.iterations += report.solve.iterations;
  if (!report.solve.converged()) {
    char msg[512];
    std::snprintf(msg, sizeof msg,
                  "pressure Poisson equation did not converge: %s after %d iterations "
                  "(relative residual %.3e; %s); reduce the timestep, check the particle "
                  "setup, or pass e.g. -mps_ksp_max_it / -mps_pc_type options",
                  report.solve.reason_name.c_str(), report.solve.iterations,
                  report.solve.residual, report.solve.diagnostics.c_str());
    throw Error(msg, true);
  }
  for (int i = 0; i < nlocal; ++i) {
    if (p.kind[i] == KIND_NONE) continue;
    const int row = row_of_[i];
    p.pressure[i] = row >= 0 ? solution_[row] : 0.0;
    if (p.pressure[i] < 0.0 && clip_negative(p, i)) p.pressure[i] = 0.0;
    if (!std::isfinite(p.pressure[i]))
      throw Error("pressure is NaN or infinite after the PPE solve: the flow has "
                  "diverged; reduce the timestep");
  }
  exchange.forward({p.pressure}, {});

  // correction with the stabilised gradient of eq. 1.3
  clear_shift(nall);
  double max_speed2 = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    if (p.kind[i] != KIND_FLUID) continue;
    double grad[3];
    ops_.gradient(list_, p.pressure, p.kind, i, true, grad);
    double speed2 = 0.0;
    for (int d = 0; d < dim; ++d) {
      const double du = -dt / cfg_.rho * grad[d];
      p.v[i][d] += du;
      shift_buf_[3 * i + d] = dt * du;
      p.x[i][d] += dt * du;
      speed2 += p.v[i][d] * p.v[i][d];
    }
    if (!std::isfinite(speed2))
      throw Error("velocity is NaN or infinite after the pressure correction: the flow "
                  "has diverged; reduce the timestep");
    max_speed2 = std::max(max_speed2, speed2);
  }
  forward_shift(p, exchange);

  double local_max = std::sqrt(max_speed2), global_max = 0.0;
  MPI_Allreduce(&local_max, &global_max, 1, MPI_DOUBLE, MPI_MAX, world_);
  long counts[2] = {local_surface, local_fluid}, total[2];
  MPI_Allreduce(counts, total, 2, MPI_LONG, MPI_SUM, world_);
  report.max_speed = global_max;
  report.max_courant = global_max * dt / cfg_.l0;
  report.n_surface = total[0];
  report.n_fluid = total[1];
  list_valid_ = true;
  clock.lap(PhaseTimes::CORRECTION);
  return report;
}

}  // namespace mps
