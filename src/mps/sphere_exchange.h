// Momentum exchange between large DEM spheres and the water that overlaps
// them, DEM-MPS Models 2 and 3 (SCHEMES.md 6.3, eqs. 3.2.29-3.2.38;
// doc/theory.md "Models 2 and 3").  No host header.
//
// Each overlapped water particle j relaxes to the sphere's local rigid
// velocity by its occupation rate,
//     u_j' = (1 - eps_j) u_j + eps_j (U' + Omega' x q_j)          (eq. 3.2.38)
// and the sphere takes the opposite impulse.  U', Omega' are the sphere's
// velocities after the exchange, solved implicitly,
//     M_s x' + sum_j w_j B_j^T (B_j x' - u_j) = M_s x,  w_j = m_j eps_j,
// with x = (U, Omega), B_j x = U + Omega x q_j and M_s = diag(M, M, M, I, I, I),
// so the momentum and angular momentum given to the water are exactly those
// the sphere loses, and the exchange is stable for any density ratio (the
// explicit form of eq. 3.2.36 overshoots when the water's mass in the
// sphere approaches the sphere's own).
#pragma once

namespace mps {

// The sums of one sphere's exchange over its overlapped water; add() from
// every rank's owned water, sum the raw values over ranks, then solve().
class SphereExchange {
 public:
  static constexpr int VALUES = 42;   // 6x6 matrix and right-hand side
  SphereExchange() { clear(); }
  void clear();
  // water of mass m (the MPS particle's), occupation eps, at q from the
  // sphere's centre, with velocity u
  void add(double m, double eps, const double q[3], const double u[3]);
  double *raw() { return sums_; }
  const double *raw() const { return sums_; }
  // velocity and spin after the exchange for a sphere of mass M and moment
  // of inertia I moving with v and omega; false if the system is singular
  bool solve(double mass, double inertia, const double v[3], const double omega[3],
             double v_new[3], double omega_new[3]) const;

 private:
  double sums_[VALUES];   // A (36, row-major) then b (6): sum w B^T B, sum w B^T u
};

// U + Omega x q
void rigid_velocity(const double v[3], const double omega[3], const double q[3], double out[3]);

// Moment of inertia of a uniform sphere (3D, 2/5 M R^2) or disc (2D, 1/2 M R^2).
inline double sphere_inertia(double mass, double radius, int dimension)
{
  return (dimension == 2 ? 0.5 : 0.4) * mass * radius * radius;
}

// Volume of a sphere, or area of a disc in 2D (per unit depth, as the MPS
// masses rho l0^2 are).
double sphere_volume(double radius, int dimension);

}  // namespace mps
