// fix mps: host glue around mps::Projection.  The numerics live in src/mps;
// this file maps atoms to the particle view, moves the per-atom state with
// its atoms, and turns numerical failures into host errors.
#include "host/fix_mps.h"

#include <algorithm>
#include <cmath>

#include "mps/error.h"
#include "mps/petsc_runtime.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using mpsdem::format;

namespace {
enum { PERATOM_PRESSURE, PERATOM_DENSITY, PERATOM_SURFACE, PERATOM_COLUMNS };
enum { VEC_ITERATIONS, VEC_RESIDUAL, VEC_COURANT, VEC_SURFACE, VEC_SPEED, VEC_SIZE };
}  // namespace

FixMPS::FixMPS(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg < 4)
    error->all(FLERR, "fix mps needs keywords, at least 'l0 <spacing>': "
                      "fix ID fluid-group mps l0 0.005 rho 1000 ...");
  parse_arguments(narg, arg);

  cfg_.dimension = domain->dimension;
  if (re_over_l0_ < 0.0) re_over_l0_ = cfg_.kernel == mps::KernelType::Wendland ? 3.1 : 2.1;
  if (re_over_l0_ <= 1.0)
    error->all(FLERR, format("fix mps: re = %g l0 must be larger than l0 (the kernel would "
                             "see no neighbour); use e.g. re 2.1 (traditional) or re 3.1 "
                             "(wendland)", re_over_l0_).c_str());
  cfg_.re = re_over_l0_ * cfg_.l0;

  time_integrate = 1;
  vector_flag = 1;
  size_vector = VEC_SIZE;
  global_freq = 1;   // the values of the last MPS step stay valid in between
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = PERATOM_COLUMNS;
  peratom_freq = 1;
  restart_peratom = 1;
  comm_forward = 6;   // largest forward: correction shift + velocity

  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
  for (int i = 0; i < atom->nmax; ++i) {
    pressure_[i] = density_[i] = surface_[i] = 0.0;
    for (int k = 0; k < PERATOM_COLUMNS; ++k) peratom_[i][k] = 0.0;
  }

  try {
    mps::petsc_initialize(world);
    mps::petsc_insert_options(petsc_options_);
    projection_.reset(new mps::Projection(cfg_, world));
  } catch (const mps::Error &e) {
    error->all(FLERR, format("fix mps: %s", e.what()).c_str());
  }

  if (comm->me == 0) {
    const mps::LatticeConstants &lat = projection_->lattice();
    const std::string msg = format(
        "fix mps: scheme MPS kernel %s, %dD, l0 = %g, re = %g l0, n0 = %.6g, "
        "lambda = %.6g l0^2, kappa = %.6g (%d lattice neighbours), constants %s, "
        "MPS step every %d host step(s)\n",
        mps::kernel_name(cfg_.kernel), cfg_.dimension, cfg_.l0, re_over_l0_, lat.n0,
        lat.lambda / (cfg_.l0 * cfg_.l0), lat.kappa, lat.neighbours,
        cfg_.calibrated ? "calibrated" : "literature", every_);
    if (screen) fputs(msg.c_str(), screen);
    if (logfile) fputs(msg.c_str(), logfile);
  }
}

FixMPS::~FixMPS()
{
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(pressure_);
  memory->destroy(density_);
  memory->destroy(surface_);
  memory->destroy(peratom_);
}

