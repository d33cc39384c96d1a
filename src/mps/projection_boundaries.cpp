// Projection's boundary conditions (doc/theory.md, "Where the wall is",
// "Where the free surface is"; SCHEMES.md 0, 1.8): the wall particles'
// distances to the wall line, the dummies' pressures from their walls, and
// the free-surface particles' Dirichlet values.  The conductor is in
// projection.cpp.
#include "mps/projection.h"

#include <algorithm>

#include "mps/surface_pressure.h"

namespace mps {

// The distance of each wall and dummy particle to the wall line, which lies
// l0/2 beyond the wall's surface row (doc/theory.md, "where the wall is"):
// a particle with fewer than 2 dim wall or dummy neighbours within 1.1 l0
// lies on the surface, at depth l0/2; any other one is l0/2 deeper than its
// nearest surface neighbour.  Particles with no surface neighbour within re
// get -1 and keep their own velocity.
void Projection::measure_wall_depths(ParticleView &p, Exchange &exchange)
{
  const double l0 = cfg_.l0;
  auto is_wall = [&](int j) { return wall_or_dummy(p.kind[j]); };
  wall_exposed_.assign(p.nall, 0.0);
  wall_depth_.assign(p.nall, -1.0);
  for (int i = 0; i < p.nlocal; ++i) {
    if (!is_wall(i)) continue;
    int close = 0;
    for (int k = list_.start[i]; k < list_.start[i + 1]; ++k)
      close += is_wall(list_.index[k]) && list_.dist[k] < 1.1 * l0;
    wall_exposed_[i] = close < 2 * cfg_.dimension ? 1.0 : 0.0;
  }
  exchange.forward({wall_exposed_.data()}, {});
  for (int i = 0; i < p.nlocal; ++i) {
    if (!is_wall(i)) continue;
    if (wall_exposed_[i] != 0.0) {
      wall_depth_[i] = 0.5 * l0;
      continue;
    }
    for (int k = list_.start[i]; k < list_.start[i + 1]; ++k) {
      const int j = list_.index[k];
      if (!is_wall(j) || wall_exposed_[j] == 0.0) continue;
      const double d = list_.dist[k] + 0.5 * l0;
      if (wall_depth_[i] < 0.0 || d < wall_depth_[i]) wall_depth_[i] = d;
    }
  }
  exchange.forward({wall_depth_.data()}, {});
}

// d_i of viscous_laplacian: the distance of fluid particle i to the wall
// line, at least l0/4 (only with wall_mirror)
double Projection::wall_distance(int i) const
{
  double d_i = -1.0;
  for (int k = list_.start[i]; k < list_.start[i + 1] && cfg_.wall_mirror; ++k) {
    const int j = list_.index[k];
    if (wall_depth_[j] < 0.0) continue;
    const double d = list_.dist[k] - wall_depth_[j];
    if (d_i < 0.0 || d < d_i) d_i = d;
  }
  return std::max(d_i, 0.25 * cfg_.l0);
}

// Each local dummy takes its nearest wall particle within re (SCHEMES.md 0,
// 1.8: pressure extrapolated to the dummies); ghosts learn the link.
void Projection::link_dummies(const ParticleView &p, Exchange &exchange)
{
  dummy_column_.assign(p.nall, -2.0);
  dummy_offset_.assign(p.nall, 0.0);
  dummy_wall_.assign(p.nlocal, -1);
  const double *g = cfg_.gravity;
  for (int d = 0; d < p.nlocal; ++d) {
    if (p.kind[d] != KIND_DUMMY) continue;
    int best = -1;
    double best_dist = 0.0, best_dx[3] = {0.0, 0.0, 0.0};
    for (int k = list_.start[d]; k < list_.start[d + 1]; ++k) {
      const int j = list_.index[k];
      if (p.kind[j] != KIND_WALL) continue;
      if (best < 0 || list_.dist[k] < best_dist) {
        best = j;
        best_dist = list_.dist[k];
        for (int c = 0; c < 3; ++c) best_dx[c] = list_.dx[3 * k + c];
      }
    }
    if (best < 0) continue;
    dummy_wall_[d] = best;
    dummy_column_[d] = column_[best];   // -1 for a P = 0 wall
    // x_d - x_w = -dx(d -> w); hydrostatic: P_d - P_w = rho g.(x_d - x_w)
    double offset = 0.0;
    for (int c = 0; c < cfg_.dimension; ++c) offset -= cfg_.rho * g[c] * best_dx[c];
    dummy_offset_[d] = offset;
  }
  exchange.forward({dummy_column_.data(), dummy_offset_.data()}, {});
}

// dummy pressures from their walls after the solve; ghosts follow
void Projection::dummy_pressures(ParticleView &p, Exchange &exchange)
{
  for (int d = 0; d < p.nlocal; ++d)
    if (p.kind[d] == KIND_DUMMY)
      p.pressure[d] = dummy_wall_[d] >= 0 ? p.pressure[dummy_wall_[d]] + dummy_offset_[d] : 0.0;
  exchange.forward({p.pressure}, {});
}

// Dirichlet values of the surface rows (eq. S.1) from the pressures of the
// last solve, on local and ghost particles; empty when P = 0 at the centres
void Projection::surface_pressures(ParticleView &p, Exchange &exchange)
{
  surface_value_.clear();
  if (!cfg_.surface_extrapolated || !cfg_.free_surface) return;
  exchange.forward({p.pressure}, {});   // ghosts: the last solve's pressures
  surface_value_.assign(p.nall, 0.0);
  for (int i = 0; i < p.nlocal; ++i) {
    if (row_of_[i] < 0 || p.surface[i] == 0.0) continue;
    if (cfg_.scheme.spp && p.kind[i] == KIND_FLUID) continue;   // a row: its SPP is the surface
    surface_value_[i] = extrapolated_surface_pressure(list_, i, p.pressure, column_.data(),
                                                      0.5 * cfg_.l0);
  }
  exchange.forward({surface_value_.data()}, {});
}

}  // namespace mps
