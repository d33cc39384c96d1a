// The one place where LAMMPS 29Sep2021 and LIGGGHTS 3.8 differ for mpsdem's
// styles.  Every style includes this instead of choosing host headers itself.
#pragma once

#if defined(MPSDEM_HOST_LAMMPS) == defined(MPSDEM_HOST_LIGGGHTS)
#error "define exactly one of MPSDEM_HOST_LAMMPS or MPSDEM_HOST_LIGGGHTS"
#endif

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "lammps.h"
#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "compute.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#if defined(MPSDEM_HOST_LIGGGHTS)
#define MPSDEM_HOST_NAME "LIGGGHTS"
// `set density` in 2D: LIGGGHTS takes the disc area pi r^2, LAMMPS 29Sep2021
// the sphere volume 4/3 pi r^3 (unless density/disc)
#define MPSDEM_SET_DENSITY_AREA_IN_2D 1
// Forward communication of a fix: LIGGGHTS calls it pack_comm/unpack_comm and
// sizes both the send AND the receive by (returned value) x (atom count), so
// the return is values PER ATOM, and must be so even when this rank sends no
// atom in a swap (else it receives nothing from its neighbour).
#define MPSDEM_FIX_FORWARD_COMM                                                        \
  int pack_comm(int n, int *list, double *buf, int, int *) override                    \
  { pack_forward(n, list, buf); return forward_width(); }                              \
  void unpack_comm(int n, int first, double *buf) override { unpack_forward(n, first, buf); }
// Compute constructors take the argument index by reference.
#define MPSDEM_COMPUTE_CTOR_ARGS LAMMPS_NS::LAMMPS *lmp, int &iarg, int narg, char **arg
#define MPSDEM_COMPUTE_BASE_ARGS lmp, iarg, narg, arg
#define MPSDEM_COMPUTE_FIRST_ARG iarg
#else
#define MPSDEM_HOST_NAME "LAMMPS"
#define MPSDEM_SET_DENSITY_AREA_IN_2D 0
#define MPSDEM_FIX_FORWARD_COMM                                                        \
  int pack_forward_comm(int n, int *list, double *buf, int, int *) override            \
  { return pack_forward(n, list, buf); }                                               \
  void unpack_forward_comm(int n, int first, double *buf) override                     \
  { unpack_forward(n, first, buf); }
#define MPSDEM_COMPUTE_CTOR_ARGS LAMMPS_NS::LAMMPS *lmp, int narg, char **arg
#define MPSDEM_COMPUTE_BASE_ARGS lmp, narg, arg
#define MPSDEM_COMPUTE_FIRST_ARG 3
#endif

namespace mpsdem {

// Messages with values, for error->all/one which take a plain string on both
// hosts (LAMMPS's fmt-style variadic overloads do not exist in LIGGGHTS).
std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

// error->all / error->one with a composed message, kept in static storage
// until the host exits.  (The unreadable second line LIGGGHTS once printed
// after an error was its own special message, a freed string: host_errors.cpp.)
[[noreturn]] void fail_all(LAMMPS_NS::Error *error, const char *file, int line, const std::string &msg);
[[noreturn]] void fail_one(LAMMPS_NS::Error *error, const char *file, int line, const std::string &msg);

// Strict number parsing with the keyword named in the error.
double parse_double(LAMMPS_NS::Error *error, const char *keyword, const char *text);
int parse_int(LAMMPS_NS::Error *error, const char *keyword, const char *text);

// The per-atom values the nth fix with restart data stored for atom i
// (atom->extra holds one block per fix, each led by its own length); count
// gets the number of values after that length.
const double *restart_values(double **extra, int i, int nth, int &count);

// Index of a fix by ID, -1 if none (the lookup functions differ between hosts).
int find_fix(LAMMPS_NS::Modify *modify, const char *id);

// What `thermo_modify lost` asks for atoms that left the box.  LIGGGHTS keeps
// the setting private and defaults to ignore: there it counts only once the
// script gave thermo_modify, else ERROR (LAMMPS's default).
enum class LostAtoms { ERROR, WARN, IGNORE };
LostAtoms lost_atoms(LAMMPS_NS::LAMMPS *lmp);

// Sub-domains of unequal size on the processor grid (LIGGGHTS: comm->uniform,
// LAMMPS: comm->layout).  tiled_layout: LAMMPS after `balance rcb`, which a
// grid of cuts cannot describe.
void set_nonuniform_layout(LAMMPS_NS::Comm *comm);
bool tiled_layout(LAMMPS_NS::Comm *comm);
// Tells the host that fix moves the sub-domain boundaries in pre_exchange,
// so that it sets its communication up again at each reneighbouring (the
// flags differ between the hosts).
void declare_moving_subdomains(LAMMPS_NS::Fix *fix);

}  // namespace mpsdem