void FixMPS::parse_arguments(int narg, char **arg)
{
  bool have_l0 = false;
  int iarg = 3;
  auto need = [&](int count) {
    if (iarg + count >= narg)
      error->all(FLERR, format("fix mps: keyword '%s' needs %d value(s)", arg[iarg], count).c_str());
  };
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (std::strncmp(key, "-mps_", 5) == 0) {
      // PETSc option, with a value unless the next word is another option
      petsc_options_ += std::string(" ") + key;
      if (iarg + 1 < narg && arg[iarg + 1][0] != '-') {
        petsc_options_ += std::string(" ") + arg[iarg + 1];
        iarg += 1;
      } else if (iarg + 1 < narg && std::strncmp(arg[iarg + 1], "-mps_", 5) != 0) {
        petsc_options_ += std::string(" ") + arg[iarg + 1];   // a negative number
        iarg += 1;
      }
      iarg += 1;
    } else if (std::strcmp(key, "l0") == 0) {
      need(1);
      cfg_.l0 = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (cfg_.l0 <= 0.0) error->all(FLERR, "fix mps: l0 must be positive");
      have_l0 = true;
      iarg += 2;
    } else if (std::strcmp(key, "re") == 0) {
      need(1);
      re_over_l0_ = mpsdem::parse_double(error, key, arg[iarg + 1]);
      iarg += 2;
    } else if (std::strcmp(key, "kernel") == 0) {
      need(1);
      if (!mps::parse_kernel(arg[iarg + 1], cfg_.kernel))
        error->all(FLERR, format("fix mps: unknown kernel '%s'; use traditional or wendland",
                                 arg[iarg + 1]).c_str());
      iarg += 2;
    } else if (std::strcmp(key, "scheme") == 0) {
      need(1);
      if (std::strcmp(arg[iarg + 1], "MPS") != 0)
        error->all(FLERR, format("fix mps: scheme '%s' is not available in this build; "
                                 "available: MPS", arg[iarg + 1]).c_str());
      iarg += 2;
    } else if (std::strcmp(key, "rho") == 0) {
      need(1);
      cfg_.rho = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (cfg_.rho <= 0.0) error->all(FLERR, "fix mps: rho must be positive");
      iarg += 2;
    } else if (std::strcmp(key, "nu") == 0) {
      need(1);
      cfg_.nu = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (cfg_.nu < 0.0) error->all(FLERR, "fix mps: nu must not be negative");
      iarg += 2;
    } else if (std::strcmp(key, "gravity") == 0) {
      need(3);
      for (int d = 0; d < 3; ++d) cfg_.gravity[d] = mpsdem::parse_double(error, key, arg[iarg + 1 + d]);
      iarg += 4;
    } else if (std::strcmp(key, "beta") == 0) {
      need(1);
      cfg_.beta = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (cfg_.beta <= 0.0 || cfg_.beta >= 1.0)
        error->all(FLERR, "fix mps: beta must lie between 0 and 1 (default 0.97)");
      iarg += 2;
    } else if (std::strcmp(key, "surface_aux") == 0) {
      need(1);
      cfg_.aux_threshold = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (cfg_.aux_threshold < 0.0) error->all(FLERR, "fix mps: surface_aux must be >= 0 (0 = off)");
      iarg += 2;
    } else if (std::strcmp(key, "negative_pressure") == 0) {
      need(1);
      if (std::strcmp(arg[iarg + 1], "surface") == 0) cfg_.negative = mps::NegativePressure::NEAR_SURFACE;
      else if (std::strcmp(arg[iarg + 1], "zero") == 0) cfg_.negative = mps::NegativePressure::ALL;
      else if (std::strcmp(arg[iarg + 1], "keep") == 0) cfg_.negative = mps::NegativePressure::NONE;
      else error->all(FLERR, "fix mps: negative_pressure must be 'surface' (zero next to a free "
                             "surface), 'zero' (everywhere) or 'keep'");
      iarg += 2;
    } else if (std::strcmp(key, "constants") == 0) {
      need(1);
      if (std::strcmp(arg[iarg + 1], "calibrated") == 0) cfg_.calibrated = true;
      else if (std::strcmp(arg[iarg + 1], "literature") == 0) cfg_.calibrated = false;
      else error->all(FLERR, "fix mps: constants must be 'calibrated' or 'literature'");
      iarg += 2;
    } else if (std::strcmp(key, "wall") == 0) {
      need(1);
      wall_group_ = arg[iarg + 1];
      wall_bit_ = group_bit_of(key, arg[iarg + 1]);
      iarg += 2;
    } else if (std::strcmp(key, "dummy") == 0) {
      need(1);
      dummy_group_ = arg[iarg + 1];
      dummy_bit_ = group_bit_of(key, arg[iarg + 1]);
      iarg += 2;
    } else if (std::strcmp(key, "every") == 0) {
      need(1);
      every_ = mpsdem::parse_int(error, key, arg[iarg + 1]);
      if (every_ < 1) error->all(FLERR, "fix mps: every must be a positive integer");
      iarg += 2;
    } else if (std::strcmp(key, "courant") == 0) {
      need(1);
      courant_limit_ = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (courant_limit_ <= 0.0) error->all(FLERR, "fix mps: courant limit must be positive");
      iarg += 2;
    } else if (std::strcmp(key, "rtol") == 0) {
      need(1);
      cfg_.rtol = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (cfg_.rtol <= 0.0 || cfg_.rtol >= 1.0) error->all(FLERR, "fix mps: rtol must lie in (0,1)");
      iarg += 2;
    } else if (std::strcmp(key, "relax") == 0) {
      need(1);
      cfg_.source_relax = mpsdem::parse_double(error, key, arg[iarg + 1]);
      if (cfg_.source_relax <= 0.0 || cfg_.source_relax > 1.0)
        error->all(FLERR, "fix mps: relax must lie in (0, 1] (1 = the full PND source)");
      iarg += 2;
    } else if (std::strcmp(key, "collision") == 0) {
      need(2);
      cfg_.collision_distance = mpsdem::parse_double(error, key, arg[iarg + 1]);
      cfg_.restitution = mpsdem::parse_double(error, key, arg[iarg + 2]);
      if (cfg_.collision_distance < 0.0 || cfg_.collision_distance >= 1.0)
        error->all(FLERR, "fix mps: collision distance must lie in [0, 1) (in l0; 0 = off), "
                          "e.g. collision 0.5 0.2");
      if (cfg_.restitution < 0.0 || cfg_.restitution > 1.0)
        error->all(FLERR, "fix mps: collision restitution must lie in [0, 1]");
      iarg += 3;
    } else if (std::strcmp(key, "pc_reuse") == 0) {
      need(1);
      cfg_.pc_reuse = mpsdem::parse_int(error, key, arg[iarg + 1]);
      if (cfg_.pc_reuse < 0) error->all(FLERR, "fix mps: pc_reuse must be >= 0 (0 = rebuild every step)");
      iarg += 2;
    } else if (std::strcmp(key, "max_iter") == 0) {
      need(1);
      cfg_.max_iterations = mpsdem::parse_int(error, key, arg[iarg + 1]);
      if (cfg_.max_iterations < 1) error->all(FLERR, "fix mps: max_iter must be positive");
      iarg += 2;
    } else {
      error->all(FLERR, format("fix mps: unknown keyword '%s'; see doc/fix_mps.rst for the "
                               "keywords (l0 re kernel scheme rho nu gravity beta surface_aux "
                               "negative_pressure constants wall dummy every courant rtol max_iter pc_reuse relax collision -mps_*)", key).c_str());
    }
  }
  if (!have_l0) error->all(FLERR, "fix mps: keyword 'l0' (initial particle spacing) is required");
}

