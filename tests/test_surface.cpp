// Where the free surface is (doc/theory.md, eq. S.1): the water's volume
// ends half a spacing above its surface particles, so their Dirichlet
// pressure is the one extrapolated to zero there.  Each property is paired
// with the contrast case of P = 0 at the surface particles' centres.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps/neighbours.h"
#include "mps/projection.h"
#include "mps/surface_pressure.h"
#include "fields.h"
#include "particle_set.h"

using namespace mps;

namespace {
const double l0 = 0.01, g = 9.81, rho = 1000.0;
}

// A linear pressure that vanishes l0/2 above a flat top row gives every top
// row particle exactly rho g l0/2; a particle whose neighbours carry no
// pressure (a splash, free fall) gets 0, never a negative value.
TEST(SurfacePressure, ExactForALinearFieldBelowAFlatSurface)
{
  for (int dim : {2, 3}) {
    const int nx = 9, ny = 6, nz = dim == 3 ? 9 : 1;
    ParticleSet s = ParticleSet::block(dim, nx, ny, nz, l0);
    Kernel kernel(KernelType::Traditional, 2.1 * l0);
    NeighbourList list;
    std::vector<int> include(s.n, 1);
    build_neighbours(s.x(), s.n, s.n, dim, kernel, include.data(), list);
    const double top = (ny - 1) * l0, level = top + 0.5 * l0;
    std::vector<double> p(s.n), column(s.n), zero(s.n, 0.0);
    for (int i = 0; i < s.n; ++i) {
      const double y = s.storage[3 * i + 1];
      p[i] = rho * g * (level - y);
      column[i] = y < top - 1e-9 ? double(i) : -1.0;   // the top row is the surface
    }
    for (int i = 0; i < s.n; ++i) {
      if (column[i] >= 0.0) continue;
      const double *x = &s.storage[3 * i];
      const bool inner = x[0] > 2.5 * l0 && x[0] < (nx - 3.5) * l0 &&
                         (dim == 2 || (x[2] > 2.5 * l0 && x[2] < (nz - 3.5) * l0));
      if (!inner) continue;   // away from the block's sides
      EXPECT_NEAR(extrapolated_surface_pressure(list, i, p.data(), column.data(), 0.5 * l0),
                  0.5 * rho * g * l0, 1e-9 * rho * g * l0) << "dim " << dim << " particle " << i;
      EXPECT_EQ(extrapolated_surface_pressure(list, i, zero.data(), column.data(), 0.5 * l0), 0.0);
    }
  }
}

// A water column settling under gravity: the extrapolated surface raises its
// pressure by rho g l0/2 and brings it to rho g (h - y), h the top row plus
// l0/2, three times closer than P = 0 at the top row (the contrast; measured
// -0.16 against -0.65 rho g l0, the rest from the floor's rows).  Means over the middle columns' interior rows and the
// last 100 of 400 steps.
TEST(SurfacePressure, HydrostaticColumnEndsAtTheVolumeLevel)
{
  const int nx = 12, ny = 12;
  ParticleSet start;
  std::vector<int> kind;
  for (int j = -3; j < ny; ++j)
    for (int i = -3; i < nx + 3; ++i) {
      const bool outside = i < 0 || i >= nx || j < 0;
      const bool wall = outside && (i == -1 || i == nx || j == -1) && i >= -1 && i <= nx && j >= -1;
      kind.push_back(!outside ? KIND_FLUID : wall ? KIND_WALL : KIND_DUMMY);
      start.add(i * l0, j * l0, 0.0);
    }
  const double level = (ny - 0.5) * l0;
  auto mean_error = [&](bool extrapolated) {
    FluidConfig cfg;
    cfg.dimension = 2;
    cfg.l0 = l0;
    cfg.re = 2.1 * l0;
    cfg.gravity[1] = -g;
    cfg.rtol = 1e-10;
    cfg.max_iterations = 10000;
    cfg.collision_distance = 0.5;
    cfg.surface_extrapolated = extrapolated;
    std::string error;
    EXPECT_TRUE(parse_scheme("MPS-HS-HL-ECS-GC-DS", cfg.scheme, error)) << error;
    Projection proj(cfg, MPI_COMM_WORLD);
    ParticleSet s = start;
    Fields f(s, kind);
    NoGhosts none;
    double sum = 0.0;
    int n = 0;
    for (int step = 0; step < 400; ++step) {
      proj.explicit_stage(f.view, none, 1e-3);
      proj.projection_stage(f.view, none, 1e-3);
      if (step < 300) continue;
      for (int k = 0; k < s.n; ++k) {
        const double x = s.storage[3 * k], y = s.storage[3 * k + 1];
        if (kind[k] != KIND_FLUID || x < 3.5 * l0 || x > (nx - 4.5) * l0 || y < 1.5 * l0 ||
            y > (ny - 3.5) * l0)
          continue;
        sum += (f.p[k] - rho * g * (level - y)) / (rho * g * l0);
        ++n;
      }
    }
    return sum / n;
  };
  const double extrapolated = mean_error(true), zero = mean_error(false);
  std::printf("mean error in rho g l0: extrapolated %.3f, P = 0 at the top row %.3f\n", extrapolated, zero);
  EXPECT_LT(std::fabs(extrapolated), std::fabs(zero) / 3.0);
  EXPECT_NEAR(extrapolated - zero, 0.5, 0.15);
}
