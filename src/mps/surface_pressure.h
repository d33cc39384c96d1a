// Free-surface pressure at the surface particles' centres (doc/theory.md,
// "Where the free surface is"): the surface of the water lies half a
// spacing beyond its surface particles, so their Dirichlet value is the
// pressure extrapolated linearly to zero there, not zero at the particle.
// No host header.
#pragma once

#include "mps/neighbours.h"

namespace mps {

// The Dirichlet value of surface particle i: P_i = theta P_bar with
//   P_bar = sum_j w_ij P_j / sum_j w_ij over the neighbours j that are
//           unknowns of the PPE (column[j] >= 0), at the last solve,
//   theta = delta / (delta + d_bar), d_bar = |sum_j w_ij (x_j - x_i)| / sum_j w_ij
// (theory.md, eq. S.1): the linear field through P_bar at the neighbours'
// centroid that vanishes delta beyond x_i.  Exact for a linear pressure and
// a surface delta above the particle; 0 for a particle with no such
// neighbour, and never negative.
double extrapolated_surface_pressure(const NeighbourList &list, int i, const double *pressure,
                                     const double *column, double delta);

}  // namespace mps
