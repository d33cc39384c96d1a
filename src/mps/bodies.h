// Rigid-body sums of the DEM-MPS coupling (doc/coupling.md, SCHEMES.md 6.1
// and 6.3): per body, its centre of mass, velocity, angular velocity, the
// hydrodynamic force and torque summed over its atoms, and the rest of the
// force the host integrates (contacts); and the Hertz contact time that
// bounds the DEM step.  No host header.
#pragma once

#include <mpi.h>

#include <vector>

namespace mps {

// Columns of the per-body table (0-based; the host's array is 1-based).
enum BodyColumn {
  BODY_XCM = 0,        // centre of mass (unwrapped), 3
  BODY_VCM = 3,        // velocity of the centre of mass, 3
  BODY_OMEGA = 6,      // angular velocity, 3
  BODY_FHYDRO = 9,     // hydrodynamic force: sum of the atoms' m_i a_i, 3
  BODY_THYDRO = 12,    // its torque about the centre of mass, 3
  BODY_FCONTACT = 15,  // force the host integrates minus hydrodynamic force minus M g, 3
  BODY_MASS = 18,      // total mass of the body's atoms
  BODY_ATOMS = 19,     // its atoms that are MPS particles
  BODY_COLUMNS = 20
};

// Sorted keys (molecule IDs or atom tags) of the bodies present on any rank:
// the row of a body in the table is the rank of its key.
class BodyIndex {
 public:
  void build(const std::vector<long> &local_keys, MPI_Comm world);
  int row(long key) const;   // -1: no such body
  int count() const { return static_cast<int>(keys_.size()); }
  long key(int row) const { return keys_[row]; }

 private:
  std::vector<long> keys_;
};

// The local atoms of the bodies, 3 values per atom where a vector.
struct BodyAtoms {
  int n = 0;
  const int *row = nullptr;        // body row, -1: not part of a body
  const double *mass = nullptr;
  const double *x = nullptr;       // unwrapped positions
  const double *v = nullptr;
  const double *omega = nullptr;   // the atom's own spin (for one-atom bodies), may be null
  const double *f_hydro = nullptr;
  const double *t_hydro = nullptr; // the atom's own hydrodynamic torque (Models 2, 3), may be null
  const double *f_total = nullptr; // everything the host sums for the atom, may be null
  const int *mps = nullptr;        // 1 for an MPS particle, 0 (e.g. a contact sphere)
};

// Fills table (nbody x BODY_COLUMNS) from the atoms of all ranks.  omega is
// I^-1 L about the centre of mass (2D: L_z / I_zz), which is exact for the
// rigid motion v = V + omega x r the host gives the atoms; a body whose
// inertia vanishes (one atom) takes its atom's spin.
void body_table(const BodyAtoms &atoms, int nbody, const double gravity[3], int dimension,
                MPI_Comm world, std::vector<double> &table);

// Hertz contact duration of two spheres (Johnson 1985, eq. 11.24; the
// usual DEM form t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)), for effective mass
// m*, radius R*, modulus E* and normal impact speed v.
double hertz_contact_time(double m_eff, double r_eff, double e_eff, double speed);

// E* of two bodies of one material: E / (2 (1 - nu^2)).
inline double hertz_modulus(double youngs, double poisson)
{
  return youngs / (2.0 * (1.0 - poisson * poisson));
}

}  // namespace mps