int FixMPS::group_bit_of(const char *keyword, const char *name)
{
  const int igroup = group->find(name);
  if (igroup < 0)
    error->all(FLERR, format("fix mps: %s group '%s' does not exist; define it with the group "
                             "command before fix mps", keyword, name).c_str());
  return group->bitmask[igroup];
}

int FixMPS::setmask()
{
  return INITIAL_INTEGRATE | POST_FORCE;
}

void FixMPS::init()
{
  if (group->count(igroup) == 0)
    error->all(FLERR, format("fix mps: fluid group '%s' is empty; create the fluid atoms "
                             "before the run", group->names[igroup]).c_str());
  const char *names[2] = {wall_group_.c_str(), dummy_group_.c_str()};
  const int bits[2] = {wall_bit_, dummy_bit_};
  for (int k = 0; k < 2; ++k) {
    if (!bits[k]) continue;
    const int ig = group->find(names[k]);
    if (ig < 0 || group->count(ig) == 0)
      error->all(FLERR, format("fix mps: %s group '%s' is empty (or was deleted); fill it or "
                               "drop the keyword", k == 0 ? "wall" : "dummy", names[k]).c_str());
  }
  // one role per atom
  int clash = 0;
  for (int i = 0; i < atom->nlocal; ++i) {
    const int m = atom->mask[i];
    const int roles = ((m & groupbit) != 0) + ((m & wall_bit_) != 0) + ((m & dummy_bit_) != 0);
    if (roles > 1) clash = 1;
  }
  int any = 0;
  MPI_Allreduce(&clash, &any, 1, MPI_INT, MPI_MAX, world);
  if (any)
    error->all(FLERR, "fix mps: an atom belongs to more than one of the fluid, wall and dummy "
                      "groups; make the groups disjoint");

  // periodic images closer than re would make a particle its own neighbour
  const double prd[3] = {domain->xprd, domain->yprd, domain->zprd};
  for (int d = 0; d < cfg_.dimension; ++d)
    if (domain->periodicity[d] && 2.0 * cfg_.re > prd[d])
      error->all(FLERR, format("fix mps: re = %g is larger than half the periodic box length "
                               "%g in dimension %d; enlarge the box or reduce re",
                               cfg_.re, prd[d], d).c_str());

  // ghosts out to re + skin (HOSTS.md)
  const double reach = cfg_.re + neighbor->skin;
#if defined(MPSDEM_HOST_LAMMPS)
  comm->cutghostuser = std::max(comm->cutghostuser, reach);
#else
  (void) reach;   // LIGGGHTS: extend_cut_ghost() below
#endif
  dt_mps_ = every_ * update->dt;
}

