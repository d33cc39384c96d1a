// Occupation rate of DEM-MPS Models 2 and 3 (SCHEMES.md 6.2-6.3,
// doc/theory.md "Occupation rate"): the share of a water particle's cell,
// the square (2D) or cube (3D) of side l0 centred on it, that lies inside a
// sphere (a disc in 2D).  No host header.
#pragma once

namespace mps {

// Area of the disc of radius r centred at the origin inside the axis-aligned
// rectangle [x0, x1] x [y0, y1]: exact (closed-form integral of the chord).
double disc_rectangle_area(double r, double x0, double x1, double y0, double y1);

// Volume of the ball of radius r centred at the origin inside the box
// [x0, x1] x [y0, y1] x [z0, z1]: the x-integral of the exact cross-section
// area by Gauss-Legendre on the pieces between the integrand's kinks
// (relative error 1e-12 or less in tests/test_spheres.cpp).
double ball_box_volume(double r, double x0, double x1, double y0, double y1, double z0,
                       double z1);

// eps in [0, 1] for a cell of side l0 whose centre is at q from the sphere's
// centre (q[2] unused in 2D).
double occupation_rate(const double q[3], double radius, double l0, int dimension);

// Reach of the overlap: no cell whose centre is farther than this from the
// centre (in any coordinate) overlaps the sphere.
inline double occupation_reach(double radius, double l0) { return radius + 0.5 * l0; }

}  // namespace mps