#if defined(MPSDEM_HOST_LIGGGHTS)
double FixMPS::extend_cut_ghost()
{
  // LIGGGHTS's granular ghost optimisation halves the cutoff (HOSTS.md)
  const bool gran_opt = !domain->triclinic && atom->radius != nullptr;
  return gran_opt ? 2.0 * cfg_.re : cfg_.re;
}
#endif

void FixMPS::setup(int)
{
  const double need = cfg_.re + neighbor->skin;
  for (int d = 0; d < cfg_.dimension; ++d) {
    double have = comm->cutghost[d];
#if defined(MPSDEM_HOST_LIGGGHTS)
    if (!domain->triclinic && atom->radius != nullptr)
      have = 0.5 * comm->cutghost[d] + 0.5 * neighbor->skin;
#endif
    if (have < need * (1.0 - 1e-12))
      error->all(FLERR, format("fix mps: the kernel radius re = %g needs ghost atoms out to "
                               "re + skin = %g but the host provides only %g; raise it with "
                               "comm_modify cutoff (LAMMPS) or reduce re", cfg_.re, need,
                               have).c_str());
  }
  fluid_count_ = static_cast<long>(group->count(igroup));
  dt_mps_ = every_ * update->dt;
  projection_->reset_times();
  neighbour_build_seen_ = -1;   // the host rebuilt its lists in setup
}

// Time per phase of the MPS step over the run (max over ranks), in the style of
// the host's own timing breakdown; tools/bench reads this line.
void FixMPS::post_run()
{
  const mps::PhaseTimes &t = projection_->times();
  double mine[mps::PhaseTimes::COUNT], worst[mps::PhaseTimes::COUNT];
  for (int k = 0; k < mps::PhaseTimes::COUNT; ++k) mine[k] = t.seconds[k];
  MPI_Allreduce(mine, worst, mps::PhaseTimes::COUNT, MPI_DOUBLE, MPI_MAX, world);
  if (comm->me != 0 || t.steps == 0) return;
  std::string line = "fix mps timing (s, max over ranks):";
  double total = 0.0;
  for (int k = 0; k < mps::PhaseTimes::COUNT; ++k) {
    line += format(" %s %.4g", mps::PhaseTimes::name(k), worst[k]);
    total += worst[k];
  }
  line += format(" | total %.4g | MPS steps %ld | fluid %ld | mean PPE iterations %.2f | %s/%s\n",
                 total, t.steps, last_.n_fluid, double(t.iterations) / t.steps,
                 projection_->solver().ksp_type().c_str(), projection_->solver().pc_type().c_str());
  if (screen) fputs(line.c_str(), screen);
  if (logfile) fputs(line.c_str(), logfile);
}

void FixMPS::reset_dt()
{
  dt_mps_ = every_ * update->dt;
}

int FixMPS::kind_of(int i) const
{
  const int m = atom->mask[i];
  if (m & groupbit) return mps::KIND_FLUID;
  if (m & wall_bit_) return mps::KIND_WALL;
  if (m & dummy_bit_) return mps::KIND_DUMMY;
  return mps::KIND_NONE;
}

void FixMPS::refresh_view()
{
  const int nall = atom->nlocal + atom->nghost;
  kind_.resize(nall);
  for (int i = 0; i < nall; ++i) kind_[i] = kind_of(i);
  view_.nlocal = atom->nlocal;
  view_.nall = nall;
  view_.x = atom->x;
  view_.v = atom->v;
  view_.kind = kind_.data();
  view_.pressure = pressure_;
  view_.density = density_;
  view_.surface = surface_;
}

void FixMPS::run_numerics(void (FixMPS::*stage)())
{
  try {
    (this->*stage)();
  } catch (const mps::Error &e) {
    const std::string msg = format("fix mps (step %ld): %s", (long) update->ntimestep, e.what());
    if (e.collective()) error->all(FLERR, msg.c_str());
    error->one(FLERR, msg.c_str());
  }
}

void FixMPS::stage_explicit()
{
  refresh_view();
  // atoms keep their indices until the host rebuilds its lists (migration and
  // sorting happen only then); with every > 1, walls may have moved far
  const bool same_atoms = every_ == 1 && neighbour_build_seen_ == (long) neighbor->lastcall &&
                          nall_seen_ == atom->nlocal + atom->nghost;
  projection_->explicit_stage(view_, *this, dt_mps_, same_atoms);
}

void FixMPS::stage_projection()
{
  refresh_view();
  last_ = projection_->projection_stage(view_, *this, dt_mps_);
  neighbour_build_seen_ = (long) neighbor->lastcall;
  nall_seen_ = atom->nlocal + atom->nghost;
}

void FixMPS::initial_integrate(int)
{
  if (update->ntimestep % every_ != 0) return;
  run_numerics(&FixMPS::stage_explicit);
  stage_pending_ = true;
}

void FixMPS::post_force(int)
{
  if (!stage_pending_) return;
  stage_pending_ = false;
  check_lost_particles();
  run_numerics(&FixMPS::stage_projection);
  for (int i = 0; i < atom->nlocal; ++i) {
    peratom_[i][PERATOM_PRESSURE] = pressure_[i];
    peratom_[i][PERATOM_DENSITY] = density_[i];
    peratom_[i][PERATOM_SURFACE] = surface_[i];
  }
  if (last_.max_courant > courant_limit_)
    error->all(FLERR, format("fix mps: Courant number %.3g exceeds the limit %.3g at step %ld "
                             "(max fluid speed %.3g, MPS time step %.3g); reduce the timestep "
                             "or raise the limit with the 'courant' keyword",
                             last_.max_courant, courant_limit_, (long) update->ntimestep,
                             last_.max_speed, dt_mps_).c_str());
}

void FixMPS::check_lost_particles()
{
  long mine = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) ++mine;
  long total = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_LONG, MPI_SUM, world);
  if (fluid_count_ >= 0 && total < fluid_count_)
    error->all(FLERR, format("fix mps: %ld of %ld fluid particles were lost by step %ld (they "
                             "left the box through a non-periodic boundary); close the domain "
                             "with wall particles, enlarge the box, or use shrink-wrapped "
                             "boundaries", fluid_count_ - total, fluid_count_,
                             (long) update->ntimestep).c_str());
  fluid_count_ = total;
}

double FixMPS::compute_vector(int n)
{
  switch (n) {
    case VEC_ITERATIONS: return last_.solve.iterations;
    case VEC_RESIDUAL: return last_.solve.residual;
    case VEC_COURANT: return last_.max_courant;
    case VEC_SURFACE: return static_cast<double>(last_.n_surface);
    case VEC_SPEED: return last_.max_speed;
    default: return 0.0;
  }
}

// ---- forward communication ----------------------------------------------------

void FixMPS::forward(const std::vector<double *> &scalars, const std::vector<double **> &vectors)
{
  fwd_scalars_ = scalars;
  fwd_vectors_ = vectors;
  if (static_cast<int>(scalars.size() + 3 * vectors.size()) > comm_forward)
    error->all(FLERR, "fix mps: internal error, forward communication larger than comm_forward");
  comm->forward_comm_fix(this);
}

int FixMPS::pack_forward(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const int j = list[k];
    for (double *s : fwd_scalars_) buf[m++] = s[j];
    for (double **v : fwd_vectors_) {
      buf[m++] = v[j][0];
      buf[m++] = v[j][1];
      buf[m++] = v[j][2];
    }
  }
  return m;
}

void FixMPS::unpack_forward(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; ++i) {
    for (double *s : fwd_scalars_) s[i] = buf[m++];
    for (double **v : fwd_vectors_) {
      v[i][0] = buf[m++];
      v[i][1] = buf[m++];
      v[i][2] = buf[m++];
    }
  }
}

// ---- per-atom state: migration and restart -------------------------------------

void FixMPS::grow_arrays(int nmax)
{
  memory->grow(pressure_, nmax, "mps:pressure");
  memory->grow(density_, nmax, "mps:density");
  memory->grow(surface_, nmax, "mps:surface");
  memory->grow(peratom_, nmax, PERATOM_COLUMNS, "mps:peratom");
  array_atom = peratom_;
}

void FixMPS::copy_arrays(int i, int j, int)
{
  pressure_[j] = pressure_[i];
  density_[j] = density_[i];
  surface_[j] = surface_[i];
  for (int k = 0; k < PERATOM_COLUMNS; ++k) peratom_[j][k] = peratom_[i][k];
}

int FixMPS::pack_exchange(int i, double *buf)
{
  buf[0] = pressure_[i];
  buf[1] = density_[i];
  buf[2] = surface_[i];
  return 3;
}

int FixMPS::unpack_exchange(int nlocal, double *buf)
{
  pressure_[nlocal] = buf[0];
  density_[nlocal] = buf[1];
  surface_[nlocal] = buf[2];
  peratom_[nlocal][PERATOM_PRESSURE] = buf[0];
  peratom_[nlocal][PERATOM_DENSITY] = buf[1];
  peratom_[nlocal][PERATOM_SURFACE] = buf[2];
  return 3;
}

int FixMPS::pack_restart(int i, double *buf)
{
  buf[0] = 4;   // values stored for this atom, including this count
  buf[1] = pressure_[i];
  buf[2] = density_[i];
  buf[3] = surface_[i];
  return 4;
}

void FixMPS::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  m++;
  pressure_[nlocal] = extra[nlocal][m++];
  density_[nlocal] = extra[nlocal][m++];
  surface_[nlocal] = extra[nlocal][m++];
  peratom_[nlocal][PERATOM_PRESSURE] = pressure_[nlocal];
  peratom_[nlocal][PERATOM_DENSITY] = density_[nlocal];
  peratom_[nlocal][PERATOM_SURFACE] = surface_[nlocal];
}

int FixMPS::size_restart(int)
{
  return 4;
}

int FixMPS::maxsize_restart()
{
  return 4;
}

double FixMPS::memory_usage()
{
  return static_cast<double>(atom->nmax) * (3 + PERATOM_COLUMNS) * sizeof(double);
}
